/**
 * glTF 2.0 / GLB import (issue 11). The files are made in the test with
 * @gltf-transform/core's Document API and written as GLB (or .gltf JSON), then read by
 * `loadGLTF`. Each behaviour is checked against an independent expectation: world
 * matrices against gltf-transform's own, rendered colours against the linear → sRGB
 * value of the factor, texture placement against glTF's uv convention, the bunny's
 * geometry against the `bunny` package and its image against the ray tracer of the
 * source mesh, and every error message for the name of what is at fault.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { Document, WebIO, type Node as GLTFNode } from '@gltf-transform/core';
import { positions as bunnyPositions, cells as bunnyCells } from 'bunny';
import { PNG } from 'pngjs';
import { GLTFImportError, loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { AmbientLight, DirectionalLight, SpotLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Bumpmap } from '../src/scene/surface-shading.js';
import { Texture } from '../src/scene/texture.js';
import { inspect } from '../src/techniques/core/inspection.js';
import { IdPass } from '../src/techniques/picking/id-pass.js';
import { Renderer } from '../src/renderer.js';
import { bunnyModel } from '../demos/shared/bunny-model.js';
import {
  compareLabels,
  depthError,
  formatDepthError,
  formatLabelMismatch,
  silhouetteBand,
} from './reference/metrics.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

const size = 64;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const io = new WebIO();

/** A unit quad in z = 0 facing +Z, uv (0, 0) at its top-left corner as glTF lays images out. */
function quad(doc: Document, name: string, options: { uvs?: boolean; normals?: boolean } = {}) {
  const buffer = doc.getRoot().listBuffers()[0] ?? doc.createBuffer();
  const prim = doc
    .createPrimitive()
    .setAttribute(
      'POSITION',
      doc
        .createAccessor()
        .setType('VEC3')
        .setBuffer(buffer)
        .setArray(new Float32Array([-1, 1, 0, 1, 1, 0, 1, -1, 0, -1, -1, 0])),
    )
    .setIndices(
      doc
        .createAccessor()
        .setType('SCALAR')
        .setBuffer(buffer)
        .setArray(new Uint16Array([0, 3, 2, 0, 2, 1])),
    );
  if (options.normals ?? true)
    prim.setAttribute(
      'NORMAL',
      doc
        .createAccessor()
        .setType('VEC3')
        .setBuffer(buffer)
        .setArray(new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1])),
    );
  if (options.uvs)
    prim.setAttribute(
      'TEXCOORD_0',
      doc
        .createAccessor()
        .setType('VEC2')
        .setBuffer(buffer)
        .setArray(new Float32Array([0, 0, 1, 0, 1, 1, 0, 1])),
    );
  return { mesh: doc.createMesh(name).addPrimitive(prim), prim };
}

function singleNodeDoc(name: string, configure: (doc: Document, node: GLTFNode) => void): Document {
  const doc = new Document();
  doc.createBuffer();
  const node = doc.createNode(name);
  configure(doc, node);
  doc.createScene('scene').addChild(node);
  return doc;
}

function png(width: number, height: number, rgba: readonly number[]): Uint8Array {
  const image = new PNG({ width, height });
  image.data.set(rgba);
  return new Uint8Array(PNG.sync.write(image));
}

/** Imports with the Blinn-Phong mapping, which the tests of that mapping check. */
const loadBlinnPhong = (source: Parameters<typeof loadGLTF>[0], options: Parameters<typeof loadGLTF>[1] = {}) =>
  loadGLTF(source, { ...options, materials: 'blinn-phong' });

/** Renders `root` lit by ambient light only (so a pixel is diffuse × ambient + emissive), seen straight on. */
function renderFlat(
  root: import('../src/scene/group.js').Group,
  background: [number, number, number, number] = [0, 0, 0, 1],
): Uint8Array {
  const scene = new Scene([new AmbientLight({ intensity: 1 }), root], { background });
  const camera = new OrthographicCamera({
    left: -1.25,
    right: 1.25,
    bottom: -1.25,
    top: 1.25,
    position: [0, 0, 5],
    target: [0, 0, 0],
    near: 1,
    far: 10,
  });
  const renderer = new Renderer(device);
  try {
    renderer.render(scene, camera);
    return device.readPixels();
  } finally {
    renderer.dispose();
  }
}

/** The RGB at normalised window coordinates (x right, y up, 0…1). */
function pixelAt(pixels: Uint8Array, x: number, y: number): [number, number, number] {
  const p = (Math.floor(y * size) * size + Math.floor(x * size)) * 4;
  return [pixels[p]!, pixels[p + 1]!, pixels[p + 2]!];
}

const srgb8 = (linear: number) => Math.round(255 * linearToSrgb(linear));

function expectColor(name: string, got: readonly number[], want: readonly number[], tolerance: number): void {
  const error = Math.max(...got.map((g, i) => Math.abs(g - want[i]!)));
  console.log(
    `${name}: rendered ${got.join(', ')}, expected ${want.join(', ')}; max error ${error} (tolerance ${tolerance})`,
  );
  assert.ok(error <= tolerance, `${name}: rendered ${got.join(', ')}, expected ${want.join(', ')}`);
}

