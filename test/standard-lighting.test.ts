import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { OrthographicCamera, PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { plane } from '../src/scene/generators.js';
import { AmbientLight, DirectionalLight, PointLight, SpotLight, distanceAttenuation } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Texture } from '../src/scene/texture.js';
import type { SceneNode } from '../src/scene/node.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

// A 16×16 orthographic view of a 4×4 floor plane in z = 0 facing +Z: pixel (i, j)
// sees world point (x, y, 0) with x = -1 + (i + 0.5)/8, so every expected value
// below is computed by hand from the Blinn-Phong formula, independently of GLSL.
const size = 16;
const { device, renderer } = headlessRenderer(size);
const camera = new OrthographicCamera({
  left: -1,
  right: 1,
  bottom: -1,
  top: 1,
  near: 1,
  far: 20,
  position: [0, 0, 10],
  target: [0, 0, 0],
});

const worldX = (i: number) => -1 + (i + 0.5) * (2 / size);
const encode = (linear: number) => Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, linear))));

function renderFloor(material: Material, ...lights: SceneNode[]): Uint8Array {
  const scene = new Scene([...lights, new Shape(plane({ width: 4, height: 4 }), { attributes: [material] })]);
  renderer.render(scene, camera);
  return device.readPixels();
}

/** Compares every pixel's RGB with `expected(x, y)` (linear), printing the worst error. */
function expectPixels(
  name: string,
  pixels: Uint8Array,
  expected: (x: number, y: number) => [number, number, number],
  tolerance: number,
): void {
  let worst = 0;
  let where = '';
  for (let j = 0; j < size; j++) {
    for (let i = 0; i < size; i++) {
      const want = expected(worldX(i), worldX(j)).map(encode);
      for (let c = 0; c < 3; c++) {
        const err = Math.abs(pixels[(j * size + i) * 4 + c]! - want[c]!);
        if (err > worst) {
          worst = err;
          where = `pixel (${i}, ${j}) channel ${c}: got ${pixels[(j * size + i) * 4 + c]}, want ${want[c]}`;
        }
      }
    }
  }
  console.log(`${name}: max error ${worst}/255 over ${size * size} pixels${worst ? ` (${where})` : ''}`);
  assert.ok(worst <= tolerance, `${name}: max error ${worst}/255 exceeds ${tolerance} at ${where}`);
}

const diffuse = [0.6, 0.4, 0.2] as const;
const kd = diffuse.map(srgbToLinear);

describe('standard Blinn-Phong lighting against hand-computed values', () => {
  test('ambient + a directional light at 45°: kd × (ambient + cos 45°)', () => {
    const pixels = renderFloor(
      new Material({ diffuse, specular: [0, 0, 0] }),
      new AmbientLight({ intensity: 0.1 }),
      new DirectionalLight({ direction: [-1, 0, -1] }),
    );
    const k = 0.1 + Math.SQRT1_2;
    expectPixels('directional 45°', pixels, () => [kd[0]! * k, kd[1]! * k, kd[2]! * k], 1);
  });

  test('a point light falls off with the inverse square of distance and the cosine', () => {
    const pixels = renderFloor(
      new Material({ diffuse: [1, 1, 1], specular: [0, 0, 0] }),
      new PointLight({ position: [0, 0, 1], intensity: 0.8, color: [1, 0.5, 0.25] }),
    );
    const color = [1, 0.5, 0.25].map(srgbToLinear);
    expectPixels(
      'point light',
      pixels,
      (x, y) => {
        const d2 = x * x + y * y + 1;
        const e = (0.8 * (1 / Math.sqrt(d2))) / d2;
        return [color[0]! * e, color[1]! * e, color[2]! * e];
      },
      1,
    );
  });

  test('specular: a light behind an orthographic viewer gives kd + ks (H = N)', () => {
    const pixels = renderFloor(
      new Material({ diffuse: [0.3, 0.3, 0.3], specular: [0.5, 0.5, 0.5], shininess: 8 }),
      new DirectionalLight({ direction: [0, 0, -1], intensity: 0.6 }),
    );
    const v = 0.6 * (srgbToLinear(0.3) + srgbToLinear(0.5));
    expectPixels('specular', pixels, () => [v, v, v], 1);
  });

  test('a spot light lights inside its cone only', () => {
    // Spot 1 unit above the plane, half-angle 20°: radius tan 20° ≈ 0.364 on the plane.
    const pixels = renderFloor(
      new Material({ diffuse: [1, 1, 1], specular: [0, 0, 0] }),
      new AmbientLight({ intensity: 0.05 }),
      new SpotLight({
        position: [0, 0, 1],
        direction: [0, 0, -1],
        angle: (20 * Math.PI) / 180,
        penumbra: 0,
        intensity: 0.5,
      }),
    );
    const radius = Math.tan((20 * Math.PI) / 180);
    let inside = 0;
    expectPixels(
      'spot light',
      pixels,
      (x, y) => {
        const r = Math.hypot(x, y);
        // Pixels right at the cone's edge are skipped: the ramp there is 1e-4 wide in cos.
        if (Math.abs(r - radius) < 0.02) return decodePixel(pixels, x, y);
        const d2 = r * r + 1;
        const e = 0.05 + (r < radius ? 0.5 / Math.sqrt(d2) / d2 : 0);
        if (r < radius) inside++;
        return [e, e, e];
      },
      1,
    );
    assert.ok(inside >= 4, `the cone covers ${inside} pixel centres`);
  });

  test('sRGB texels come out unchanged through linear shading (exact transfer functions)', () => {
    // A 2×2 texture under ambient light 1 and a white material: output = texel.
    const texels = [10, 60, 128, 255, 200, 30, 90, 255, 255, 255, 255, 255, 0, 1, 2, 255];
    const texture = new Texture(
      { width: 2, height: 2, data: new Uint8Array(texels) },
      { filter: 'nearest', mipmaps: false, wrap: 'clamp' },
    );
    const scene = new Scene([
      new AmbientLight({ intensity: 1 }),
      texture,
      new Shape(plane({ width: 2, height: 2 }), { material: { diffuse: [1, 1, 1], specular: [0, 0, 0] } }),
    ]);
    renderer.render(scene, camera);
    const pixels = device.readPixels();
    let worst = 0;
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        const t = ((j < size / 2 ? 0 : 1) * 2 + (i < size / 2 ? 0 : 1)) * 4;
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(pixels[(j * size + i) * 4 + c]! - texels[t + c]!));
      }
    }
    console.log(`sRGB texture round trip: max error ${worst}/255`);
    assert.ok(worst <= 1, `texels changed by up to ${worst}/255`);
  });
});

