/**
 * Per-axis wrap: a texture whose u and v wrap differently (glTF's wrapS ≠ wrapT, or
 * a Texture's `wrap: [u, v]`) is sampled on a quad whose uvs run from −1 to 2 exactly
 * as a CPU lookup with each axis's own rule predicts, from a glTF sampler and from a
 * Texture attribute, and the pair survives a scene file.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { PNG } from 'pngjs';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { loadGLTF } from '../src/gltf-node.js';
import { Renderer } from '../src/renderer.js';
import { Group } from '../src/scene/group.js';
import { Material } from '../src/scene/material.js';
import { Mesh } from '../src/scene/mesh.js';
import type { SceneNode } from '../src/scene/node.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { Texture, type TextureWrap } from '../src/scene/texture.js';
import { squareView } from './helpers/square-view.js';

const size = 48;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const camera = squareView();
const N = 4;
/** The 4×4 image, rows top first as an image stores them: every texel its own colour. */
const texel = (row: number, column: number): [number, number, number] => [
  40 + 60 * column,
  40 + 60 * row,
  (row * N + column) % 2 === 0 ? 230 : 20,
];
const imageRows = Array.from({ length: N }, (_, row) => Array.from({ length: N }, (_, column) => texel(row, column)));

/** Where a coordinate lands in [0, 1) under one axis's rule (GL's, for texel centres). */
function wrapped(t: number, mode: TextureWrap): number {
  if (mode === 'repeat') return t - Math.floor(t);
  if (mode === 'clamp') return Math.min(Math.max(t, 0), 1 - 1e-9);
  const period = t - 2 * Math.floor(t / 2);
  return period < 1 ? period : 2 - period - 1e-9;
}

/**
 * The colour a nearest lookup gives pixel (x, y) (y from the bottom) of the quad whose
 * uvs run from −1 to 2 across the frame, with `u` and `v` wrapped by their own modes; v
 * runs up the image, as effectgraph's uvs do (a glTF file's run down it, and the importer flips them).
 */
function expectedAt(x: number, y: number, u: TextureWrap, v: TextureWrap): [number, number, number] {
  const s = wrapped(-1 + (3 * (x + 0.5)) / size, u);
  const t = wrapped(-1 + (3 * (y + 0.5)) / size, v);
  return imageRows[N - 1 - Math.floor(t * N)]![Math.floor(s * N)]!;
}

/** Renders `root` and returns the worst channel difference from the lookup with modes (u, v), and the count of pixels. */
function compare(root: SceneNode, u: TextureWrap, v: TextureWrap): { worst: number; worstBothAsU: number } {
  const renderer = new Renderer(device);
  try {
    renderer.render(new Scene([root]), camera);
    const pixels = device.readPixels();
    let worst = 0;
    let worstBothAsU = 0;
    for (let y = 0; y < size; y++) {
      for (let x = 0; x < size; x++) {
        const want = expectedAt(x, y, u, v);
        const alike = expectedAt(x, y, u, u);
        for (let c = 0; c < 3; c++) {
          const got = pixels[4 * (y * size + x) + c]!;
          worst = Math.max(worst, Math.abs(got - want[c]!));
          worstBothAsU = Math.max(worstBothAsU, Math.abs(got - alike[c]!));
        }
      }
    }
    return { worst, worstBothAsU };
  } finally {
    renderer.dispose();
  }
}

const GL_WRAP = { repeat: 10497, clamp: 33071, mirror: 33648 } as const;

/** A glTF quad over the frame, uvs −1…2, unlit, its base-colour sampler wrapping S and T as given. */
async function gltfQuad(wrapS: TextureWrap, wrapT: TextureWrap) {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC2' | 'VEC3' | 'SCALAR', array: Float32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const image = new PNG({ width: N, height: N });
  image.data.set(imageRows.flat().flatMap((rgb) => [...rgb, 255]));
  const texture = doc
    .createTexture('checker')
    .setImage(new Uint8Array(PNG.sync.write(image)))
    .setMimeType('image/png');
  const material = doc.createMaterial('flat').setBaseColorTexture(texture);
  const prim = doc
    .createPrimitive()
    .setAttribute('POSITION', accessor('VEC3', new Float32Array([-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0])))
    .setAttribute('NORMAL', accessor('VEC3', new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1])))
    // glTF's v runs down the image: the top edge is v = −1, the bottom v = 2.
    .setAttribute('TEXCOORD_0', accessor('VEC2', new Float32Array([-1, -1, 2, -1, -1, 2, 2, 2])))
    .setIndices(accessor('SCALAR', new Uint16Array([0, 2, 3, 0, 3, 1])))
    .setMaterial(material);
  doc.createScene('s').addChild(doc.createNode('n').setMesh(doc.createMesh('m').addPrimitive(prim)));
  const { json, resources } = await new WebIO().writeJSON(doc);
  // Unlit: the pixel is the texel, whatever the lights.
  json.materials![0]!.extensions = { KHR_materials_unlit: {} };
  json.extensionsUsed = ['KHR_materials_unlit'];
  json.samplers = [{ magFilter: 9728, minFilter: 9728, wrapS: GL_WRAP[wrapS], wrapT: GL_WRAP[wrapT] }];
  for (const t of json.textures!) t.sampler = 0;
  return loadGLTF(json as unknown as Record<string, unknown>, { resources });
}