describe('glTF import: hierarchy and transforms', () => {
  test('nodes become named groups whose shapes have the world matrices gltf-transform computes (TRS and matrix)', async () => {
    const doc = new Document();
    doc.createBuffer();
    const { mesh } = quad(doc, 'panel');
    const parent = doc
      .createNode('arm')
      .setTranslation([1, 2, -3])
      .setRotation([0, Math.sin(0.3), 0, Math.cos(0.3)])
      .setScale([2, 2, 2]);
    const child = doc.createNode('hand').setMatrix([0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0.5, 0, 0, 1]).setMesh(mesh);
    const grandchild = doc.createNode('finger').setTranslation([0, 0, 1]).setScale([1, 0.5, 1]).setMesh(mesh);
    const unnamed = doc.createNode().setTranslation([4, 0, 0]).setMesh(mesh);
    parent.addChild(child);
    child.addChild(grandchild);
    doc.createScene('rig').addChild(parent).addChild(unnamed);
    const model = await loadGLTF(await io.writeBinary(doc));
    assert.equal(model.root.name, 'rig');
    assert.deepEqual(
      model.shapes.map((s) => s.name),
      ['hand', 'finger', 'nodes[3]'],
    );
    assert.equal(model.meshes.length, 1, 'one glTF mesh drawn by three nodes is one mesh');
    const inspection = inspect(model.root);
    let worst = 0;
    for (const [shape, node] of [
      [model.shapes[0]!, child],
      [model.shapes[1]!, grandchild],
      [model.shapes[2]!, unnamed],
    ] as const) {
      const got = inspection.shapes.find((s) => s.shape === shape)!.worldMatrix;
      const want = node.getWorldMatrix();
      for (let i = 0; i < 16; i++) worst = Math.max(worst, Math.abs(got[i]! - want[i]!));
    }
    console.log(
      `world matrices of 3 shapes against gltf-transform's getWorldMatrix: max difference ${worst.toExponential(2)}`,
    );
    assert.ok(worst < 1e-6, `world matrices differ by ${worst}`);
    assert.equal(model.nodes[0]?.name, 'arm');
  });

  test('cameras are placed at their node looking down −Z; punctual lights shine from their node as beacons', async () => {
    const doc = singleNodeDoc('rig', (d, node) => {
      node.setTranslation([0, 0, 4]);
      node.setCamera(
        d.createCamera('eye').setType('perspective').setYFov(0.7).setZNear(0.5).setZFar(50).setAspectRatio(1.5),
      );
    });
    const { json, resources } = await io.writeJSON(doc);
    // KHR_lights_punctual written by hand: the core package has no extension classes.
    json.extensionsUsed = ['KHR_lights_punctual'];
    json.extensions = {
      KHR_lights_punctual: {
        lights: [
          {
            name: 'lamp',
            type: 'spot',
            color: [1, 0.5, 0.25],
            intensity: 3,
            spot: { innerConeAngle: 0.2, outerConeAngle: 0.4 },
          },
        ],
      },
    };
    json.nodes![0]!.extensions = { KHR_lights_punctual: { light: 0 } };
    const model = await loadGLTF(json as unknown as Record<string, unknown>, { resources });
    const camera = model.cameras[0]!;
    assert.equal(camera.name, 'eye');
    assert.ok(camera.camera instanceof PerspectiveCamera);
    assert.deepEqual([...camera.camera.position], [0, 0, 4]);
    assert.deepEqual([...camera.camera.target], [0, 0, 3]);
    assert.equal(camera.camera.fovY, 0.7);
    assert.equal(camera.aspectRatio, 1.5);
    const light = model.lights[0]!;
    assert.ok(light instanceof SpotLight);
    assert.equal(light.name, 'lamp');
    assert.equal(light.angle, 0.4);
    assert.ok(Math.abs(light.penumbra - 0.5) < 1e-12);
    assert.deepEqual(
      light.color.map((c) => Number(srgbToLinear(c).toFixed(6))),
      [1, 0.5, 0.25],
    );
    const placed = inspect(model.root).lights[0]!;
    assert.deepEqual([...placed.worldPosition!], [0, 0, 4]);
    assert.deepEqual([...placed.worldDirection!], [0, 0, -1]);
    assert.equal(
      model.root.children[0],
      light,
      'the light stands first in the root group, so it lights the whole model',
    );
  });
});