function decodePixel(pixels: Uint8Array, x: number, y: number): [number, number, number] {
  const i = Math.round((x + 1) * (size / 2) - 0.5);
  const j = Math.round((y + 1) * (size / 2) - 0.5);
  const p = (j * size + i) * 4;
  return [srgbToLinear(pixels[p]! / 255), srgbToLinear(pixels[p + 1]! / 255), srgbToLinear(pixels[p + 2]! / 255)];
}

describe('more lighting cases against hand-computed values', () => {
  test('a mesh without normals is lit with its flat face normal, not left black', () => {
    const quad = new Mesh({ positions: [-2, -2, 0, 2, -2, 0, 2, 2, 0, -2, 2, 0], indices: [0, 1, 2, 0, 2, 3] });
    const scene = new Scene([
      new AmbientLight({ intensity: 0.1 }),
      new DirectionalLight({ direction: [-1, 0, -1] }),
      new Shape(quad, { material: { diffuse, specular: [0, 0, 0] } }),
    ]);
    renderer.render(scene, camera);
    const k = 0.1 + Math.SQRT1_2;
    expectPixels('flat-lit quad without normals', device.readPixels(), () => [kd[0]! * k, kd[1]! * k, kd[2]! * k], 1);
  });

  test('a point light with a range fades by the (1 − (d/r)⁴)² window', () => {
    const pixels = renderFloor(
      new Material({ diffuse: [1, 1, 1], specular: [0, 0, 0] }),
      new PointLight({ position: [0, 0, 1], intensity: 1.5, range: 2 }),
    );
    expectPixels(
      'point light with range',
      pixels,
      (x, y) => {
        const d2 = x * x + y * y + 1;
        const e = (1.5 * distanceAttenuation(Math.sqrt(d2), 2)) / Math.sqrt(d2);
        return [e, e, e];
      },
      1,
    );
  });

  test('specular in perspective uses the direction to the eye at each pixel', () => {
    // The eye at (0, 0, 2) over the plane, a light along −Z: H = normalize(L + V) varies per pixel.
    const eye = new PerspectiveCamera({
      fovY: Math.PI / 2,
      near: 0.5,
      far: 10,
      position: [0, 0, 2],
      target: [0, 0, 0],
    });
    const scene = new Scene([
      new DirectionalLight({ direction: [0, 0, -1], intensity: 0.8 }),
      new Shape(plane({ width: 8, height: 8 }), {
        material: { diffuse: [0, 0, 0], specular: [1, 1, 1], shininess: 16 },
      }),
    ]);
    renderer.render(scene, eye);
    const pixels = device.readPixels();
    let worst = 0;
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        // Pixel centre → point on the plane: tan(45°) = 1 at the image edge, at distance 2.
        const x = 2 * (-1 + (i + 0.5) * (2 / size)),
          y = 2 * (-1 + (j + 0.5) * (2 / size));
        const v = [-x, -y, 2].map((c) => c / Math.hypot(x, y, 2));
        const h = [v[0]!, v[1]!, v[2]! + 1];
        const spec = (h[2]! / Math.hypot(h[0]!, h[1]!, h[2]!)) ** 16;
        worst = Math.max(worst, Math.abs(pixels[(j * size + i) * 4]! - encode(0.8 * spec)));
      }
    }
    console.log(`perspective specular: max error ${worst}/255`);
    assert.ok(worst <= 1, `max error ${worst}`);
  });
});

