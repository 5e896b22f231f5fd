import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { srgbToLinear } from '../src/scene/color.js';
import { plane, sphere } from '../src/scene/generators.js';
import { PointLight } from '../src/scene/light.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Texture } from '../src/scene/texture.js';
import { Shape } from '../src/scene/shape.js';
import type { SceneNode } from '../src/scene/node.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import type { Vec3 } from './reference/camera-rays.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { compareCovered, pointLitReference, type PBRSurface } from './helpers/pbr-reference.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 96;
const { device, renderer } = headlessRenderer(size);
const out = join(outputDir, 'pbr');
mkdirSync(out, { recursive: true });

const eye: Vec3 = [0, -1.6, 2.2];
const camera = new PerspectiveCamera({ position: eye, target: [0, 0, 0.3], fovY: Math.PI / 3, near: 0.1, far: 20 });
const lightPosition: Vec3 = [0.6, -0.4, 1.6];
const lightColor = [1, 0.9, 0.8] as const;
const lightIntensity = 2;

/** Renders `nodes` lit by the point light and compares every covered pixel with the CPU BRDF at the ray-cast surface. */
function compareWithBrdf(
  name: string,
  nodes: SceneNode[],
  surface: PBRSurface,
  skip: (point: Vec3, normal: Vec3) => boolean,
): { worst: number; mean: number; pixels: number } {
  const scene = new Scene([
    new PointLight({ position: lightPosition, color: lightColor, intensity: lightIntensity }),
    ...nodes,
  ]);
  renderer.render(scene, camera);
  const actual = device.readPixels();
  const radiance = lightColor.map((c) => srgbToLinear(c) * lightIntensity) as Vec3;
  const { expected, covered } = pointLitReference(
    scene,
    camera,
    size,
    { position: lightPosition, radiance },
    surface,
    skip,
  );
  writePng(join(out, `${name}.png`), { width: size, height: size, data: actual });
  writePng(join(out, `${name}-reference.png`), { width: size, height: size, data: expected });
  const r = compareCovered(actual, expected, covered, size);
  console.log(
    `${name}: ${r.pixels} px compared, max error ${r.worst}/255, mean ${r.mean.toFixed(3)}/255${r.worst ? ` (${r.where})` : ''}`,
  );
  return r;
}

const surfaces: { label: string; surface: PBRSurface; sRGB: [number, number, number] }[] = [
  { label: 'dielectric r0.2', surface: { base: [0, 0, 0], metallic: 0, roughness: 0.2 }, sRGB: [0.8, 0.3, 0.2] },
  { label: 'dielectric r0.6', surface: { base: [0, 0, 0], metallic: 0, roughness: 0.6 }, sRGB: [0.2, 0.6, 0.9] },
  { label: 'metal r0.1', surface: { base: [0, 0, 0], metallic: 1, roughness: 0.1 }, sRGB: [0.95, 0.75, 0.4] },
  { label: 'metal r0.4', surface: { base: [0, 0, 0], metallic: 1, roughness: 0.4 }, sRGB: [0.9, 0.9, 0.9] },
  { label: 'half-metal r1', surface: { base: [0, 0, 0], metallic: 0.5, roughness: 1 }, sRGB: [0.7, 0.5, 0.3] },
];

describe('PBR shading against the glTF BRDF evaluated on the CPU (point light)', () => {
  for (const { label, surface: s, sRGB } of surfaces) {
    const surface = { ...s, base: sRGB.map(srgbToLinear) as [number, number, number] };
    const pbr = () => new PBRShading({ metallic: surface.metallic, roughness: surface.roughness });
    test(`a plane, ${label}: every pixel within 2/255 of the BRDF`, () => {
      const shape = new Shape(plane({ width: 3, height: 3 }), {
        name: 'floor',
        material: { diffuse: sRGB },
        attributes: [pbr()],
      });
      const r = compareWithBrdf(`plane-${label.replace(/ /g, '-')}`, [shape], surface, () => false);
      assert.ok(r.pixels > size * size * 0.5, `the plane covers ${r.pixels} px`);
      assert.ok(r.worst <= 2, `max error ${r.worst}/255`);
    });
    test(`a sphere, ${label}: every pixel within 3/255 of the BRDF at the mesh's interpolated normal`, () => {
      const centre: Vec3 = [0, 0, 0.5];
      const ball = new Shape(sphere({ radius: 0.5, widthSegments: 64, heightSegments: 32 }), {
        name: 'ball',
        material: { diffuse: sRGB },
        attributes: [pbr()],
      });
      const placed = [Transform.translate(...centre), ball];
      // Where the tracer had to turn the interpolated normal towards the eye, the GPU does not.
      const outward = (p: Vec3, n: Vec3) =>
        (p[0] - centre[0]) * n[0] + (p[1] - centre[1]) * n[1] + (p[2] - centre[2]) * n[2] < 0;
      const r = compareWithBrdf(`sphere-${label.replace(/ /g, '-')}`, placed, surface, outward);
      assert.ok(r.pixels > 1000, `the sphere covers ${r.pixels} px`);
      assert.ok(r.worst <= 3, `max error ${r.worst}/255`);
    });
  }
});