describe('glTF import: materials', () => {
  test('baseColorFactor renders as its linear → sRGB value; metallic takes its share out of the diffuse colour', async () => {
    const base = [0.2, 0.5, 0.8] as const;
    for (const metallic of [0, 0.5]) {
      const doc = singleNodeDoc('panel', (d, node) => {
        const { mesh, prim } = quad(d, 'quad');
        prim.setMaterial(
          d
            .createMaterial('paint')
            .setBaseColorFactor([...base, 1])
            .setMetallicFactor(metallic)
            .setRoughnessFactor(1),
        );
        node.setMesh(mesh);
      });
      const model = await loadBlinnPhong(await io.writeBinary(doc));
      const got = pixelAt(renderFlat(model.root), 0.5, 0.5);
      expectColor(
        `baseColorFactor ${base.join(', ')} metallic ${metallic}`,
        got,
        base.map((c) => srgb8(c * (1 - metallic))),
        1,
      );
    }
  });

  test('emissiveFactor adds its light; a textured material puts the image where glTF uvs put it', async () => {
    // 2 × 2 image, top row red, green; bottom row blue, white.
    const image = png(2, 2, [255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255]);
    const doc = singleNodeDoc('poster', (d, node) => {
      const { mesh, prim } = quad(d, 'quad', { uvs: true });
      const texture = d.createTexture('checker').setImage(image).setMimeType('image/png');
      const material = d
        .createMaterial('print')
        .setBaseColorTexture(texture)
        .setMetallicFactor(0)
        .setEmissiveFactor([0.1, 0.1, 0.1]);
      material.getBaseColorTextureInfo()!.setMagFilter(9728).setMinFilter(9728);
      prim.setMaterial(material);
      node.setMesh(mesh);
    });
    const model = await loadBlinnPhong(await io.writeBinary(doc));
    assert.ok(model.shapes[0]!.attributes.some((a) => a instanceof Texture));
    const pixels = renderFlat(model.root);
    const texels: [string, number, number, number[]][] = [
      ['top left (image top left)', 0.3, 0.7, [1, 0, 0]],
      ['top right', 0.7, 0.7, [0, 1, 0]],
      ['bottom left', 0.3, 0.3, [0, 0, 1]],
      ['bottom right', 0.7, 0.3, [1, 1, 1]],
    ];
    for (const [where, x, y, texel] of texels) {
      expectColor(
        `texel ${where} + emissive 0.1`,
        pixelAt(pixels, x, y),
        texel.map((c) => srgb8(Math.min(1, c + 0.1))),
        1,
      );
    }
  });

  test('alphaMode BLEND draws the shape transparent, blended in linear light over what is behind it', async () => {
    const doc = singleNodeDoc('glass', (d, node) => {
      const { mesh, prim } = quad(d, 'quad');
      prim.setMaterial(
        d.createMaterial('tinted').setBaseColorFactor([1, 0, 0, 0.25]).setAlphaMode('BLEND').setMetallicFactor(0),
      );
      node.setMesh(mesh);
    });
    const model = await loadBlinnPhong(await io.writeBinary(doc));
    assert.equal(model.materials[0]!.alpha, 0.25);
    const bg = 0.5;
    const got = pixelAt(renderFlat(model.root, [bg, bg, bg, 1]), 0.5, 0.5);
    const behind = srgbToLinear(bg);
    expectColor(
      'BLEND alpha 0.25 red over grey',
      got,
      [srgb8(0.25 + 0.75 * behind), srgb8(0.75 * behind), srgb8(0.75 * behind)],
      2,
    );
  });

  test('alphaMode MASK cuts the texture at alphaCutoff: texels below it show what is behind', async () => {
    // Left column alpha 0.3, right column 0.8; cutoff 0.5.
    const image = png(2, 1, [255, 255, 255, 77, 255, 255, 255, 204]);
    const doc = singleNodeDoc('leaf', (d, node) => {
      const { mesh, prim } = quad(d, 'quad', { uvs: true });
      const texture = d.createTexture('mask').setImage(image).setMimeType('image/png');
      const material = d
        .createMaterial('cutout')
        .setBaseColorTexture(texture)
        .setAlphaMode('MASK')
        .setAlphaCutoff(0.5)
        .setMetallicFactor(0);
      material.getBaseColorTextureInfo()!.setMagFilter(9728).setMinFilter(9728);
      prim.setMaterial(material);
      node.setMesh(mesh);
    });
    const model = await loadBlinnPhong(await io.writeBinary(doc));
    const pixels = renderFlat(model.root, [0, 0, 1, 1]);
    expectColor('MASK texel alpha 0.3 < cutoff: background', pixelAt(pixels, 0.3, 0.5), [0, 0, 255], 1);
    expectColor('MASK texel alpha 0.8 ≥ cutoff: opaque white', pixelAt(pixels, 0.7, 0.5), [255, 255, 255], 1);
  });

  test('KHR_materials_emissive_strength scales the emissive factor; metallicRoughness maps onto specular and shininess', async () => {
    const doc = singleNodeDoc('lamp', (d, node) => {
      const { mesh, prim } = quad(d, 'quad');
      prim.setMaterial(
        d
          .createMaterial('glow')
          .setBaseColorFactor([0.5, 0.25, 1, 1])
          .setEmissiveFactor([0.25, 0.1, 0])
          .setMetallicFactor(0.5)
          .setRoughnessFactor(0.5),
      );
      node.setMesh(mesh);
    });
    const { json, resources } = await io.writeJSON(doc);
    json.extensionsUsed = ['KHR_materials_emissive_strength'];
    json.materials![0]!.extensions = { KHR_materials_emissive_strength: { emissiveStrength: 2 } };
    const m = (await loadBlinnPhong(json as unknown as Record<string, unknown>, { resources })).materials[0]!;
    const close = (got: readonly number[], want: readonly number[]) =>
      got.every((g, k) => Math.abs(g - want[k]!) < 1e-9);
    assert.ok(close(m.linearEmissive(), [0.5, 0.2, 0]), `emissive ${m.linearEmissive()}`);
    assert.ok(close(m.linearDiffuse(), [0.25, 0.125, 0.5]), `diffuse ${m.linearDiffuse()}`);
    // F0 = mix(0.04, base, metallic); shininess 2/α² − 2 at α = roughness² = 0.25.
    assert.ok(close(m.linearSpecular(), [0.27, 0.145, 0.52]), `specular ${m.linearSpecular()}`);
    assert.equal(m.shininess, 30);
  });

  test('normalTexture becomes a Bumpmap with a linear normal map and the scale as strength', async () => {
    const image = png(1, 1, [128, 128, 255, 255]);
    const doc = singleNodeDoc('wall', (d, node) => {
      const { mesh, prim } = quad(d, 'quad', { uvs: true });
      prim.setMaterial(
        d
          .createMaterial('bricks')
          .setNormalTexture(d.createTexture('bumps').setImage(image).setMimeType('image/png'))
          .setNormalScale(0.7),
      );
      node.setMesh(mesh);
    });
    const model = await loadBlinnPhong(await io.writeBinary(doc));
    const bump = model.shapes[0]!.attributes.find((a) => a instanceof Bumpmap) as Bumpmap | undefined;
    assert.ok(bump, 'no Bumpmap');
    assert.equal(bump.normalMap.colorSpace, 'linear');
    assert.equal(bump.strength, 0.7);
  });
});

