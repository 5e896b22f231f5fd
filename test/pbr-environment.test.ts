/**
 * Image-based lighting of PBR shapes by an `EnvironmentLight`: the white furnace in a
 * uniform white environment, and a non-uniform environment against the split-sum
 * integral computed on the CPU (float64) from the environment's analytic radiance —
 * prefiltered radiance along the reflected ray by dense GGX quadrature, irradiance by
 * cosine quadrature, and the BRDF's scale and bias of f0 by quadrature of this BRDF.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { EnvironmentLight } from '../src/scene/environment-light.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { sphere } from '../src/scene/generators.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 64;
const { device, renderer } = headlessRenderer(size);
const fovY = 0.8;
const camera = new PerspectiveCamera({ position: [0, 0, 3], target: [0, 0, 0], fovY, near: 0.1, far: 10 });

type V3 = [number, number, number];
const dot = (a: V3, b: V3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const normalize = (a: V3): V3 => {
  const l = Math.hypot(a[0], a[1], a[2]);
  return [a[0] / l, a[1] / l, a[2] / l];
};

/** An equirectangular image of `radiance`, sampled at texel centres (top row up, centre column along −Z). */
function equirectangular(width: number, height: number, radiance: (d: V3) => V3): Float32Array {
  const data = new Float32Array(width * height * 3);
  for (let y = 0; y < height; y++) {
    const theta = (Math.PI * (y + 0.5)) / height;
    for (let x = 0; x < width; x++) {
      const azimuth = 2 * Math.PI * ((x + 0.5) / width - 0.5);
      const d: V3 = [Math.sin(theta) * Math.sin(azimuth), Math.cos(theta), -Math.sin(theta) * Math.cos(azimuth)];
      data.set(radiance(d), (y * width + x) * 3);
    }
  }
  return data;
}

function ball(metallic: number, roughness: number, environment: EnvironmentLight): Scene {
  return new Scene(
    [
      environment,
      new PBRShading({ metallic, roughness }),
      new Shape(sphere({ radius: 1, widthSegments: 128, heightSegments: 64 }), {
        name: 'ball',
        material: { diffuse: [1, 1, 1] },
      }),
    ],
    { background: [0, 0, 0, 1] },
  );
}

/** Each pixel whose centre's ray hits the unit sphere well inside its outline: normal and direction to the eye (view = world axes). */
function spherePixels(minCosine: number): { pixel: number; n: V3; v: V3 }[] {
  const out: { pixel: number; n: V3; v: V3 }[] = [];
  const t = Math.tan(fovY / 2);
  for (let py = 0; py < size; py++) {
    for (let px = 0; px < size; px++) {
      const dir = normalize(
        [((px + 0.5) / size) * 2 - 1, ((py + 0.5) / size) * 2 - 1, 0].map((c, i) => (i < 2 ? c * t : -1)) as V3,
      );
      // Eye at the origin of view space, sphere centre at (0, 0, -3).
      const b = dot(dir, [0, 0, -3]);
      const disc = b * b - (9 - 1);
      if (disc <= 0) continue;
      const s = b - Math.sqrt(disc);
      const n: V3 = [dir[0] * s, dir[1] * s, dir[2] * s + 3];
      const v: V3 = [-dir[0], -dir[1], -dir[2]];
      if (dot(n, v) < minCosine) continue;
      out.push({ pixel: py * size + px, n, v });
    }
  }
  return out;
}

/** A frame around `n`: two tangents. */
function frame(n: V3): [V3, V3] {
  const up: V3 = Math.abs(n[2]) < 0.999 ? [0, 0, 1] : [1, 0, 0];
  const tx = normalize([up[1] * n[2] - up[2] * n[1], up[2] * n[0] - up[0] * n[2], up[0] * n[1] - up[1] * n[0]]);
  const ty: V3 = [n[1] * tx[2] - n[2] * tx[1], n[2] * tx[0] - n[0] * tx[2], n[0] * tx[1] - n[1] * tx[0]];
  return [tx, ty];
}

const grid = 40;

