/**
 * KHR_materials_unlit: a hand-built glTF quad whose material is unlit shows its base
 * colour (factor times texture) exactly, under no light, under a bright sun and under
 * a shadowed light (a light pass adds nothing to it); the same material lit differs.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { PNG } from 'pngjs';
import { loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { DirectionalLight } from '../src/scene/light.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Renderer } from '../src/renderer.js';
import { squareView } from './helpers/square-view.js';

const size = 32;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const io = new WebIO();
const camera = squareView();

async function unlitQuad(unlit: boolean) {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC2' | 'VEC3' | 'SCALAR', array: Float32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  // 1×2 image: top texel white, bottom texel half grey (sRGB 188 ≈ linear 0.5).
  const image = new PNG({ width: 1, height: 2 });
  image.data.set([255, 255, 255, 255, 188, 188, 188, 255]);
  const texture = doc
    .createTexture('t')
    .setImage(new Uint8Array(PNG.sync.write(image)))
    .setMimeType('image/png');
  const material = doc
    .createMaterial('paint')
    .setBaseColorFactor([0.2, 0.5, 0.8, 1])
    .setMetallicFactor(0)
    .setBaseColorTexture(texture);
  const prim = doc
    .createPrimitive()
    .setAttribute('POSITION', accessor('VEC3', new Float32Array([-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0])))
    .setAttribute('NORMAL', accessor('VEC3', new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1])))
    .setAttribute('TEXCOORD_0', accessor('VEC2', new Float32Array([0, 0, 1, 0, 0, 1, 1, 1])))
    .setIndices(accessor('SCALAR', new Uint16Array([0, 2, 3, 0, 3, 1])))
    .setMaterial(material);
  doc.createScene('s').addChild(doc.createNode('n').setMesh(doc.createMesh('m').addPrimitive(prim)));
  const { json, resources } = await io.writeJSON(doc);
  json.samplers = [{ magFilter: 9728, minFilter: 9728 }];
  json.textures![0]!.sampler = 0;
  if (unlit) {
    json.materials![0]!.extensions = { KHR_materials_unlit: {} };
    json.extensionsUsed = ['KHR_materials_unlit'];
    json.extensionsRequired = ['KHR_materials_unlit'];
  }
  return loadGLTF(json as unknown as Record<string, unknown>, { resources });
}

test('an unlit glTF material shows factor × texture whatever the lights and shadows', async () => {
  const model = await unlitQuad(true);
  assert.deepEqual(model.warnings, []);
  const shading = model.shapes[0]!.attributes.find((a) => a instanceof PBRShading) as PBRShading;
  assert.equal(shading.unlit, true);
  const expected = (grey: number) => [0.2, 0.5, 0.8].map((c) => 255 * linearToSrgb(c * grey));
  const grey = srgbToLinear(188 / 255);
  const sun = new DirectionalLight({ direction: [0.3, -0.2, -1], intensity: 5 });
  const renderer = new Renderer(device);
  try {
    const lights = {
      none: [],
      'a bright sun': [sun],
      'a shadowed sun': [sun, new ShadowCasting({ light: sun }), new Shadowed({ light: sun })],
    };
    for (const [what, before] of Object.entries(lights)) {
      renderer.render(new Scene([...before, model.root]), camera);
      const pixels = device.readPixels();
      let worst = 0;
      for (const [y, g] of [
        [24, 1],
        [8, grey],
      ] as const) {
        const want = expected(g);
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(pixels[4 * (y * size + 16) + c]! - want[c]!));
      }
      console.log(`unlit under ${what}: worst ${worst.toFixed(2)}/255 from base factor × texel`);
      assert.ok(worst <= 1, `under ${what} a pixel is ${worst.toFixed(2)}/255 off`);
    }
    // Lit, the same material under the sun is another colour: the test sees the difference.
    const lit = await unlitQuad(false);
    renderer.render(new Scene([sun, lit.root]), camera);
    const top = device.readPixels().subarray(4 * (24 * size + 16), 4 * (24 * size + 16) + 3);
    assert.ok(Math.abs(top[0]! - expected(1)[0]!) > 10, `lit top pixel ${[...top]}`);
  } finally {
    renderer.dispose();
  }
});

test('PBRShading unlit goes through scene files', () => {
  const scene = loadScene(saveScene(new Scene([new PBRShading({ name: 'flat', unlit: true })])));
  assert.equal((scene.scene.children[0] as PBRShading).unlit, true);
  assert.throws(() => new PBRShading({ unlit: 1 as unknown as boolean }), /PBRShading #\d+\.unlit/);
});