describe('glTF import: normal maps', () => {
  /**
   * A quad facing the camera (+Z) whose normal map tilts every normal towards the top
   * of the image, n = (0, 0.6, 0.8) in tangent space. glTF's image top is the quad's
   * top (+Y), so a light from above-front must light it more than one from below-front.
   * Expected: light 0.6 × (white diffuse × n·l plus the 0.04 specular of a dielectric × n·h (shininess
   * 1 at roughness 1)), with n decoded from the 8-bit texel.
   */
  for (const tangents of [false, true]) {
    test(`green points up the image${tangents ? ' (with TANGENT)' : ' (generated tangents)'}: lit from above brighter than from below, as computed`, async () => {
      const texel = [128, 204, 230];
      const doc = singleNodeDoc('wall', (d, node) => {
        const { mesh, prim } = quad(d, 'quad', { uvs: true });
        if (tangents)
          prim.setAttribute(
            'TANGENT',
            d
              .createAccessor()
              .setType('VEC4')
              .setBuffer(d.getRoot().listBuffers()[0]!)
              .setArray(new Float32Array([1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1])),
          );
        const map = d
          .createTexture('tilt up')
          .setImage(png(1, 1, [...texel, 255]))
          .setMimeType('image/png');
        prim.setMaterial(d.createMaterial('bumpy').setNormalTexture(map).setMetallicFactor(0).setRoughnessFactor(1));
        node.setMesh(mesh);
      });
      const model = await loadBlinnPhong(await io.writeBinary(doc));
      const decoded = texel.map((c) => (c / 255) * 2 - 1);
      const length = Math.hypot(...decoded);
      const n = [decoded[0]! / length, decoded[1]! / length, decoded[2]! / length];
      for (const [from, toLight] of [
        ['above', [0, 1, 1]],
        ['below', [0, -1, 1]],
      ] as const) {
        const l = toLight.map((c) => c / Math.SQRT2);
        const h = [l[0]!, l[1]!, l[2]! + 1].map((c, _, a) => c / Math.hypot(...a));
        const dot = (a: readonly number[], b: readonly number[]) => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
        const intensity = 0.6;
        const expected = srgb8(intensity * (Math.max(0, dot(n, l)) + 0.04 * Math.max(0, dot(n, h))));
        const scene = new Scene([new DirectionalLight({ direction: [-l[0]!, -l[1]!, -l[2]!], intensity }), model.root]);
        const camera = new OrthographicCamera({
          left: -1.25,
          right: 1.25,
          bottom: -1.25,
          top: 1.25,
          position: [0, 0, 5],
          target: [0, 0, 0],
          near: 1,
          far: 10,
        });
        const renderer = new Renderer(device);
        try {
          renderer.render(scene, camera);
          const got = pixelAt(device.readPixels(), 0.5, 0.5);
          expectColor(`normal map tilted up, light from ${from}`, got, [expected, expected, expected], 2);
        } finally {
          renderer.dispose();
        }
      }
    });
  }
});