/** ∫ L(l) D(h) (n·l) dl / ∫ D(h) (n·l) dl with n = v = r: GGX half vectors on a regular grid of the distribution's inverse CDF. */
function prefiltered(radiance: (d: V3) => V3, r: V3, roughness: number): V3 {
  if (roughness === 0) return radiance(r);
  const a2 = roughness ** 4;
  const [tx, ty] = frame(r);
  const sum: V3 = [0, 0, 0];
  let weight = 0;
  for (let i = 0; i < grid; i++) {
    const u = (i + 0.5) / grid;
    const cos = Math.sqrt((1 - u) / (1 + (a2 - 1) * u));
    const sin = Math.sqrt(1 - cos * cos);
    for (let j = 0; j < grid; j++) {
      const phi = (2 * Math.PI * (j + 0.5)) / grid;
      const h: V3 = [0, 1, 2].map(
        (c) => tx[c]! * sin * Math.cos(phi) + ty[c]! * sin * Math.sin(phi) + r[c]! * cos,
      ) as V3;
      const l: V3 = [0, 1, 2].map((c) => 2 * cos * h[c]! - r[c]!) as V3;
      const nl = dot(r, l);
      if (nl <= 0) continue;
      const L = radiance(l);
      for (let c = 0; c < 3; c++) sum[c]! += L[c]! * nl;
      weight += nl;
    }
  }
  return sum.map((s) => s / weight) as V3;
}

/** ∫ L(l) (n·l) dl / π: cosine-distributed directions on a regular grid. */
function irradiance(radiance: (d: V3) => V3, n: V3): V3 {
  const [tx, ty] = frame(n);
  const sum: V3 = [0, 0, 0];
  for (let i = 0; i < grid; i++) {
    const u = (i + 0.5) / grid;
    const cos = Math.sqrt(1 - u);
    const sin = Math.sqrt(u);
    for (let j = 0; j < grid; j++) {
      const phi = (2 * Math.PI * (j + 0.5)) / grid;
      const l: V3 = [0, 1, 2].map(
        (c) => tx[c]! * sin * Math.cos(phi) + ty[c]! * sin * Math.sin(phi) + n[c]! * cos,
      ) as V3;
      const L = radiance(l);
      for (let c = 0; c < 3; c++) sum[c]! += L[c]!;
    }
  }
  return sum.map((s) => s / (grid * grid)) as V3;
}

/** The split-sum scale and bias of f0 for this BRDF (GGX, Smith height-correlated, Schlick): ∫ (1 − Fc) f cos, ∫ Fc f cos over the hemisphere. */
function brdfScaleBias(nv: number, roughness: number): [number, number] {
  const alpha = Math.max(roughness, 0.045) ** 2;
  const a2 = alpha * alpha;
  const v: V3 = [Math.sqrt(1 - nv * nv), 0, nv];
  const steps = 64;
  let scale = 0;
  let bias = 0;
  for (let i = 0; i < steps; i++) {
    const u = (i + 0.5) / steps;
    const cos = Math.sqrt((1 - u) / (1 + (a2 - 1) * u));
    const sin = Math.sqrt(1 - cos * cos);
    for (let j = 0; j < steps; j++) {
      const phi = (2 * Math.PI * (j + 0.5)) / steps;
      const h: V3 = [sin * Math.cos(phi), sin * Math.sin(phi), cos];
      const vh = dot(v, h);
      const l: V3 = [2 * vh * h[0] - v[0], 2 * vh * h[1] - v[1], 2 * vh * h[2] - v[2]];
      const nl = l[2];
      if (nl <= 0 || vh <= 0) continue;
      const visibility = 0.5 / (nl * Math.sqrt(nv * nv * (1 - a2) + a2) + nv * Math.sqrt(nl * nl * (1 - a2) + a2));
      const g = (visibility * 4 * vh * nl) / cos;
      const fc = (1 - vh) ** 5;
      scale += (1 - fc) * g;
      bias += fc * g;
    }
  }
  return [scale / (steps * steps), bias / (steps * steps)];
}

/** The shader's split sum with exact integrals: base colour white. */
function splitSum(radiance: (d: V3) => V3, n: V3, v: V3, metallic: number, roughness: number): V3 {
  const nv = Math.max(dot(n, v), 1e-4);
  const r: V3 = [0, 1, 2].map((c) => 2 * nv * n[c]! - v[c]!) as V3;
  const [a, b] = brdfScaleBias(nv, roughness);
  const pre = prefiltered(radiance, r, Math.max(roughness, 0.045));
  const irr = irradiance(radiance, n);
  const f0 = metallic + (1 - metallic) * 0.04;
  const single = f0 * a + b;
  const lost = 1 - (a + b);
  const averageFresnel = f0 + (1 - f0) / 21;
  const multiple = (lost * single * averageFresnel) / (1 - lost * averageFresnel);
  const diffuse = (1 - metallic) * (1 - single - multiple);
  return [0, 1, 2].map((c) => single * pre[c]! + (multiple + diffuse) * irr[c]!) as V3;
}

