/**
 * glTF vertex colours (COLOR_0) on a hand-built quad: red along its top edge, blue
 * along its bottom, as normalised bytes (VEC4) and as floats (VEC3). Unlit, a pixel is
 * the base factor times the colour interpolated linearly between the edges, compared
 * with that interpolation on the CPU; lit, the colour multiplies the base colour too.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { linearToSrgb } from '../src/scene/color.js';
import { AmbientLight } from '../src/scene/light.js';
import { Group } from '../src/scene/group.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { Renderer } from '../src/renderer.js';
import { squareView } from './helpers/square-view.js';

const size = 32;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const io = new WebIO();
const camera = squareView();

async function colouredQuad(kind: 'bytes' | 'floats', unlit: boolean, extraSet = false) {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC3' | 'VEC4' | 'SCALAR', array: Float32Array | Uint16Array | Uint8Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const colors =
    kind === 'bytes'
      ? accessor(
          'VEC4',
          new Uint8Array([255, 0, 0, 255, 255, 0, 0, 255, 0, 0, 255, 255, 0, 0, 255, 255]),
        ).setNormalized(true)
      : accessor('VEC3', new Float32Array([1, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1]));
  const material = doc.createMaterial('paint').setBaseColorFactor([0.8, 0.6, 0.9, 1]).setMetallicFactor(0);
  const prim = doc
    .createPrimitive()
    .setAttribute('POSITION', accessor('VEC3', new Float32Array([-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0])))
    .setAttribute('NORMAL', accessor('VEC3', new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1])))
    .setAttribute('COLOR_0', colors)
    .setIndices(accessor('SCALAR', new Uint16Array([0, 2, 3, 0, 3, 1])))
    .setMaterial(material);
  if (extraSet) prim.setAttribute('COLOR_1', accessor('VEC3', new Float32Array(12)));
  doc.createScene('s').addChild(doc.createNode('n').setMesh(doc.createMesh('m').addPrimitive(prim)));
  const { json, resources } = await io.writeJSON(doc);
  if (unlit) {
    json.materials![0]!.extensions = { KHR_materials_unlit: {} };
    json.extensionsUsed = ['KHR_materials_unlit'];
  }
  return loadGLTF(json as unknown as Record<string, unknown>, { resources });
}

for (const kind of ['bytes', 'floats'] as const) {
  test(`COLOR_0 as ${kind === 'bytes' ? 'normalised bytes (VEC4)' : 'floats (VEC3)'} multiplies the base colour, interpolated linearly`, async () => {
    const model = await colouredQuad(kind, true);
    assert.deepEqual(model.warnings, []);
    assert.equal(model.meshes[0]!.colors!.length, 16);
    const renderer = new Renderer(device);
    try {
      renderer.render(new Scene([model.root]), camera);
      const pixels = device.readPixels();
      let worst = 0;
      for (let y = 0; y < size; y++) {
        // Pixel row y (bottom first) has its centre at t = (y + 0.5) / size from the bottom (blue) edge.
        const t = (y + 0.5) / size;
        const want = [0.8 * t, 0, 0.9 * (1 - t)].map((c) => 255 * linearToSrgb(c));
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(pixels[4 * (y * size + 16) + c]! - want[c]!));
      }
      console.log(`vertex colours (${kind}), unlit: worst ${worst.toFixed(2)}/255 from the linear interpolation`);
      assert.ok(worst <= 1, `a pixel is ${worst.toFixed(2)}/255 off`);
      // Lit by white ambient light (with PBR's white specular on top) the colours still show: red at the top, blue at the bottom.
      const lit = await colouredQuad(kind, false);
      renderer.render(new Scene([new AmbientLight({ intensity: 1 }), lit.root]), camera);
      const p = device.readPixels();
      const top = [...p.subarray(4 * ((size - 2) * size + 16), 4 * ((size - 2) * size + 16) + 3)];
      const bottom = [...p.subarray(4 * (1 * size + 16), 4 * (1 * size + 16) + 3)];
      assert.ok(top[0]! > top[2]! + 100 && bottom[2]! > bottom[0]! + 100, `top ${top}, bottom ${bottom}`);
    } finally {
      renderer.dispose();
    }
  });
}

test('a second colour set is named in a warning', async () => {
  const model = await colouredQuad('floats', true, true);
  assert.ok(
    model.warnings.some((w) => /attributes COLOR_1 are not imported/.test(w)),
    model.warnings.join('\n'),
  );
});

test('vertex colours go through scene files', async () => {
  const model = await colouredQuad('floats', false);
  const saved = saveScene(new Scene([model.root]));
  const loaded = loadScene(saved).scene;
  const shapes: Shape[] = [];
  const walk = (node: unknown) => {
    if (node instanceof Shape) shapes.push(node);
    if (node instanceof Group) for (const child of node.children) walk(child);
  };
  walk(loaded);
  assert.deepEqual([...shapes[0]!.geometry.colors!], [...model.meshes[0]!.colors!]);
});
