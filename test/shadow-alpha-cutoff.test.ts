/**
 * A masked caster (a `PBRShading` with `alphaCutoff`, as glTF's alphaMode MASK imports)
 * casts the shadow of what its shading keeps: a 2 × 2 plate whose texture drops its
 * right half against a 1 × 2 plate of the left half alone, in the camera's view of
 * a floor under a shadow-mapped sun. Before, the map held the whole plate, so the
 * dropped half still cast its shadow. A plate whose material alpha alone is below the
 * cutoff is drawn nowhere and casts nothing.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { test } from 'node:test';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 96;
const { device, renderer } = headlessRenderer(size);
const camera = new PerspectiveCamera({ position: [0.5, 4, 3], target: [0, 0, 0], fovY: 0.9, near: 0.1, far: 20 });

/** A texture of `alphas.length` × 1 white texels with the given alphas, sampled nearest. */
function texels(alphas: readonly number[]): Texture {
  const data = new Uint8Array(alphas.flatMap((a) => [255, 255, 255, a]));
  return new Texture({ width: alphas.length, height: 1, data }, { filter: 'nearest', mipmaps: false });
}

function frame(plate: Shape, attributes: (Texture | PBRShading)[], at: number, casts = true): Uint8Array {
  const sun = new DirectionalLight({
    direction: [0.2, -1, 0.1],
    intensity: 2,
    shadow: { technique: 'shadow-map', mapSize: 1024 },
  });
  const scene = new Scene(
    [
      sun,
      new AmbientLight({ intensity: 0.2 }),
      new Shadowed({ light: sun }),
      new Group([
        new PBRShading({ metallic: 0, roughness: 1 }),
        new Shape(box({ width: 6, height: 0.1, depth: 6 }), { name: 'floor', material: { diffuse: [0.8, 0.8, 0.8] } }),
      ]),
      new Group([
        ...(casts ? [new ShadowCasting({ light: sun })] : []),
        Transform.translate(at, 1, 0),
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        ...attributes,
        plate,
      ]),
    ],
    { background: [0, 0, 0, 1] },
  );
  renderer.render(scene, camera);
  return device.readPixels();
}

function differing(a: Uint8Array, b: Uint8Array): number {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) if ([0, 1, 2].some((c) => Math.abs(a[i + c]! - b[i + c]!) > 2)) n++;
  return n;
}

test('a masked caster casts the shadow of the part its cutoff keeps', () => {
  const cutoff = () => new PBRShading({ metallic: 0, roughness: 1, alphaCutoff: 0.5 });
  const masked = frame(
    new Shape(plane({ width: 2, height: 2 }), { name: 'masked plate', material: { diffuse: [1, 1, 1] } }),
    [texels([255, 0]), cutoff()],
    0,
  );
  const half = frame(
    new Shape(plane({ width: 1, height: 2 }), { name: 'left half', material: { diffuse: [1, 1, 1] } }),
    [texels([255]), cutoff()],
    -0.5,
  );
  const whole = frame(
    new Shape(plane({ width: 2, height: 2 }), { name: 'whole plate', material: { diffuse: [1, 1, 1] } }),
    [texels([255]), cutoff()],
    0,
  );
  writePng(join(outputDir, 'shadow-alpha-cutoff.png'), { width: size, height: size, data: masked });
  writePng(join(outputDir, 'shadow-alpha-cutoff-reference.png'), { width: size, height: size, data: half });
  const off = differing(masked, half);
  const dropped = differing(whole, half);
  console.log(
    `# masked plate against its kept half: ${off} of ${size * size} px differ by more than 2/255 (the whole plate: ${dropped})`,
  );
  assert.ok(dropped > 200, `the dropped half changes only ${dropped} px: the test cannot tell`);
  // The cut edge falls on pixel centres differently for a discard and a mesh edge.
  assert.ok(off <= 0.01 * size * size, `${off} px differ (at most ${0.01 * size * size})`);
});

test('a caster whose material alpha alone is below its cutoff casts nothing', () => {
  const plate = () =>
    new Shape(plane({ width: 2, height: 2 }), { name: 'faded plate', material: { diffuse: [1, 1, 1], alpha: 0.3 } });
  const shading = () => new PBRShading({ metallic: 0, roughness: 1, alphaCutoff: 0.5 });
  const cast = frame(plate(), [shading()], 0);
  const none = frame(plate(), [shading()], 0, false);
  const off = differing(cast, none);
  console.log(`# faded plate: ${off} px differ from the same plate casting nothing`);
  assert.equal(off, 0);
});

test('shadow volumes are refused for a masked caster, naming the light and the caster; auto picks a map and says why', () => {
  const scene = (technique: 'shadow-volume' | 'auto') => {
    const sun = new DirectionalLight({ name: 'sun', direction: [0.2, -1, 0.1], shadow: { technique } });
    return new Scene([
      sun,
      new Shadowed({ light: sun }),
      new Shape(box({ width: 6, height: 0.1, depth: 6 }), { name: 'floor' }),
      new Group([
        new ShadowCasting({ light: sun }),
        Transform.translate(0, 1, 0),
        new PBRShading({ name: 'foliage', alphaCutoff: 0.5 }),
        texels([255, 0]),
        new Shape(box({ size: 1 }), { name: 'leafy box' }),
      ]),
    ]);
  };
  assert.throws(
    () => renderer.render(scene('shadow-volume'), camera),
    (e: unknown) => {
      console.log(`# refused: ${(e as Error).message}`);
      return /^DirectionalLight "sun" asks for shadow volumes, but caster Shape "leafy box" is masked \(PBRShading "foliage" drops fragments below alpha 0\.5\)/.test(
        (e as Error).message,
      );
    },
  );
  renderer.render(scene('auto'), camera);
  assert.match(renderer.explain(), /auto: shadow map because caster Shape "leafy box" is masked/);
  assert.ok(
    device.readPixels().some((v, i) => i % 4 !== 3 && v > 0),
    'the next frame renders',
  );
});