describe('glTF import: geometry', () => {
  test('indices of every component type and non-indexed primitives give the same triangles', async () => {
    const corners = new Float32Array([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]);
    const order = [0, 1, 2, 0, 2, 3];
    const variants: [string, ArrayLike<number> | null][] = [
      ['UNSIGNED_BYTE', new Uint8Array(order)],
      ['UNSIGNED_SHORT', new Uint16Array(order)],
      ['UNSIGNED_INT', new Uint32Array(order)],
      ['none', null],
    ];
    for (const [type, indices] of variants) {
      const doc = singleNodeDoc('tile', (d, node) => {
        const buffer = d.getRoot().listBuffers()[0]!;
        const positions = indices
          ? corners
          : Float32Array.from(order.flatMap((i) => [...corners.subarray(3 * i, 3 * i + 3)]));
        const prim = d
          .createPrimitive()
          .setAttribute('POSITION', d.createAccessor().setType('VEC3').setBuffer(buffer).setArray(positions));
        if (indices)
          prim.setIndices(
            d
              .createAccessor()
              .setType('SCALAR')
              .setBuffer(buffer)
              .setArray(indices as Uint8Array),
          );
        node.setMesh(d.createMesh('tile').addPrimitive(prim));
      });
      const mesh = (await loadGLTF(await io.writeBinary(doc), { missingNormals: 'smooth' })).meshes[0]!;
      const triangles: number[][] = [];
      for (let t = 0; t < mesh.triangleCount; t++) {
        triangles.push(
          [0, 1, 2].flatMap((k) => [
            ...mesh.positions.subarray(3 * mesh.vertexIndex(3 * t + k), 3 * mesh.vertexIndex(3 * t + k) + 3),
          ]),
        );
      }
      assert.deepEqual(
        triangles,
        [
          [0, 0, 0, 1, 0, 0, 1, 1, 0],
          [0, 0, 0, 1, 1, 0, 0, 1, 0],
        ],
        `indices ${type}`,
      );
    }
  });

  test('a mesh of two primitives is two shapes with their own materials; sparse accessors are resolved', async () => {
    const doc = singleNodeDoc('robot', (d, node) => {
      const buffer = d.getRoot().listBuffers()[0]!;
      // Sparse: mostly zeros, two moved vertices, stored as a sparse accessor by the writer.
      const sparse = new Float32Array(3 * 60);
      sparse.set([1, 0, 0], 3 * 1);
      sparse.set([0, 1, 0], 3 * 2);
      const first = d
        .createPrimitive()
        .setAttribute('POSITION', d.createAccessor().setType('VEC3').setBuffer(buffer).setArray(sparse).setSparse(true))
        .setMaterial(d.createMaterial('red').setBaseColorFactor([1, 0, 0, 1]));
      const second = quad(d, 'unused').prim.setMaterial(d.createMaterial('blue').setBaseColorFactor([0, 0, 1, 1]));
      node.setMesh(d.createMesh('body').addPrimitive(first).addPrimitive(second));
    });
    const { json } = await io.writeJSON(doc);
    assert.ok(
      json.accessors!.some((a) => a.sparse),
      'the writer stored a sparse accessor',
    );
    const model = await loadGLTF(await io.writeBinary(doc), { missingNormals: 'smooth' });
    assert.deepEqual(
      model.shapes.map((s) => s.name),
      ['robot', 'robot primitives[1]'],
      "the first primitive takes the node's name, so messages name the node",
    );
    assert.deepEqual(
      model.meshes.map((m) => m.name),
      ['body primitives[0]', 'body primitives[1]'],
    );
    assert.deepEqual(
      model.shapes.map((s) => s.material?.name),
      ['red', 'blue'],
    );
    assert.deepEqual([...model.meshes[0]!.positions.subarray(0, 9)], [0, 0, 0, 1, 0, 0, 0, 1, 0]);
  });

  test("a primitive without normals gets flat normals (glTF's rule), or smooth ones on request", async () => {
    // A roof: two faces meeting at a ridge, sharing the ridge vertices.
    const doc = singleNodeDoc('roof', (d, node) => {
      const buffer = d.getRoot().listBuffers()[0]!;
      const prim = d
        .createPrimitive()
        .setAttribute(
          'POSITION',
          d
            .createAccessor()
            .setType('VEC3')
            .setBuffer(buffer)
            .setArray(new Float32Array([-1, 0, 1, 0, 1, 1, 0, 1, -1, -1, 0, -1, 1, 0, 1, 1, 0, -1])),
        )
        .setIndices(
          d
            .createAccessor()
            .setType('SCALAR')
            .setBuffer(buffer)
            .setArray(new Uint16Array([0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2])),
        );
      node.setMesh(d.createMesh('roof').addPrimitive(prim));
    });
    const glb = await io.writeBinary(doc);
    const flat = (await loadGLTF(glb)).meshes[0]!;
    const smooth = (await loadGLTF(glb, { missingNormals: 'smooth' })).meshes[0]!;
    const s = Math.SQRT1_2;
    assert.equal(flat.vertexCount, 12);
    for (let v = 0; v < 12; v++) {
      const want = v < 6 ? [-s, s, 0] : [s, s, 0];
      const got = [...flat.normals!.subarray(3 * v, 3 * v + 3)];
      assert.ok(
        got.every((c, k) => Math.abs(c - want[k]!) < 1e-6),
        `flat normal ${v}: ${got}`,
      );
    }
    assert.equal(smooth.vertexCount, 6);
    // The ridge vertex 1 is in one triangle of the left face and two of the right: area-weighted, (−s, s) + 2 (s, s).
    const ridge = [...smooth.normals!.subarray(3, 6)];
    const want = [1 / Math.sqrt(10), 3 / Math.sqrt(10), 0];
    assert.ok(
      ridge.every((c, k) => Math.abs(c - want[k]!) < 1e-6),
      `smooth ridge normal ${ridge}, expected ${want}`,
    );
  });
  test('KHR_mesh_quantization: normalised 16-bit positions and 8-bit normals are decoded', async () => {
    const doc = singleNodeDoc('chip', (d, node) => {
      const buffer = d.getRoot().listBuffers()[0]!;
      const prim = d
        .createPrimitive()
        .setAttribute(
          'POSITION',
          d
            .createAccessor()
            .setType('VEC3')
            .setBuffer(buffer)
            .setNormalized(true)
            .setArray(new Int16Array([0, 0, 0, 32767, 0, 0, 0, -16384, 0])),
        )
        .setAttribute(
          'NORMAL',
          d
            .createAccessor()
            .setType('VEC3')
            .setBuffer(buffer)
            .setNormalized(true)
            .setArray(new Int8Array([0, 0, 127, 0, 0, 127, 0, 0, 127])),
        );
      node.setScale([2, 2, 2]).setMesh(d.createMesh('chip').addPrimitive(prim));
    });
    const { json, resources } = await io.writeJSON(doc);
    json.extensionsUsed = json.extensionsRequired = ['KHR_mesh_quantization'];
    const model = await loadGLTF(json as unknown as Record<string, unknown>, { resources });
    const mesh = model.meshes[0]!;
    assert.deepEqual([...mesh.positions], [0, 0, 0, 1, 0, 0, 0, Math.fround(Math.max(-16384 / 32767, -1)), 0]);
    assert.deepEqual([...mesh.normals!], [0, 0, 1, 0, 0, 1, 0, 0, 1]);
  });

  test('what is not imported is listed in warnings, naming the material and primitive', async () => {
    const image = png(1, 1, [255, 255, 255, 255]);
    const doc = singleNodeDoc('statue', (d, node) => {
      const { mesh, prim } = quad(d, 'marble');
      prim.setAttribute(
        'COLOR_1',
        d
          .createAccessor()
          .setType('VEC4')
          .setBuffer(d.getRoot().listBuffers()[0]!)
          .setArray(new Float32Array(16).fill(1)),
      );
      prim.setMaterial(
        d
          .createMaterial('stone')
          .setOcclusionTexture(d.createTexture('ao').setImage(image).setMimeType('image/png'))
          .setBaseColorTexture(d.createTexture('albedo').setImage(image).setMimeType('image/png')),
      );
      node.setMesh(mesh);
    });
    const model = await loadBlinnPhong(await io.writeBinary(doc));
    console.log(model.warnings.join('\n'));
    assert.ok(
      model.warnings.some((w) => /^meshes\[0\] "marble" primitives\[0\]: attributes COLOR_1 are not imported/.test(w)),
    );
    assert.ok(model.warnings.some((w) => /^materials\[0\] "stone": the occlusionTexture is not imported/.test(w)));
    assert.ok(model.warnings.some((w) => /^materials\[0\] "stone": its baseColorTexture needs TEXCOORD_0/.test(w)));
  });
});