// The lit pixel straight under a light at height 1 over the floor is at distance 1, so
// decay shows off-centre: at (x, y) the light is d = √(x² + y² + 1) away and cos θ = 1/d.
describe('light decay: 1/d^decay, against the analytic value of every pixel', () => {
  const white = () => new Material({ diffuse: [1, 1, 1], specular: [0, 0, 0] });
  const expected =
    (intensity: number, decay: number, range = 0) =>
    (x: number, y: number) => {
      const d = Math.sqrt(x * x + y * y + 1);
      const e = (intensity * distanceAttenuation(d, range, decay)) / d;
      return [e, e, e] as [number, number, number];
    };

  test('a point light with decay 0 does not fall off: E = I cos θ', () => {
    const pixels = renderFloor(white(), new PointLight({ position: [0, 0, 1], intensity: 0.6, decay: 0 }));
    expectPixels('point light, decay 0', pixels, expected(0.6, 0), 1);
    // The corner pixel (d ≈ 1.68) would be 2.8× darker with the inverse square.
    const corner = expected(0.6, 0)(worldX(0), worldX(0))[0];
    assert.ok(Math.abs(corner - 0.6 / Math.hypot(worldX(0), worldX(0), 1)) < 1e-12);
  });

  test('a point light with decay 1 falls off with 1/d, windowed by its range', () => {
    const pixels = renderFloor(white(), new PointLight({ position: [0, 0, 1], intensity: 0.7, decay: 1, range: 2 }));
    expectPixels('point light, decay 1, range 2', pixels, expected(0.7, 1, 2), 1);
  });

  test('the default decay is 2, the inverse square, and equals decay: 2 bit for bit', () => {
    const light = new PointLight({ position: [0, 0, 1], intensity: 0.8 });
    assert.equal(light.decay, 2);
    const byDefault = renderFloor(white(), light);
    expectPixels('point light, default decay', byDefault, expected(0.8, 2), 1);
    const explicit = renderFloor(white(), new PointLight({ position: [0, 0, 1], intensity: 0.8, decay: 2 }));
    assert.deepEqual(explicit, byDefault);
  });

  test('a spot light with decay 0 lights its cone without falloff', () => {
    const angle = (30 * Math.PI) / 180;
    const pixels = renderFloor(
      white(),
      new SpotLight({ position: [0, 0, 1], direction: [0, 0, -1], angle, penumbra: 0, intensity: 0.5, decay: 0 }),
    );
    const radius = Math.tan(angle);
    expectPixels(
      'spot light, decay 0',
      pixels,
      (x, y) => {
        const r = Math.hypot(x, y);
        // Pixels right at the cone's edge are skipped: the ramp there is 1e-4 wide in cos.
        if (Math.abs(r - radius) < 0.02) return decodePixel(pixels, x, y);
        return r < radius ? expected(0.5, 0)(x, y) : [0, 0, 0];
      },
      1,
    );
  });

  test('a shadowed point light (its lookup merged into the shading pass) honours decay', () => {
    // decay 1 and range 3, so an unset (0, 0) falloff uniform could not pass for them.
    const light = new PointLight({
      position: [0, 0, 1],
      intensity: 0.6,
      decay: 1,
      range: 3,
      shadow: { technique: 'shadow-map' },
    });
    const pixels = renderFloor(white(), light, new ShadowCasting({ light }), new Shadowed({ light }));
    expectPixels('shadowed point light, decay 1, range 3', pixels, expected(0.6, 1, 3), 1);
  });

  test('decay is validated: a negative, infinite or non-number decay names the light', () => {
    for (const bad of [-1, Number.POSITIVE_INFINITY, Number.NaN, '2']) {
      assert.throws(
        () => new SpotLight({ name: 'lamp', decay: bad as number }),
        (e: unknown) =>
          e instanceof InvalidValueError && /SpotLight "lamp"\.decay: expected finite number ≥ 0, got/.test(e.message),
      );
    }
    const light = new PointLight({ name: 'bulb' });
    assert.throws(() => {
      light.decay = -0.5;
    }, /PointLight "bulb"\.decay: expected finite number ≥ 0, got -0\.5/);
    assert.equal(light.decay, 2);
  });

  test('scene files carry decay both ways and name the JSON path of a bad one', () => {
    const { scene } = loadScene({ children: [{ type: 'spot-light', name: 's', decay: 0 }] });
    const spot = scene.children[0] as SpotLight;
    assert.equal(spot.decay, 0);
    const saved = saveScene(scene) as { children: Array<{ decay?: number }> };
    assert.equal(saved.children[0]!.decay, 0);
    assert.throws(
      () => loadScene({ children: [{ type: 'point-light', decay: -2 }] }),
      /scene\.children\[0\]\.decay: expected finite number ≥ 0, got -2/,
    );
  });
});