describe('PBRShading in scene files', () => {
  test('a scene with a PBRShading and its maps saves and loads to the same image; a bad value names its path', () => {
    const pixels = new Uint8Array([255, 128, 64, 255, 20, 200, 90, 255, 0, 0, 0, 255, 255, 255, 255, 255]);
    const map = (colorSpace: 'linear' | 'srgb') =>
      new Texture({ width: 2, height: 2, data: pixels }, { colorSpace, filter: 'nearest', mipmaps: false });
    const scene = new Scene([
      new PointLight({ position: lightPosition, intensity: lightIntensity }),
      new PBRShading({
        metallic: 0.7,
        roughness: 0.4,
        metallicRoughnessMap: map('linear'),
        occlusionMap: map('linear'),
        emissiveMap: map('srgb'),
        emissiveStrength: 2,
        normalScale: 0.5,
        normalMap: map('linear'),
      }),
      new Shape(plane({ width: 3, height: 3 }), { material: { diffuse: [0.8, 0.6, 0.4], emissive: [0.1, 0.1, 0.1] } }),
    ]);
    renderer.render(scene, camera);
    const before = Uint8Array.from(device.readPixels());
    const json = JSON.parse(JSON.stringify(saveScene(scene)));
    renderer.render(loadScene(json).scene, camera);
    const after = device.readPixels();
    let differ = 0;
    for (let i = 0; i < before.length; i++) if (before[i] !== after[i]) differ++;
    const lit = before.filter((v, i) => i % 4 === 0 && v > 30).length;
    console.log(`scene file round trip: ${differ} bytes differ; ${lit} px lit`);
    assert.ok(lit > 1000, 'the plane is drawn');
    assert.equal(differ, 0);
    json.children[1].metallic = 2;
    assert.throws(() => loadScene(json), /children\[1\]\.metallic/);
  });
});

describe('PBRShading refuses bad input by name', () => {
  test('a map in the wrong colour space, a value out of range, and maps on a mesh without uvs; the renderer still draws', () => {
    const texel = { width: 1, height: 1, data: new Uint8Array([255, 255, 255, 255]) };
    assert.throws(
      () => new PBRShading({ name: 'steel', metallicRoughnessMap: new Texture(texel) }),
      (e: unknown) =>
        e instanceof InvalidValueError &&
        /PBRShading "steel".*metallicRoughnessMap.*colorSpace "linear"/.test(e.message),
    );
    assert.throws(() => new PBRShading({ name: 'steel', roughness: 1.5 }), /PBRShading "steel"\.roughness/);
    assert.throws(() => new PBRShading({ metalness: 1 } as never), /use "metallic"/);
    const quad = new Mesh({ positions: [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0], indices: [0, 1, 2, 0, 2, 3] });
    const bad = new Scene([
      new PointLight({ position: lightPosition }),
      new PBRShading({ name: 'glowing', emissiveMap: new Texture(texel) }),
      new Shape(quad, { name: 'sign' }),
    ]);
    assert.throws(
      () => renderer.render(bad, camera),
      (e: unknown) =>
        e instanceof InvalidValueError && /Shape "sign".*PBRShading "glowing".*emissiveMap.*uvs/.test(e.message),
    );
    const good = new Scene([new PointLight({ position: lightPosition }), new PBRShading(), new Shape(quad)]);
    renderer.render(good, camera);
    const lit = device.readPixels().filter((v, i) => i % 4 === 0 && v > 20).length;
    console.log(`after the refusal the renderer draws the quad: ${lit} px lit`);
    assert.ok(lit > 500);
  });
});

describe('PBR is left out where it is not declared', () => {
  test('a scene without PBRShading compiles no PBR program; with it on one shape, one program more, and explain() says so', () => {
    const build = (pbr: boolean) =>
      new Scene([
        new PointLight({ position: lightPosition }),
        new Shape(sphere({ radius: 0.4 }), { material: { diffuse: [0.8, 0.2, 0.2] } }),
        Transform.translate(0.9, 0, 0),
        new Shape(sphere({ radius: 0.4 }), {
          material: { diffuse: [0.2, 0.2, 0.8] },
          attributes: pbr ? [new PBRShading({ metallic: 1, roughness: 0.3 })] : [],
        }),
      ]);
    const count = (pbr: boolean) => {
      const fresh = new Renderer(device);
      fresh.render(build(pbr), camera);
      const result = { programs: fresh.stats.programs, explain: fresh.explain() };
      fresh.dispose();
      return result;
    };
    const plain = count(false);
    const withPbr = count(true);
    console.log(`programs compiled: ${plain.programs} without PBR, ${withPbr.programs} with PBR on one shape`);
    assert.equal(withPbr.programs, plain.programs + 1);
    assert.doesNotMatch(plain.explain, /PBRShader/);
    assert.match(withPbr.explain, /PBRShader for PBRShading draws 1 shape instance/);
  });
});