describe('glTF import: metallic-roughness materials as PBRShading (the default)', () => {
  test('factors, metallic-roughness, occlusion, emissive and normal textures and the emissive strength become a PBRShading', async () => {
    const image = png(1, 1, [255, 128, 64, 255]);
    const doc = singleNodeDoc('robot', (d, node) => {
      const { mesh, prim } = quad(d, 'plate', { uvs: true });
      const tex = (name: string) => d.createTexture(name).setImage(image).setMimeType('image/png');
      prim.setMaterial(
        d
          .createMaterial('steel')
          .setBaseColorFactor([0.5, 0.4, 0.3, 1])
          .setMetallicFactor(0.9)
          .setRoughnessFactor(0.35)
          .setMetallicRoughnessTexture(tex('mr'))
          .setOcclusionTexture(tex('ao'))
          .setOcclusionStrength(0.7)
          .setEmissiveTexture(tex('glow'))
          .setEmissiveFactor([1, 0.5, 0])
          .setNormalTexture(tex('bumps'))
          .setNormalScale(0.6),
      );
      node.setMesh(mesh);
    });
    const { json, resources } = await io.writeJSON(doc);
    json.extensionsUsed = ['KHR_materials_emissive_strength'];
    json.materials![0]!.extensions = { KHR_materials_emissive_strength: { emissiveStrength: 4 } };
    const model = await loadGLTF(json as unknown as Record<string, unknown>, { resources });
    const shading = model.shapes[0]!.attributes.find((a) => a instanceof PBRShading) as PBRShading | undefined;
    assert.ok(shading, 'a PBRShading');
    console.log(`PBR import warnings: ${model.warnings.length ? model.warnings.join('; ') : 'none'}`);
    assert.deepEqual(model.warnings, []);
    assert.equal(shading.metallic, 0.9);
    assert.equal(shading.roughness, 0.35);
    assert.equal(shading.occlusionStrength, 0.7);
    assert.equal(shading.emissiveStrength, 4);
    assert.equal(shading.normalScale, 0.6);
    assert.equal(shading.map('metallicRoughnessMap')?.colorSpace, 'linear');
    assert.equal(shading.map('occlusionMap')?.colorSpace, 'linear');
    assert.equal(shading.map('normalMap')?.colorSpace, 'linear');
    assert.equal(shading.map('emissiveMap')?.colorSpace, 'srgb');
    const m = model.materials[0]!;
    const near = (got: readonly number[], want: readonly number[]) =>
      got.every((g, k) => Math.abs(g - want[k]!) < 1e-9);
    assert.ok(near(m.linearDiffuse(), [0.5, 0.4, 0.3]), `base colour ${m.linearDiffuse()}`);
    assert.ok(near(m.linearEmissive(), [1, 0.5, 0]), `emissive ${m.linearEmissive()}`);
    assert.ok(!model.shapes[0]!.attributes.some((a) => a instanceof Bumpmap), 'no Bumpmap under PBR');
  });

  test('an emissive texture glows texel by texel, times the factor and the strength (not its mean colour)', async () => {
    // 2 × 2 image, top row red, green; bottom row blue, grey 50 %.
    const image = png(2, 2, [255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 188, 188, 188, 255]);
    const doc = singleNodeDoc('sign', (d, node) => {
      const { mesh, prim } = quad(d, 'quad', { uvs: true });
      const material = d
        .createMaterial('label')
        .setBaseColorFactor([0, 0, 0, 1])
        .setEmissiveTexture(d.createTexture('letters').setImage(image).setMimeType('image/png'))
        .setEmissiveFactor([0.5, 0.5, 0.5]);
      material.getEmissiveTextureInfo()!.setMagFilter(9728).setMinFilter(9728);
      prim.setMaterial(material);
      node.setMesh(mesh);
    });
    const { json, resources } = await io.writeJSON(doc);
    json.extensionsUsed = ['KHR_materials_emissive_strength'];
    json.materials![0]!.extensions = { KHR_materials_emissive_strength: { emissiveStrength: 1.6 } };
    const model = await loadGLTF(json as unknown as Record<string, unknown>, { resources });
    assert.deepEqual(model.warnings, []);
    // No light: a pixel is the emitted light alone, 0.5 × 1.6 × texel.
    const scene = new Scene([model.root], { background: [0, 0, 0, 1] });
    const camera = new OrthographicCamera({
      left: -1.25,
      right: 1.25,
      bottom: -1.25,
      top: 1.25,
      position: [0, 0, 5],
      target: [0, 0, 0],
      near: 1,
      far: 10,
    });
    const renderer = new Renderer(device);
    renderer.render(scene, camera);
    const pixels = device.readPixels();
    renderer.dispose();
    const grey = srgbToLinear(188 / 255);
    const texels: [string, number, number, number[]][] = [
      ['top left', 0.3, 0.7, [1, 0, 0]],
      ['top right', 0.7, 0.7, [0, 1, 0]],
      ['bottom left', 0.3, 0.3, [0, 0, 1]],
      ['bottom right', 0.7, 0.3, [grey, grey, grey]],
    ];
    for (const [where, x, y, texel] of texels)
      expectColor(
        `emissive texel ${where}`,
        pixelAt(pixels, x, y),
        texel.map((c) => srgb8(Math.min(1, 0.8 * c))),
        1,
      );
  });

  test("glTF's default material is a PBR white metal of roughness 1; materials: 'blinn-phong' keeps the old mapping", async () => {
    const doc = singleNodeDoc('plain', (d, node) => node.setMesh(quad(d, 'quad').mesh));
    const glb = await io.writeBinary(doc);
    const pbr = await loadGLTF(glb);
    const shading = pbr.shapes[0]!.attributes.find((a) => a instanceof PBRShading) as PBRShading | undefined;
    assert.ok(shading && shading.metallic === 1 && shading.roughness === 1, 'metallic 1, roughness 1');
    const phong = await loadBlinnPhong(glb);
    assert.ok(!phong.shapes[0]!.attributes.some((a) => a instanceof PBRShading), 'no PBRShading');
  });
});

