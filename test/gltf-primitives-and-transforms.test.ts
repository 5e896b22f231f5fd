/**
 * glTF triangle strips and fans, and KHR_texture_transform, on small hand-built files.
 * Strips and fans must give exactly the triangles of the specification's formulas;
 * a texture transform must place the texture as the extension's own worked example
 * says, and render the transformed part of the image.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { PNG } from 'pngjs';
import { GLTFImportError, loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { AmbientLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { Renderer } from '../src/renderer.js';
import { squareView } from './helpers/square-view.js';

const size = 32;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const io = new WebIO();

/** One node with one primitive of `mode` over `positions` (z = 0, normals +Z), optionally indexed and with uvs. */
async function primitiveFile(
  mode: number,
  positions: number[],
  options: { indices?: number[]; uvs?: number[]; texture?: Uint8Array } = {},
) {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC2' | 'VEC3' | 'SCALAR', array: Float32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const prim = doc
    .createPrimitive()
    .setMode(mode as 4)
    .setAttribute('POSITION', accessor('VEC3', new Float32Array(positions)))
    .setAttribute(
      'NORMAL',
      accessor(
        'VEC3',
        new Float32Array(positions.length).map((_, i) => (i % 3 === 2 ? 1 : 0)),
      ),
    );
  if (options.indices) prim.setIndices(accessor('SCALAR', new Uint16Array(options.indices)));
  if (options.uvs) prim.setAttribute('TEXCOORD_0', accessor('VEC2', new Float32Array(options.uvs)));
  if (options.texture) {
    const texture = doc.createTexture('tex').setImage(options.texture).setMimeType('image/png');
    const material = doc
      .createMaterial('mat')
      .setMetallicFactor(0)
      .setBaseColorTexture(texture)
      .setNormalTexture(texture);
    prim.setMaterial(material);
  }
  const node = doc.createNode('n').setMesh(doc.createMesh('m').addPrimitive(prim));
  doc.createScene('s').addChild(node);
  return io.writeJSON(doc);
}

/** Triangles of a mesh as index triples, and their total area. */
function triangles(mesh: { positions: Float32Array; indices?: Uint16Array | Uint32Array }): {
  list: number[][];
  area: number;
} {
  const idx = mesh.indices ? [...mesh.indices] : [...Array(mesh.positions.length / 3).keys()];
  const list: number[][] = [];
  let area = 0;
  const p = mesh.positions;
  for (let i = 0; i < idx.length; i += 3) {
    const [a, b, c] = [idx[i]!, idx[i + 1]!, idx[i + 2]!];
    list.push([a, b, c]);
    const ux = p[3 * b]! - p[3 * a]!;
    const uy = p[3 * b + 1]! - p[3 * a + 1]!;
    const vx = p[3 * c]! - p[3 * a]!;
    const vy = p[3 * c + 1]! - p[3 * a + 1]!;
    // Signed: counter-clockwise seen from +Z is positive.
    area += (ux * vy - uy * vx) / 2;
  }
  return { list, area };
}

describe('glTF triangle strips and fans become the specification’s triangles', () => {
  test('TRIANGLE_STRIP: triangle i is (i, i+1+i%2, i+2−i%2), degenerate restarts dropped, winding kept', async () => {
    // A zigzag over a 2×2 square, then a restart (3, 2, 2, 2: four degenerate triangles) into a second square to the right.
    const positions = [-1, 1, 0, -1, -1, 0, 1, 1, 0, 1, -1, 0, 3, 1, 0, 3, -1, 0];
    const { json, resources } = await primitiveFile(5, positions, { indices: [0, 1, 2, 3, 3, 2, 2, 2, 4, 3, 5] });
    const model = await loadGLTF(json as unknown as Record<string, unknown>, { resources });
    const { list, area } = triangles(model.meshes[0]!);
    assert.deepEqual(list, [
      [0, 1, 2],
      [1, 3, 2],
      [2, 3, 4],
      [4, 3, 5],
    ]);
    assert.equal(area, 8, 'two 2×2 squares, all counter-clockwise');
    assert.deepEqual(model.warnings, []);
  });

  test('TRIANGLE_STRIP without indices and TRIANGLE_FAN: same squares, counter-clockwise', async () => {
    const strip = await primitiveFile(5, [-1, 1, 0, -1, -1, 0, 1, 1, 0, 1, -1, 0]);
    const s = triangles(
      (await loadGLTF(strip.json as unknown as Record<string, unknown>, { resources: strip.resources })).meshes[0]!,
    );
    assert.deepEqual(s.list, [
      [0, 1, 2],
      [1, 3, 2],
    ]);
    assert.equal(s.area, 4);
    // A fan around the centre: triangle i is (i+1, i+2, 0).
    const fan = await primitiveFile(6, [0, 0, 0, -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0], {
      indices: [0, 1, 2, 3, 4, 1],
    });
    const f = triangles(
      (await loadGLTF(fan.json as unknown as Record<string, unknown>, { resources: fan.resources })).meshes[0]!,
    );
    assert.deepEqual(f.list, [
      [1, 2, 0],
      [2, 3, 0],
      [3, 4, 0],
      [4, 1, 0],
    ]);
    assert.equal(f.area, 4);
  });

  test('POINTS, LINES, LINE_STRIP and LINE_LOOP become meshes of points and of the same segments', async () => {
    const square = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0];
    for (const [mode, primitive, elements] of [
      [0, 'points', [0, 1, 2, 3]],
      [1, 'lines', [0, 1, 2, 3]],
      [3, 'lines', [0, 1, 1, 2, 2, 3]],
      [2, 'lines', [0, 1, 1, 2, 2, 3, 3, 0]],
    ] as const) {
      const { json, resources } = await primitiveFile(mode, square);
      const model = await loadGLTF(json as unknown as Record<string, unknown>, { resources });
      assert.deepEqual(model.warnings, []);
      const mesh = model.meshes[0]!;
      assert.equal(mesh.primitive, primitive);
      assert.equal(mesh.triangleCount, 0);
      assert.deepEqual(mesh.indices ? [...mesh.indices] : [0, 1, 2, 3], elements, `mode ${mode}`);
      // Drawn unlit: the shape has its material, no surface shading.
      assert.ok(model.shapes[0]!.attributes.every((a) => a.attributeType !== 'surface-shader'));
    }
  });

  test('a mode glTF does not define is refused naming the primitive and the mode', async () => {
    const { json, resources } = await primitiveFile(4, [0, 0, 0, 1, 0, 0, 1, 1, 0]);
    (json.meshes![0]!.primitives[0] as { mode: number }).mode = 9;
    await assert.rejects(
      loadGLTF(json as unknown as Record<string, unknown>, { resources }),
      (e: unknown) =>
        e instanceof GLTFImportError &&
        /primitives\[0\]\.mode: is 9; expected one of 0, 1, 2, 3, 4, 5, 6/.test(e.message),
    );
  });
});

