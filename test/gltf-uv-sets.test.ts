/**
 * uv sets of glTF textures under PBR: every texture slot may read either of the mesh's
 * two sets, whichever TEXCOORD_n they are. Each slot's 2×2 texture read from the second
 * set of a quad must render exactly as the same texture read from the first set of a
 * quad whose uvs are those (0 px difference), and differently from the same texture at
 * the other set (so the test tells the sets apart). A texture on a third set is left
 * out with a warning that names its slot and set.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { Document, type Material as GLTFMaterial, type Texture as GLTFTexture, WebIO } from '@gltf-transform/core';
import { PNG } from 'pngjs';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { loadGLTF } from '../src/gltf-node.js';
import { Renderer } from '../src/renderer.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { squareView } from './helpers/square-view.js';

const size = 32;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const camera = squareView();

type Slot = 'baseColorTexture' | 'normalTexture' | 'metallicRoughnessTexture' | 'occlusionTexture' | 'emissiveTexture';

/** Each slot's 2×2 texture (RGBA, rows top first): four texels that shade apart. */
const TEXELS: Record<Slot, number[]> = {
  baseColorTexture: [230, 40, 40, 255, 40, 200, 60, 255, 50, 80, 230, 255, 240, 220, 60, 255],
  // Normals tilted right, left, up and down (tangent space, n * 0.5 + 0.5).
  normalTexture: [200, 128, 230, 255, 56, 128, 230, 255, 128, 200, 230, 255, 128, 56, 230, 255],
  // G roughness, B metallic.
  metallicRoughnessTexture: [0, 40, 0, 255, 0, 255, 0, 255, 0, 90, 255, 255, 0, 200, 128, 255],
  occlusionTexture: [255, 0, 0, 255, 60, 0, 0, 255, 150, 0, 0, 255, 20, 0, 0, 255],
  emissiveTexture: [255, 60, 0, 255, 0, 180, 255, 255, 90, 255, 90, 255, 30, 30, 30, 255],
};

/** uv set P maps the image upright, Q transposed (u = v of P, v = u of P). */
const P = new Float32Array([0, 0, 1, 0, 0, 1, 1, 1]);
const Q = new Float32Array([0, 0, 0, 1, 1, 0, 1, 1]);

const png = (width: number, height: number, rgba: number[]) => {
  const image = new PNG({ width, height });
  image.data.set(rgba);
  return new Uint8Array(PNG.sync.write(image));
};

function setTexture(material: GLTFMaterial, slot: Slot, texture: GLTFTexture, texCoord: number): void {
  if (slot === 'baseColorTexture')
    material.setBaseColorTexture(texture).getBaseColorTextureInfo()!.setTexCoord(texCoord);
  if (slot === 'normalTexture') material.setNormalTexture(texture).getNormalTextureInfo()!.setTexCoord(texCoord);
  if (slot === 'metallicRoughnessTexture')
    material.setMetallicRoughnessTexture(texture).getMetallicRoughnessTextureInfo()!.setTexCoord(texCoord);
  if (slot === 'occlusionTexture')
    material.setOcclusionTexture(texture).getOcclusionTextureInfo()!.setTexCoord(texCoord);
  if (slot === 'emissiveTexture') material.setEmissiveTexture(texture).getEmissiveTextureInfo()!.setTexCoord(texCoord);
}

/**
 * A quad with TEXCOORD_n = `sets[n]`, `slot`'s texture on set `texCoord` and, for each
 * of `plain`, a white 1×1 texture (which changes no colour) in that slot on its set.
 */
async function quad(
  sets: (Float32Array | undefined)[],
  slot: Slot,
  texCoord: number,
  plain: [Slot, number][] = [],
  third?: [Slot, number],
) {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC2' | 'VEC3' | 'SCALAR', array: Float32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const image = (name: string, w: number, h: number, rgba: number[]) =>
    doc
      .createTexture(name)
      .setImage(png(w, h, rgba))
      .setMimeType('image/png');
  const material = doc
    .createMaterial('probe')
    .setMetallicFactor(1)
    .setRoughnessFactor(0.6)
    .setBaseColorFactor([0.5, 0.5, 0.5, 1]);
  if (slot === 'emissiveTexture') material.setEmissiveFactor([0.5, 0.5, 0.5]);
  if (slot === 'metallicRoughnessTexture') material.setRoughnessFactor(1);
  setTexture(material, slot, image(slot, 2, 2, TEXELS[slot]), texCoord);
  for (const [other, set] of plain)
    setTexture(material, other, image(`plain ${other}`, 1, 1, [255, 255, 255, 255]), set);
  if (third) setTexture(material, third[0], image(`third ${third[0]}`, 2, 2, TEXELS[third[0]]), third[1]);
  const prim = doc
    .createPrimitive()
    .setAttribute('POSITION', accessor('VEC3', new Float32Array([-1, 1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0])))
    .setAttribute('NORMAL', accessor('VEC3', new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1])))
    .setIndices(accessor('SCALAR', new Uint16Array([0, 2, 3, 0, 3, 1])))
    .setMaterial(material);
  sets.forEach((uvs, n) => {
    if (uvs) prim.setAttribute(`TEXCOORD_${n}`, accessor('VEC2', uvs));
  });
  doc.createScene('s').addChild(doc.createNode('n').setMesh(doc.createMesh('m').addPrimitive(prim)));
  const { json, resources } = await new WebIO().writeJSON(doc);
  json.samplers = [{ magFilter: 9728, minFilter: 9728 }];
  for (const texture of json.textures!) texture.sampler = 0;
  return loadGLTF(json as unknown as Record<string, unknown>, { resources });
}

