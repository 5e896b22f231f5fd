/**
 * TEXCOORD_1: a glTF quad whose occlusion texture reads the second uv set (transposed
 * against the first, which places the base colour) is shaded texel by texel as a CPU
 * lookup at the second set predicts; only meshes that need the second set get one, and
 * it survives a scene file.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { PNG } from 'pngjs';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { loadGLTF } from '../src/gltf-node.js';
import { Renderer } from '../src/renderer.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { AmbientLight } from '../src/scene/light.js';
import { Group } from '../src/scene/group.js';
import { Mesh } from '../src/scene/mesh.js';
import type { SceneNode } from '../src/scene/node.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { squareView } from './helpers/square-view.js';

const size = 32;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const camera = squareView();
/** Occlusion of the 2×2 texture's texels, rows top first as the image stores them. */
const OCCLUSION = [
  [1, 0.5],
  [0.25, 0.75],
];

const png = (width: number, height: number, rgba: number[]) => {
  const image = new PNG({ width, height });
  image.data.set(rgba);
  return new Uint8Array(PNG.sync.write(image));
};

/** The quad: uv0 maps the image upright, uv1 transposed (u1 = v0, v1 = u0). */
async function quad(occlusionSet: 0 | 1) {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC2' | 'VEC3' | 'SCALAR', array: Float32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const white = doc
    .createTexture('white')
    .setImage(png(1, 1, [255, 255, 255, 255]))
    .setMimeType('image/png');
  const occlusion = doc
    .createTexture('occlusion')
    .setImage(
      png(
        2,
        2,
        OCCLUSION.flat().flatMap((o) => [Math.round(255 * o), 0, 0, 255]),
      ),
    )
    .setMimeType('image/png');
  const material = doc
    .createMaterial('baked')
    .setMetallicFactor(0)
    .setRoughnessFactor(1)
    .setBaseColorTexture(white)
    .setOcclusionTexture(occlusion);
  material.getOcclusionTextureInfo()!.setTexCoord(occlusionSet);
  const prim = doc
    .createPrimitive()
    .setAttribute('POSITION', accessor('VEC3', new Float32Array([-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0])))
    .setAttribute('NORMAL', accessor('VEC3', new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1])))
    .setAttribute('TEXCOORD_0', accessor('VEC2', new Float32Array([0, 0, 1, 0, 0, 1, 1, 1])))
    .setAttribute('TEXCOORD_1', accessor('VEC2', new Float32Array([0, 0, 0, 1, 1, 0, 1, 1])))
    .setIndices(accessor('SCALAR', new Uint16Array([0, 2, 3, 0, 3, 1])))
    .setMaterial(material);
  doc.createScene('s').addChild(doc.createNode('n').setMesh(doc.createMesh('m').addPrimitive(prim)));
  const { json, resources } = await new WebIO().writeJSON(doc);
  json.samplers = [{ magFilter: 9728, minFilter: 9728 }];
  for (const texture of json.textures!) texture.sampler = 0;
  return loadGLTF(json as unknown as Record<string, unknown>, { resources });
}

/** The occlusion a CPU lookup at uv set `set` gives the centre of pixel (x, y), y from the bottom. */
function occlusionAt(x: number, y: number, set: 0 | 1): number {
  const u0 = (x + 0.5) / size,
    v0 = 1 - (y + 0.5) / size; // glTF's v runs down the image
  const [u, v] = set === 0 ? [u0, v0] : [v0, u0];
  return OCCLUSION[Math.floor(v * 2)]![Math.floor(u * 2)]!;
}

test('an occlusion texture on TEXCOORD_1 darkens each pixel by the texel the second uv set places there', async () => {
  const model = await quad(1);
  assert.deepEqual(model.warnings, []);
  const mesh = model.meshes[0]!;
  assert.ok(mesh.uvs1, 'the mesh carries the second set');
  const shading = model.shapes[0]!.attributes.find((a) => a instanceof PBRShading) as PBRShading;
  assert.deepEqual(shading.uvs1Maps, ['occlusionMap']);
  const renderer = new Renderer(device);
  try {
    renderer.render(new Scene([new AmbientLight({ intensity: 0.8 }), model.root]), camera);
    const pixels = device.readPixels();
    const red = (x: number, y: number) => pixels[4 * (y * size + x)]!;
    // Ambient light is linear in the occlusion: the unoccluded texel's pixel scales to the others.
    let unoccluded = 0;
    for (let y = 0; y < size; y++)
      for (let x = 0; x < size; x++) if (occlusionAt(x, y, 1) === 1) unoccluded = srgbToLinear(red(x, y) / 255);
    assert.ok(unoccluded > 0.1, `the unoccluded quadrant is lit (${unoccluded})`);
    let worst = 0;
    let againstFirstSet = 0;
    for (let y = 0; y < size; y++) {
      for (let x = 0; x < size; x++) {
        const expected = 255 * linearToSrgb(unoccluded * occlusionAt(x, y, 1));
        worst = Math.max(worst, Math.abs(red(x, y) - expected));
        const misplaced = 255 * linearToSrgb(unoccluded * occlusionAt(x, y, 0));
        againstFirstSet = Math.max(againstFirstSet, Math.abs(red(x, y) - misplaced));
      }
    }
    console.log(
      `occlusion at TEXCOORD_1: worst ${worst.toFixed(2)}/255 from the CPU lookup over ${size * size} pixels; the same lookup at TEXCOORD_0 would be off by up to ${againstFirstSet.toFixed(0)}/255`,
    );
    assert.ok(worst <= 1, `a pixel is ${worst.toFixed(2)}/255 off the CPU lookup`);
    assert.ok(againstFirstSet > 30, 'the two uv sets place the texels differently, so the test tells them apart');
  } finally {
    renderer.dispose();
  }
});

test('a mesh gets the second uv set only when a map reads it, and keeps it through a scene file', async () => {
  const first = await quad(0);
  assert.deepEqual(first.warnings, []);
  assert.equal(first.meshes[0]!.uvs1, undefined, 'no second set for a material whose textures all read TEXCOORD_0');
  const second = await quad(1);
  const mesh = second.meshes[0]!;
  const loaded = loadScene(saveScene(new Scene([second.root])));
  let found: Mesh | undefined;
  let shading: PBRShading | undefined;
  const walk = (nodes: readonly SceneNode[]): void => {
    for (const node of nodes) {
      if (node instanceof Shape && node.geometry instanceof Mesh) {
        found = node.geometry;
        shading ??= node.attributes.find((a): a is PBRShading => a instanceof PBRShading);
      }
      if (node instanceof PBRShading) shading = node;
      if (node instanceof Group) walk(node.children);
    }
  };
  walk(loaded.scene.children);
  assert.deepEqual(Array.from(found!.uvs1!), Array.from(mesh.uvs1!));
  assert.deepEqual(shading!.uvs1Maps, ['occlusionMap']);
  assert.throws(() => new Mesh({ positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], uvs1: [0, 0, 1, 0, 0, 1] }), /no uvs/);
  assert.throws(
    () => new PBRShading({ uvs1Maps: ['baseColorMap' as 'occlusionMap'] }),
    /uvs1Maps: expected an array of map names from metallicRoughnessMap, occlusionMap, emissiveMap, normalMap, got "baseColorMap"/,
  );
});