function png(width: number, height: number, rgba: readonly number[]): Uint8Array {
  const image = new PNG({ width, height });
  image.data.set(rgba);
  return new Uint8Array(PNG.sync.write(image));
}

describe('KHR_texture_transform is applied to the uvs', () => {
  // A quad over the view, uv (0, 0) at its top-left as glTF lays images out.
  const positions = [-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0];
  const uvs = [0, 0, 1, 0, 0, 1, 1, 1];
  const indices = [0, 2, 3, 0, 3, 1];
  // 2×2 image, rows top to bottom: red, green / blue, white.
  const image = png(2, 2, [255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255]);

  async function withTransform(transform: Record<string, unknown>, normalTransform?: Record<string, unknown>) {
    const { json, resources } = await primitiveFile(4, positions, { indices, uvs, texture: image });
    const material = json.materials![0]!;
    material.pbrMetallicRoughness!.baseColorTexture!.extensions = { KHR_texture_transform: transform };
    material.normalTexture!.extensions = { KHR_texture_transform: normalTransform ?? transform };
    json.extensionsUsed = ['KHR_texture_transform'];
    json.extensionsRequired = ['KHR_texture_transform'];
    json.samplers = [{ magFilter: 9728, minFilter: 9728, wrapS: 33071, wrapT: 33071 }];
    json.textures![0]!.sampler = 0;
    return loadGLTF(json as unknown as Record<string, unknown>, { resources, materials: 'blinn-phong' });
  }

  test("the extension's worked example (offset (0, 1), rotation π/2, scale ½) maps the quad onto the image's lower-left quadrant, turned", async () => {
    const model = await withTransform({ offset: [0, 1], rotation: Math.PI / 2, scale: [0.5, 0.5] });
    assert.deepEqual(model.warnings, []);
    // glTF uvs (0,0) (1,0) (0,1) (1,1) → (0,1) (0,½) (½,1) (½,½); effectgraph's v is 1 − glTF's.
    const expected = [0, 0, 0, 0.5, 0.5, 0, 0.5, 0.5];
    const got = [...model.meshes[0]!.uvs!];
    for (const [i, v] of got.entries())
      assert.ok(Math.abs(v - expected[i]!) < 1e-6, `uv ${i}: ${v}, expected ${expected[i]}`);
  });

  test('offset (½, 0), scale (½, 1) shows the right half of the image: green over white', async () => {
    const model = await withTransform({ offset: [0.5, 0], scale: [0.5, 1] });
    const renderer = new Renderer(device);
    try {
      const camera = squareView();
      renderer.render(new Scene([new AmbientLight({ intensity: 1 }), model.root]), camera);
      const pixels = device.readPixels();
      const at = (x: number, y: number) => [...pixels.subarray(4 * (y * size + x), 4 * (y * size + x) + 3)];
      // readPixels rows run bottom to top: y = 24 is the upper half.
      const corners = { topLeft: at(8, 24), topRight: at(24, 24), bottomLeft: at(8, 8), bottomRight: at(24, 8) };
      console.log(`texture transform: quad corners ${JSON.stringify(corners)}`);
      for (const c of [corners.topLeft, corners.topRight]) assert.deepEqual(c, [0, 255, 0]);
      for (const c of [corners.bottomLeft, corners.bottomRight]) assert.deepEqual(c, [255, 255, 255]);
    } finally {
      renderer.dispose();
    }
  });

  test('a texture of the material with another transform is named in a warning; bad values are refused', async () => {
    const model = await withTransform({ offset: [0.5, 0] }, { offset: [0, 0.5] });
    assert.ok(
      model.warnings.some((w) => /normalTexture has another KHR_texture_transform/.test(w)),
      model.warnings.join('\n'),
    );
    await assert.rejects(withTransform({ scale: [1] }), /KHR_texture_transform scale is \[1\], not two finite numbers/);
  });
});
