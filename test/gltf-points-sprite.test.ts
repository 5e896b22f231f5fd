/**
 * Points textured across their square, as three.js's PointsMaterial maps its texture
 * when the geometry has no uvs: uv = (x, 1 − y) of gl_PointCoord, the image upright,
 * through the texture's KHR_texture_transform. Every pixel of a 16-px point is compared
 * with the CPU's texel lookup (4 × 4 texels of 16 colours, NEAREST); a point mesh with
 * uvs keeps its per-vertex uv.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { KHRTextureTransform } from '@gltf-transform/extensions';
import { PNG } from 'pngjs';
import { loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { GeometryError } from '../src/scene/errors.js';
import { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { Renderer } from '../src/renderer.js';
import { squareView } from './helpers/square-view.js';

const size = 64;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const io = new WebIO().registerExtensions([KHRTextureTransform]);

/** 4 × 4 texels, top row first as in the PNG: 16 colours, so a flip or a turn shows. */
const texel = (column: number, row: number): [number, number, number] => [
  40 + 60 * column,
  255 - 60 * row,
  (column + row) % 2 === 0 ? 230 : 20,
];
/** The camera: the square −1…1 spans the 64 px; the point stands at the centre, covering pixels 24…39. */
const camera = squareView();

interface Transform2D {
  offset: [number, number];
  rotation: number;
  scale: [number, number];
}

/** A file with one 4 × 4-textured POINTS primitive at the origin, with uv `uv` (else none), its texture transformed by `transform`. */
async function pointFile(options: { uv?: [number, number]; transform?: Transform2D } = {}) {
  const image = new PNG({ width: 4, height: 4 });
  for (let row = 0; row < 4; row++)
    for (let column = 0; column < 4; column++) image.data.set([...texel(column, row), 255], 4 * (row * 4 + column));
  const doc = new Document();
  const buffer = doc.createBuffer();
  const texture = doc
    .createTexture('checker')
    .setImage(new Uint8Array(PNG.sync.write(image)))
    .setMimeType('image/png');
  const material = doc.createMaterial('sprite').setMetallicFactor(0).setBaseColorTexture(texture);
  const info = material.getBaseColorTextureInfo()!.setMagFilter(9728).setMinFilter(9728);
  if (options.transform) {
    const ext = doc.createExtension(KHRTextureTransform);
    info.setExtension(
      'KHR_texture_transform',
      ext
        .createTransform()
        .setOffset(options.transform.offset)
        .setRotation(options.transform.rotation)
        .setScale(options.transform.scale),
    );
  }
  const prim = doc
    .createPrimitive()
    .setMode(0)
    .setAttribute(
      'POSITION',
      doc
        .createAccessor()
        .setType('VEC3')
        .setBuffer(buffer)
        .setArray(new Float32Array([0, 0, 0])),
    )
    .setMaterial(material);
  if (options.uv)
    prim.setAttribute(
      'TEXCOORD_0',
      doc.createAccessor().setType('VEC2').setBuffer(buffer).setArray(new Float32Array(options.uv)),
    );
  doc.createScene('s').addChild(doc.createNode('star').setMesh(doc.createMesh('star').addPrimitive(prim)));
  const { json, resources } = await io.writeJSON(doc);
  return loadGLTF(json as unknown as Record<string, unknown>, { resources });
}

/** A copy of the model's point mesh drawn 16 px wide. */
function widened(mesh: Mesh): Mesh {
  return new Mesh({
    positions: mesh.positions,
    ...(mesh.uvs ? { uvs: mesh.uvs } : { spriteUvTransform: mesh.spriteUvTransform }),
    primitive: 'points',
    pointSize: 16,
  });
}

/**
 * What glTF puts at square coordinates (x right, y down from the top, 0…1): the texel at
 * uv (x, y) (glTF's uvs run down the image) after the extension's
 * translation × rotation × scale, repeated.
 */
function lookup(x: number, y: number, t?: Transform2D): [number, number, number] {
  let [u, v] = [x, y];
  if (t) {
    const [su, sv] = [u * t.scale[0], v * t.scale[1]];
    const [c, s] = [Math.cos(t.rotation), Math.sin(t.rotation)];
    [u, v] = [t.offset[0] + c * su + s * sv, t.offset[1] - s * su + c * sv];
  }
  const wrap = (w: number) => ((Math.floor(w * 4) % 4) + 4) % 4;
  return texel(wrap(u), wrap(v));
}

interface Comparison {
  wrong: number;
  worst: number;
  outside: number;
}