describe('glTF import: bad input is refused by name', () => {
  async function refused(
    source: Parameters<typeof loadGLTF>[0],
    expected: RegExp,
    options?: Parameters<typeof loadGLTF>[1],
  ): Promise<void> {
    await assert.rejects(loadGLTF(source, options), (error: unknown) => {
      assert.ok(error instanceof GLTFImportError, `not a GLTFImportError: ${String(error)}`);
      console.log(`refused: ${error.message}`);
      assert.match(error.message, expected);
      return true;
    });
  }
  const lineDoc = () =>
    singleNodeDoc('wire', (d, node) => {
      const { mesh, prim } = quad(d, 'fence');
      prim.setMode(1);
      node.setMesh(mesh);
    });

  test('a truncated GLB, a file that is not glTF, and a GLB of another version', async () => {
    const glb = await io.writeBinary(singleNodeDoc('n', (d, node) => node.setMesh(quad(d, 'q').mesh)));
    await refused(
      glb.slice(0, glb.byteLength - 10),
      /^GLB header: declares \d+ bytes, the file has \d+: it is truncated/,
    );
    await refused(new TextEncoder().encode('PK\u0003\u0004 not a model'), /^file: is neither a GLB/);
    const v1 = glb.slice();
    new DataView(v1.buffer).setUint32(4, 1, true);
    await refused(v1, /GLB header: container version 1/);
    const badJson = glb.slice();
    badJson[20] = 0x20;
    badJson[21] = 0x5d;
    await refused(badJson, /GLB chunk 0: is not valid JSON/);
  });

  test('a .gltf finds its files under their percent-decoded names and without folders, as a drop gives them', async () => {
    const doc = singleNodeDoc('n', (d, node) => {
      const { mesh, prim } = quad(d, 'q', { uvs: true });
      prim.setMaterial(
        d.createMaterial('m').setBaseColorTexture(
          d
            .createTexture('bark')
            .setImage(png(1, 1, [10, 20, 30, 255]))
            .setMimeType('image/png')
            .setURI('textures/my%20bark.png'),
        ),
      );
      node.setMesh(mesh);
    });
    doc.getRoot().listBuffers()[0]!.setURI('model.bin');
    const { json, resources } = await io.writeJSON(doc);
    json.buffers![0]!.uri = 'model%20data.bin';
    const dropped = { 'my bark.png': resources['textures/my%20bark.png']!, 'model data.bin': resources['model.bin']! };
    const model = await loadGLTF(json as unknown as Record<string, unknown>, { resources: dropped });
    const texture = model.shapes[0]!.attributes.find((a) => a instanceof Texture) as Texture;
    assert.deepEqual([...(texture.source as { data: Uint8Array }).data], [10, 20, 30, 255]);
    // Found without its folder: the import says which file it took (another folder's file of that name would look the same).
    assert.ok(
      model.warnings.some((w) =>
        w.includes('"textures/my%20bark.png" was not given; the resource named "my bark.png" was used'),
      ),
      model.warnings.join('; '),
    );
  });

  test('a .gltf whose buffer file was not given names the buffer and its uri', async () => {
    const doc = singleNodeDoc('n', (d, node) => node.setMesh(quad(d, 'q').mesh));
    doc.getRoot().listBuffers()[0]!.setName('geometry').setURI('model.bin');
    const { json } = await io.writeJSON(doc);
    await refused(
      json as unknown as Record<string, unknown>,
      /^buffers\[0\] "geometry": refers to "model\.bin", which was not given: pass its bytes as options\.resources\["model\.bin"\]/,
    );
  });

  test('a buffer view past its buffer and an accessor past its view are named', async () => {
    const write = async () => io.writeJSON(singleNodeDoc('n', (d, node) => node.setMesh(quad(d, 'q').mesh)));
    const tooLong = await write();
    tooLong.json.bufferViews![0]!.byteLength! += 400;
    await refused(
      tooLong.json as unknown as Record<string, unknown>,
      /^bufferViews\[0\]: bytes 0…\d+ lie outside buffers\[0\] \(\d+ bytes\)/,
      { resources: tooLong.resources },
    );
    const tooMany = await write();
    tooMany.json.accessors![0]!.count = 1000;
    await refused(
      tooMany.json as unknown as Record<string, unknown>,
      /^accessors\[0\]: 1000 VEC3 elements need \d+ bytes of bufferViews\[\d\], which has \d+/,
      { resources: tooMany.resources },
    );
  });

  test('an image that was not given, a JPEG that is none, and a format Node does not decode are named', async () => {
    // The writer takes the mime type from the uri's extension.
    const make = (mimeType: string, uri: string) =>
      singleNodeDoc('n', (d, node) => {
        const { mesh, prim } = quad(d, 'q', { uvs: true });
        prim.setMaterial(
          d.createMaterial('m').setBaseColorTexture(
            d
              .createTexture('albedo')
              .setImage(png(1, 1, [1, 2, 3, 255]))
              .setMimeType(mimeType)
              .setURI(uri),
          ),
        );
        node.setMesh(mesh);
      });
    const { json, resources } = await io.writeJSON(make('image/png', 'albedo.png'));
    delete resources['albedo.png'];
    await refused(
      json as unknown as Record<string, unknown>,
      /^images\[0\] "albedo": refers to "albedo\.png", which was not given/,
      { resources },
    );
    await refused(
      await io.writeBinary(make('image/jpeg', 'albedo.jpg')),
      /^images\[0\] "albedo": is not a readable JPEG/,
    );
    await refused(
      await io.writeBinary(make('image/webp', 'albedo.webp')),
      /^images\[0\] "albedo": is image\/webp; under Node PNG and JPEG \(with jpeg-js\) are decoded, give options\.decodeImage/,
    );
  });

  test('an unsupported required extension is named; KTX2 textures (KHR_texture_basisu) and KHR_meshopt_compression with the reason', async () => {
    const { json, resources } = await io.writeJSON(singleNodeDoc('n', (d, node) => node.setMesh(quad(d, 'q').mesh)));
    json.extensionsUsed = json.extensionsRequired = ['EXT_mesh_gpu_instancing'];
    await refused(
      json as unknown as Record<string, unknown>,
      /^extension "EXT_mesh_gpu_instancing": is required by the file and not supported/,
      { resources },
    );
    json.extensionsUsed = json.extensionsRequired = ['KHR_texture_basisu'];
    await refused(
      json as unknown as Record<string, unknown>,
      /^extension "KHR_texture_basisu": is required by the file: its KTX2 \(Basis Universal\) textures need a transcoder/,
      { resources },
    );
    json.extensionsUsed = json.extensionsRequired = ['KHR_meshopt_compression'];
    await refused(
      json as unknown as Record<string, unknown>,
      /^extension "KHR_meshopt_compression": is required by the file: .*successor of EXT_meshopt_compression, which .*@gltf-transform\/extensions 4\.5\) does not decode yet; re-encode the file with EXT_meshopt_compression/,
      { resources },
    );
  });

  test('an index out of range names the mesh and primitive, in a line primitive and a triangle one', async () => {
    const lines = singleNodeDoc('wire', (d, node) => {
      const { mesh, prim } = quad(d, 'fence');
      prim.setMode(1);
      prim.getIndices()!.setArray(new Uint16Array([0, 1, 9, 2]));
      node.setMesh(mesh);
    });
    await refused(
      await io.writeBinary(lines),
      /^meshes\[0\] "fence" primitives\[0\]: .*index 2 is 9, out of range for 4 vertices/,
    );
    const doc = singleNodeDoc('n', (d, node) => {
      const { mesh, prim } = quad(d, 'broken');
      prim.getIndices()!.setArray(new Uint16Array([0, 1, 9]));
      node.setMesh(mesh);
    });
    await refused(
      await io.writeBinary(doc),
      /^meshes\[0\] "broken" primitives\[0\]: .*index 2 is 9, out of range for 4 vertices/,
    );
  });

  test('a missing scene is named with the scenes the file has', async () => {
    await refused(
      await io.writeBinary(lineDoc()),
      /^scenes: has no scene "other" \(the file has 1: scenes\[0\] "scene"\)/,
      { scene: 'other' },
    );
  });
});