function render(model: Awaited<ReturnType<typeof quad>>): Uint8Array {
  const renderer = new Renderer(device);
  try {
    const lights = [
      new AmbientLight({ intensity: 0.3 }),
      new DirectionalLight({ direction: [-0.5, -0.4, -1], intensity: 0.4 }),
    ];
    renderer.render(new Scene([...lights, model.root]), camera);
    return device.readPixels();
  } finally {
    renderer.dispose();
  }
}

/** Pixels whose colour differs, and the largest channel difference. */
function difference(a: Uint8Array, b: Uint8Array): { pixels: number; max: number } {
  let pixels = 0;
  let max = 0;
  for (let i = 0; i < a.length; i += 4) {
    let d = 0;
    for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a[i + c]! - b[i + c]!));
    if (d > 0) pixels++;
    max = Math.max(max, d);
  }
  return { pixels, max };
}

/** What the second set's slot becomes in PBRShading.uvs1Maps (the base colour decides the first set). */
const SECOND_SET_MAP: Partial<Record<Slot, string>> = {
  normalTexture: 'normalMap',
  metallicRoughnessTexture: 'metallicRoughnessMap',
  occlusionTexture: 'occlusionMap',
  emissiveTexture: 'emissiveMap',
};

const cases: { slot: Slot; plain: Slot; set: number }[] = [
  { slot: 'baseColorTexture', plain: 'occlusionTexture', set: 1 },
  { slot: 'normalTexture', plain: 'baseColorTexture', set: 1 },
  { slot: 'metallicRoughnessTexture', plain: 'baseColorTexture', set: 1 },
  { slot: 'occlusionTexture', plain: 'baseColorTexture', set: 1 },
  { slot: 'emissiveTexture', plain: 'baseColorTexture', set: 1 },
  // Two sets need not be the first two.
  { slot: 'normalTexture', plain: 'baseColorTexture', set: 2 },
  { slot: 'occlusionTexture', plain: 'baseColorTexture', set: 3 },
];

for (const { slot, plain, set } of cases) {
  test(`a ${slot} on TEXCOORD_${set} renders as the same texture on TEXCOORD_0 with those uvs`, async () => {
    const sets: (Float32Array | undefined)[] = [P];
    sets[set] = Q;
    // The texture reads Q from the second set; another texture (white) reads P from TEXCOORD_0.
    const second = await quad(sets, slot, set, [[plain, 0]]);
    assert.deepEqual(second.warnings, []);
    const shading = second.shapes[0]!.attributes.find((a): a is PBRShading => a instanceof PBRShading)!;
    const secondMap = SECOND_SET_MAP[slot];
    if (secondMap) {
      assert.ok(second.meshes[0]!.uvs1, 'the mesh carries a second uv set');
      assert.deepEqual(shading.uvs1Maps, [secondMap]);
    }
    // The reference: the texture alone, on TEXCOORD_0 holding Q.
    const reference = await quad([Q], slot, 0);
    assert.deepEqual(reference.warnings, []);
    assert.equal(reference.meshes[0]!.uvs1, undefined);
    // The texture at the other set: what a draw reading the wrong set shows.
    const misplaced = await quad([P], slot, 0);
    const image = render(second);
    const off = difference(image, render(reference));
    const apart = difference(image, render(misplaced));
    console.log(
      `${slot} on TEXCOORD_${set}: ${off.pixels} of ${size * size} px differ from the texture on TEXCOORD_0 with the same uvs (max ${off.max}/255); at the other set's uvs ${apart.pixels} px differ (max ${apart.max}/255)`,
    );
    assert.equal(off.pixels, 0, `${off.pixels} px differ (max ${off.max}/255)`);
    assert.ok(apart.pixels > 100 && apart.max > 8, 'the two uv sets place the texels differently');
  });
}

test('a texture on a third uv set is left out with a warning naming its slot and set', async () => {
  const model = await quad([P, Q, P], 'occlusionTexture', 1, [['baseColorTexture', 0]], ['emissiveTexture', 2]);
  assert.deepEqual(model.warnings, [
    'materials[0] "probe": its emissiveTexture reads TEXCOORD_2, a third uv set besides TEXCOORD_0 and TEXCOORD_1 of its other textures; effectgraph meshes carry two uv sets, so it is left out',
  ]);
  const shading = model.shapes[0]!.attributes.find((a): a is PBRShading => a instanceof PBRShading)!;
  assert.equal(shading.map('emissiveMap'), undefined);
  assert.deepEqual(shading.uvs1Maps, ['occlusionMap']);
});