/** Every pixel of the 16 × 16 square against `want(x, y)` (square coordinates of the pixel centre), and the rest black. */
function compare(pixels: Uint8Array, want: (x: number, y: number) => readonly number[]): Comparison {
  const result: Comparison = { wrong: 0, worst: 0, outside: 0 };
  for (let py = 0; py < size; py++)
    for (let px = 0; px < size; px++) {
      const p = 4 * (py * size + px);
      const inside = px >= 24 && px < 40 && py >= 24 && py < 40;
      if (!inside) {
        if (pixels[p]! + pixels[p + 1]! + pixels[p + 2]! > 0) result.outside++;
        continue;
      }
      // Window rows run up, the square's y down from its top row (py = 39).
      const target = want((px + 0.5 - 24) / 16, (40 - (py + 0.5)) / 16);
      const off = Math.max(...[0, 1, 2].map((c) => Math.abs(pixels[p + c]! - target[c]!)));
      result.worst = Math.max(result.worst, off);
      if (off > 1) result.wrong++;
    }
  return result;
}

/** The image of the imported shape's material and texture on its point mesh widened to 16 px. */
function render(shape: Shape): Uint8Array {
  const renderer = new Renderer(device);
  try {
    renderer.render(new Scene([new Shape(widened(shape.geometry), { attributes: [...shape.attributes] })]), camera);
    return device.readPixels();
  } finally {
    renderer.dispose();
  }
}

function report(what: string, c: Comparison): void {
  console.log(
    `${what}: ${c.wrong} of 256 px off the CPU lookup by more than 1/255 (worst ${c.worst.toFixed(2)}/255), ${c.outside} px drawn outside the square`,
  );
  assert.equal(c.wrong, 0, `${what}: ${c.wrong} px differ`);
  assert.equal(c.outside, 0, `${what}: pixels outside the square`);
}

describe('points textured across their square', () => {
  test('a 16-px point without uvs shows the whole 4 × 4 texture upright, texel by texel', async () => {
    const model = await pointFile();
    assert.deepEqual(model.warnings, []);
    const shape = model.shapes[0]!;
    assert.equal(shape.geometry.uvs, undefined);
    const pixels = render(shape);
    report(
      'sprite texture',
      compare(pixels, (x, y) => lookup(x, y)),
    );
  });

  const transform: Transform2D = { offset: [0.25, 0.5], rotation: Math.PI / 2, scale: [0.5, 1.5] };
  test('its KHR_texture_transform (offset, rotation, scale) places the texture across the square', async () => {
    const model = await pointFile({ transform });
    assert.deepEqual(model.warnings, []);
    const shape = model.shapes[0]!;
    const pixels = render(shape);
    report(
      'sprite texture, transformed',
      compare(pixels, (x, y) => lookup(x, y, transform)),
    );
    // Without the transform the square would show the plain texture.
    const plain = compare(pixels, (x, y) => lookup(x, y));
    assert.ok(plain.wrong > 100, `only ${plain.wrong} px differ from the untransformed texture`);
  });

  test('a point mesh with uvs keeps the texel of its uv across the square', async () => {
    // uv (0.625, 0.125): column 2, row 0 of the image.
    const model = await pointFile({ uv: [0.625, 0.125] });
    assert.deepEqual(model.warnings, []);
    const shape = model.shapes[0]!;
    const pixels = render(shape);
    report(
      'point with a uv',
      compare(pixels, () => texel(2, 0)),
    );
  });

  test('spriteUvTransform is saved and loaded, and refused on lines and on points with uvs', () => {
    const mesh = new Mesh({ positions: [0, 0, 0], primitive: 'points', spriteUvTransform: [0, 1, -1, 0, 1, 0] });
    const loaded = loadScene(saveScene(new Scene([new Shape(mesh)]))).scene;
    const shape = loaded.children[0] as Shape;
    assert.deepEqual([...shape.geometry.spriteUvTransform], [0, 1, -1, 0, 1, 0]);
    assert.throws(
      () => new Mesh({ positions: [0, 0, 0, 1, 0, 0], primitive: 'lines', spriteUvTransform: [1, 0, 0, 1, 0, 0] }),
      (e: unknown) => e instanceof GeometryError && /spriteUvTransform but draws lines/.test(e.message),
    );
    assert.throws(
      () => new Mesh({ positions: [0, 0, 0], uvs: [0, 0], primitive: 'points', spriteUvTransform: [1, 0, 0, 1, 0, 0] }),
      (e: unknown) => e instanceof GeometryError && /has uvs, which place its texture per point/.test(e.message),
    );
  });
});