/** The `bunny` package's mesh (positions and triangles as published) with smooth normals, as a GLB. */
async function bunnyGLB(): Promise<{ glb: Uint8Array; source: ReturnType<typeof bunnyModel> }> {
  const source = bunnyModel(1);
  const doc = singleNodeDoc('bunny', (d, node) => {
    const buffer = d.getRoot().listBuffers()[0]!;
    const prim = d
      .createPrimitive()
      .setAttribute('POSITION', d.createAccessor().setType('VEC3').setBuffer(buffer).setArray(source.positions))
      .setAttribute('NORMAL', d.createAccessor().setType('VEC3').setBuffer(buffer).setArray(source.normals!))
      .setIndices(
        d
          .createAccessor()
          .setType('SCALAR')
          .setBuffer(buffer)
          .setArray(source.indices as Uint32Array),
      )
      .setMaterial(
        d.createMaterial('fur').setBaseColorFactor([0.8, 0.7, 0.6, 1]).setMetallicFactor(0).setRoughnessFactor(0.6),
      );
    node.setMesh(d.createMesh('Stanford bunny').addPrimitive(prim));
  });
  return { glb: await io.writeBinary(doc), source };
}

describe('glTF import: the Stanford bunny', () => {
  test("round-trips the bunny package's geometry: vertex and triangle counts, bounds, every position", async () => {
    const { glb, source } = await bunnyGLB();
    const model = await loadGLTF(glb);
    const mesh = model.meshes[0]!;
    console.log(
      `bunny: ${bunnyPositions.length} vertices, ${bunnyCells.length} triangles in the package; GLB ${glb.byteLength} bytes; imported ${mesh.vertexCount} vertices, ${mesh.triangleCount} triangles`,
    );
    assert.equal(mesh.vertexCount, bunnyPositions.length);
    assert.equal(mesh.triangleCount, bunnyCells.length);
    assert.deepEqual([...mesh.bounds.min, ...mesh.bounds.max], [...source.bounds.min, ...source.bounds.max]);
    assert.deepEqual(mesh.positions, source.positions);
    assert.deepEqual(mesh.indices, source.indices);
    assert.equal(model.shapes[0]!.name, 'bunny');
    // The same file as an ArrayBuffer (what fetch gives) and as a view at an odd offset (inside a larger buffer).
    const padded = new Uint8Array(glb.byteLength + 1);
    padded.set(glb, 1);
    for (const source of [glb.slice().buffer, padded.subarray(1)]) {
      assert.deepEqual((await loadGLTF(source)).meshes[0]!.positions, mesh.positions);
    }
  });

  test('renders what the ray tracer sees of the source mesh: coverage and depth', async () => {
    const { glb, source } = await bunnyGLB();
    const model = await loadGLTF(glb);
    const camera = new PerspectiveCamera({
      fovY: 0.6,
      position: [1.2, 0.9, 2.2],
      target: [0, 0.45, 0],
      near: 0.1,
      far: 10,
    });
    const n = 160;
    const idPass = new IdPass(device);
    try {
      const gl = idPass.render(new Scene([model.root]), camera, { width: n, height: n });
      const tracer = new ReferenceRayTracer(new Scene([new Shape(source)]));
      const reference = tracer.render(camera, n, n);
      tracer.dispose();
      const covered = reference.ids.filter((id) => id >= 0).length;
      assert.ok(covered > n * n * 0.15, `the bunny covers only ${covered} pixels`);
      const ids = compareLabels(gl.ids, reference.ids, n, n, 1);
      console.log(
        `${formatLabelMismatch('imported bunny coverage vs ray-traced source', ids)} (tolerance 0.1% outside the band)`,
      );
      const band = silhouetteBand(reference.ids, n, n, 1);
      const depth = depthError(
        gl.viewDepth,
        reference.viewDepth,
        (p) => !band[p] && gl.ids[p] === reference.ids[p] && reference.ids[p]! >= 0,
      );
      console.log(
        `${formatDepthError('imported bunny view depth vs ray-traced source', depth, 'units, the bunny 1 unit tall')} (tolerance 1e-4, float32 vertices against float64 rays)`,
      );
      assert.ok(
        ids.outside.fraction <= 0.001,
        `coverage differs outside the 1-px band at ${(ids.outside.fraction * 100).toFixed(3)}% of pixels (tolerance 0.1%)`,
      );
      assert.ok(depth.max <= 1e-4, `view depth error ${depth.max} > 1e-4`);
    } finally {
      idPass.dispose();
    }
  });
});