const PAIRS: readonly [TextureWrap, TextureWrap][] = [
  ['repeat', 'clamp'],
  ['mirror', 'repeat'],
  ['clamp', 'mirror'],
];

for (const [u, v] of PAIRS) {
  test(`a glTF sampler with wrapS ${u} and wrapT ${v} wraps each axis by its own rule`, async () => {
    // The importer flips v (v' = 1 − v); each rule is symmetric under that flip.
    const model = await gltfQuad(u, v);
    assert.deepEqual(model.warnings, []);
    const shape = model.shapes[0]!;
    const texture = shape.attributes.find((a): a is Texture => a instanceof Texture)!;
    assert.deepEqual([texture.wrapS, texture.wrapT], [u, v]);
    const { worst, worstBothAsU } = compare(model.root, u, v);
    console.log(
      `glTF wrapS ${u}, wrapT ${v}: worst ${worst}/255 from the CPU lookup over ${size * size} pixels; wrapping both by wrapS would be off by ${worstBothAsU}/255`,
    );
    assert.ok(worst <= 1, `a pixel is ${worst}/255 off the CPU lookup`);
    assert.ok(worstBothAsU > 30, 'the two axes wrap differently, so the test tells them apart');
  });
}

test('a Texture with wrap [u, v] wraps each axis by its own rule, and keeps the pair through a scene file', () => {
  const mesh = new Mesh({
    positions: [-1, -1, 0, 1, -1, 0, -1, 1, 0, 1, 1, 0],
    normals: [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1],
    uvs: [-1, -1, 2, -1, -1, 2, 2, 2],
    indices: [0, 1, 3, 0, 3, 2],
  });
  // Raw pixels are given bottom row first.
  const data = Uint8Array.from(
    [...imageRows]
      .reverse()
      .flat()
      .flatMap((rgb) => [...rgb, 255]),
  );
  const texture = new Texture(
    { width: N, height: N, data },
    { wrap: ['mirror', 'clamp'], filter: 'nearest', mipmaps: false },
  );
  const root = new Group([
    new PBRShading({ unlit: true }),
    new Material({ diffuse: [1, 1, 1] }),
    texture,
    new Shape(mesh),
  ]);
  const { worst, worstBothAsU } = compare(root, 'mirror', 'clamp');
  console.log(
    `Texture wrap [mirror, clamp]: worst ${worst}/255 from the CPU lookup over ${size * size} pixels; one mode for both would be off by ${worstBothAsU}/255`,
  );
  assert.ok(worst <= 1, `a pixel is ${worst}/255 off the CPU lookup`);
  assert.ok(worstBothAsU > 30);
  const saved = saveScene(new Scene([root]));
  const text = JSON.stringify(saved);
  assert.match(text, /"wrap":\["mirror","clamp"\]/);
  const again = loadScene(JSON.parse(text)).scene.children[0] as Group;
  const loaded = again.children.find((c): c is Texture => c instanceof Texture)!;
  assert.deepEqual(loaded.wrap, ['mirror', 'clamp']);
  assert.equal(compare(again, 'mirror', 'clamp').worst, worst, 'the loaded scene renders the same');
  assert.equal(
    new Texture({ width: 1, height: 1, data: new Uint8Array(4) }, { wrap: ['clamp', 'clamp'] }).wrap,
    'clamp',
  );
  assert.throws(
    () => new Texture({ width: 1, height: 1, data: new Uint8Array(4) }, { wrap: ['clamp', 'tile' as TextureWrap] }),
    /Texture.*wrap\[1\]: expected one of "repeat", "clamp", "mirror", got "tile"/,
  );
  assert.throws(
    () => loadScene({ children: [{ type: 'texture', width: 1, height: 1, data: [0, 0, 0, 0], wrap: ['clamp'] }] }),
    /scene\.children\[0\]\.wrap: expected one of "repeat", "clamp", "mirror", or \[u, v\] of two, got/,
  );
});