const toSrgb8 = (x: number) => {
  const c = Math.min(1, Math.max(0, x));
  return 255 * (c <= 0.0031308 ? c * 12.92 : 1.055 * c ** (1 / 2.4) - 0.055);
};

describe('EnvironmentLight: image-based lighting of PBR shapes', () => {
  const white = new EnvironmentLight({
    name: 'white',
    equirectangular: { width: 16, height: 8, data: new Float32Array(16 * 8 * 3).fill(1) },
  });
  for (const metallic of [1, 0]) {
    for (const roughness of [0, 0.3, 0.6, 1]) {
      test(`white furnace, metallic ${metallic}, roughness ${roughness}: every sphere pixel within 2/255 of white`, () => {
        renderer.render(ball(metallic, roughness, white), camera);
        const pixels = device.readPixels();
        let worst = 0;
        const inside = spherePixels(0.05);
        for (const { pixel } of inside)
          for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(255 - pixels[4 * pixel + c]!));
        console.log(
          `IBL furnace metallic ${metallic} roughness ${roughness}: ${inside.length} px, worst ${worst}/255 from white`,
        );
        assert.ok(inside.length > 1000);
        assert.ok(worst <= 2, `a pixel is ${worst}/255 from white`);
        // The environment was prefiltered once, on first use, and is reused after.
        assert.equal(renderer.stats.dynamicTextureRenders, metallic === 1 && roughness === 0 ? 1 : 0);
      });
    }
  }

  // A sky brighter toward +Y, warmer toward the ground, and a soft bright lobe.
  const sun = normalize([0.6, 0.5, 0.6]);
  const sky = (d: V3): V3 => {
    const up = 0.5 + 0.5 * d[1];
    const lobe = 1.6 * Math.max(0, dot(d, sun)) ** 6;
    return [0.08 + 0.25 * up + lobe, 0.07 + 0.32 * up + 0.85 * lobe, 0.05 + 0.45 * up + 0.6 * lobe];
  };
  const environment = new EnvironmentLight({
    name: 'sky',
    equirectangular: { width: 256, height: 128, data: equirectangular(256, 128, sky) },
  });
  for (const [metallic, roughness] of [
    [1, 0],
    [1, 0.2],
    [1, 0.5],
    [1, 1],
    [0, 0.5],
  ] as const) {
    test(`non-uniform environment, metallic ${metallic}, roughness ${roughness}: within 4/255 of the split-sum integral`, () => {
      renderer.render(ball(metallic, roughness, environment), camera);
      const pixels = device.readPixels();
      const expected = new Uint8Array(size * size * 4);
      let worst = 0;
      let total = 0;
      const inside = spherePixels(0.15);
      for (const { pixel, n, v } of inside) {
        const ref = splitSum(sky, n, v, metallic, roughness);
        for (let c = 0; c < 3; c++) {
          const e = toSrgb8(ref[c]!);
          expected[4 * pixel + c] = Math.round(e);
          const err = Math.abs(pixels[4 * pixel + c]! - e);
          worst = Math.max(worst, err);
          total += err;
        }
        expected[4 * pixel + 3] = 255;
      }
      const name = `ibl-m${metallic}-r${roughness}`;
      writePng(join(outputDir, 'pbr', `${name}.png`), { width: size, height: size, data: pixels });
      writePng(join(outputDir, 'pbr', `${name}-reference.png`), { width: size, height: size, data: expected });
      console.log(
        `IBL metallic ${metallic} roughness ${roughness}: ${inside.length} px, worst ${worst.toFixed(2)}/255, mean ${(total / (3 * inside.length)).toFixed(2)}/255 from the split-sum integral`,
      );
      assert.ok(inside.length > 1000);
      assert.ok(worst <= 4, `a pixel is ${worst.toFixed(2)}/255 off`);
    });
  }

  test('the maps are made again when the image changes, and not otherwise', () => {
    const light = new EnvironmentLight({
      equirectangular: { width: 8, height: 4, data: new Float32Array(96).fill(0.5) },
    });
    const scene = ball(1, 0.5, light);
    renderer.render(scene, camera);
    assert.equal(renderer.stats.dynamicTextureRenders, 1);
    renderer.render(scene, camera);
    assert.equal(renderer.stats.dynamicTextureRenders, 0);
    const grey = device.readPixels()[4 * (32 * size + 32)]!;
    light.equirectangular = { width: 8, height: 4, data: new Float32Array(96).fill(0.25) };
    renderer.render(scene, camera);
    assert.equal(renderer.stats.dynamicTextureRenders, 1);
    assert.ok(device.readPixels()[4 * (32 * size + 32)]! < grey - 20, 'the darker image darkens the ball');
  });

  test('bad images and two environments on one shape are refused by name', () => {
    assert.throws(
      () => new EnvironmentLight({ name: 'e', equirectangular: { width: 4, height: 2, data: new Float32Array(5) } }),
      (e: unknown) => e instanceof InvalidValueError && /EnvironmentLight "e"\.equirectangular\.data/.test(e.message),
    );
    const nan = new Float32Array(24);
    nan[7] = Number.NaN;
    assert.throws(
      () => new EnvironmentLight({ name: 'e', equirectangular: { width: 4, height: 2, data: nan } }),
      /value 7 is NaN/,
    );
    assert.throws(
      () =>
        new EnvironmentLight({
          name: 'e',
          cubeSize: 100,
          equirectangular: { width: 4, height: 2, data: new Float32Array(24) },
        }),
      /cubeSize/,
    );
    // The smallest cube holds the six roughness levels (32 texels down to 1); 16 could not and is refused.
    assert.throws(
      () =>
        new EnvironmentLight({
          name: 'e',
          cubeSize: 16,
          equirectangular: { width: 4, height: 2, data: new Float32Array(24) },
        }),
      (e: unknown) =>
        e instanceof InvalidValueError &&
        /EnvironmentLight "e"\.cubeSize: expected integer in \[32,1024\], got 16/.test(e.message),
    );
    const smallest = new EnvironmentLight({
      name: 's',
      cubeSize: 32,
      equirectangular: { width: 4, height: 2, data: new Float32Array(24).fill(1) },
    });
    renderer.render(
      new Scene([smallest, new PBRShading({ metallic: 1, roughness: 0.5 }), new Shape(sphere())]),
      camera,
    );
    const lit = device.readPixels();
    const centre = ((size / 2) * size + size / 2) * 4;
    assert.ok(lit[centre]! > 100, `a sphere in a white environment of cubeSize 32 is lit: ${lit[centre]}`);
    const a = new EnvironmentLight({ name: 'a', equirectangular: { width: 4, height: 2, data: new Float32Array(24) } });
    const b = new EnvironmentLight({ name: 'b', equirectangular: { width: 4, height: 2, data: new Float32Array(24) } });
    const scene = new Scene([a, b, new PBRShading(), new Shape(sphere(), { name: 'ball' })]);
    assert.throws(() => renderer.render(scene, camera), /EnvironmentLight "a" and EnvironmentLight "b"/);
  });

  test('the prefiltered maps are single floats where the context filters them, half floats elsewhere', () => {
    // A software rasteriser converts every half-float texel it filters: single floats
    // made the benchmark's frame with an environment 0.63x as long in Chromium.
    for (const filterable of [true, false]) {
      const own = createHeadlessDevice(8, 8);
      const gl = own.gl;
      Object.defineProperty(own, 'capabilities', {
        value: { ...own.capabilities, floatLinearFiltering: filterable && own.capabilities.floatLinearFiltering },
      });
      const formats = new Map<string, number[]>();
      const allocate = gl.texStorage2D.bind(gl);
      gl.texStorage2D = (target: GLenum, levels: GLsizei, format: GLenum, width: GLsizei, height: GLsizei) => {
        const kind = target === gl.TEXTURE_CUBE_MAP ? 'cube' : '2d';
        formats.set(kind, [...(formats.get(kind) ?? []), format]);
        allocate(target, levels, format, width, height);
      };
      const own3d = new Renderer(own);
      try {
        const light = new EnvironmentLight({
          equirectangular: { width: 8, height: 4, data: new Float32Array(96).fill(1) },
        });
        own3d.render(new Scene([light, new PBRShading(), new Shape(sphere(), { name: 'ball' })]), camera);
        const want = filterable && own.capabilities.floatLinearFiltering ? gl.RGBA32F : gl.RGBA16F;
        const name = (f: number) =>
          f === gl.RGBA32F ? 'RGBA32F' : f === gl.RGBA16F ? 'RGBA16F' : `0x${f.toString(16)}`;
        console.log(
          `float filtering ${filterable ? 'on' : 'off'}: cubes ${formats.get('cube')?.map(name).join(', ')}; 2D ${formats.get('2d')?.map(name).join(', ')}`,
        );
        // The radiance, specular and irradiance cubes, and the BRDF table.
        assert.deepEqual(formats.get('cube'), [want, want, want]);
        assert.deepEqual(formats.get('2d'), [want]);
      } finally {
        own3d.dispose();
        own.dispose();
      }
    }
  });
});
