/**
 * The irradiance of an environment light as nine spherical-harmonic coefficients
 * (projected on the GPU from the prefiltered radiance cube, read back once), against the
 * irradiance computed on the CPU in float64 from the environment's analytic radiance by
 * cosine quadrature, over 1000 normals spread over the sphere.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { EnvironmentLight } from '../src/scene/environment-light.js';
import { ProgramCache } from '../src/shaders/program-cache.js';
import { EnvironmentLightingCache } from '../src/techniques/shading/environment-lighting.js';

const device = createHeadlessDevice(4, 4);
const programs = new ProgramCache(device);
const cache = new EnvironmentLightingCache(device, { frame: 0 }, programs);
after(() => {
  cache.dispose();
  programs.dispose();
  device.dispose();
});

type V3 = [number, number, number];
const dot = (a: V3, b: V3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const normalize = (a: V3): V3 => {
  const l = Math.hypot(a[0], a[1], a[2]);
  return [a[0] / l, a[1] / l, a[2] / l];
};

/** An equirectangular image of `radiance` at texel centres (top row up, centre column along −Z). */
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

/** ∫ L(l) max(n·l, 0) dl / π by a 100 × 200 midpoint rule in latitude and longitude. */
function irradiance(radiance: (d: V3) => V3, n: V3): V3 {
  const sum: V3 = [0, 0, 0];
  const rows = 100;
  const cols = 200;
  for (let i = 0; i < rows; i++) {
    const theta = (Math.PI * (i + 0.5)) / rows;
    const dOmega = ((Math.PI / rows) * (2 * Math.PI)) / cols;
    for (let j = 0; j < cols; j++) {
      const phi = (2 * Math.PI * (j + 0.5)) / cols;
      const l: V3 = [Math.sin(theta) * Math.cos(phi), Math.cos(theta), Math.sin(theta) * Math.sin(phi)];
      const cos = dot(n, l);
      if (cos <= 0) continue;
      const L = radiance(l);
      const w = cos * Math.sin(theta) * dOmega;
      for (let c = 0; c < 3; c++) sum[c]! += L[c]! * w;
    }
  }
  return sum.map((s) => s / Math.PI) as V3;
}

/** The shader's sum of the coefficients at unit direction d, clamped at 0 as the shader does. */
function evaluate(sh: Float32Array, d: V3): V3 {
  const [x, y, z] = d;
  const basis = [1, y, z, x, x * y, y * z, 3 * z * z - 1, x * z, x * x - y * y];
  return [0, 1, 2].map((c) =>
    Math.max(
      0,
      basis.reduce((s, b, k) => s + b * sh[3 * k + c]!, 0),
    ),
  ) as V3;
}

/** `count` directions spread evenly over the sphere (a Fibonacci lattice). */
function directions(count: number): V3[] {
  const golden = Math.PI * (3 - Math.sqrt(5));
  return Array.from({ length: count }, (_, i) => {
    const y = 1 - (2 * (i + 0.5)) / count;
    const r = Math.sqrt(1 - y * y);
    return [r * Math.cos(golden * i), y, r * Math.sin(golden * i)] as V3;
  });
}

function measure(name: string, radiance: (d: V3) => V3): { worst: number; mean: number; peak: number } {
  const light = new EnvironmentLight({
    name,
    equirectangular: { width: 256, height: 128, data: equirectangular(256, 128, radiance) },
  });
  const maps = cache.get(light);
  assert.ok(maps, 'an image environment is prefiltered on first use');
  const normals = directions(1000);
  const reference = normals.map((n) => irradiance(radiance, n));
  const peak = Math.max(...reference.flat());
  let worst = 0;
  let total = 0;
  normals.forEach((n, i) => {
    const got = evaluate(maps.irradiance, n);
    for (let c = 0; c < 3; c++) {
      const e = Math.abs(got[c]! - reference[i]![c]!);
      worst = Math.max(worst, e);
      total += e;
    }
  });
  const mean = total / (3 * normals.length);
  console.log(
    `irradiance SH, ${name}: worst ${((100 * worst) / peak).toFixed(2)} %, mean ${((100 * mean) / peak).toFixed(2)} % of the brightest irradiance (${peak.toFixed(3)}) over ${normals.length} normals`,
  );
  return { worst: worst / peak, mean: mean / peak, peak };
}

describe('EnvironmentLight: irradiance as nine spherical-harmonic coefficients', () => {
  test('a uniform environment gives its radiance for every normal (within 0.1 %)', () => {
    const { worst } = measure('uniform', () => [0.7, 0.7, 0.7]);
    assert.ok(worst <= 0.001, `worst ${(100 * worst).toFixed(3)} %`);
  });

  test('a sky with a soft lobe (cos⁶): within 2 % of the brightest irradiance', () => {
    const sun = normalize([0.6, 0.5, 0.6]);
    const { worst, mean } = measure('soft sky', (d) => {
      const up = 0.5 + 0.5 * d[1];
      const lobe = 1.6 * Math.max(0, dot(d, sun)) ** 6;
      return [0.08 + 0.25 * up + lobe, 0.07 + 0.32 * up + 0.85 * lobe, 0.05 + 0.45 * up + 0.6 * lobe];
    });
    assert.ok(worst <= 0.02 && mean <= 0.006, `worst ${(100 * worst).toFixed(2)} %, mean ${(100 * mean).toFixed(2)} %`);
  });

  test('the benchmark sky (a sharp cos⁴⁸ lobe of radiance 12, a ground): within 4 % of the brightest irradiance', () => {
    // Bands 0–2 cannot follow a sharp light's irradiance exactly (Ramamoorthi and
    // Hanrahan bound the error by a few per cent of it for a point light).
    const sun = normalize([0.37, 0.6, 0.71]);
    const { worst, mean } = measure('sharp sky', (d) => {
      if (d[1] < 0) return [0.25, 0.2, 0.15];
      const lobe = 12 * Math.max(0, dot(d, sun)) ** 48;
      const up = 0.4 + 0.6 * d[1];
      return [0.3 * up + lobe, 0.45 * up + 0.9 * lobe, 0.85 * up + 0.7 * lobe];
    });
    assert.ok(worst <= 0.04 && mean <= 0.015, `worst ${(100 * worst).toFixed(2)} %, mean ${(100 * mean).toFixed(2)} %`);
  });
});
