/**
 * The white furnace test: a white sphere in a uniform white environment (an ambient
 * light of intensity 1 is a uniform environment of radiance 1) must come out uniformly
 * white at every roughness, metal or dielectric — energy is neither made nor lost.
 * Single-scattering GGX alone loses energy at high roughness; the figure it would
 * reflect is printed beside each result (numerical integral of the BRDF, float64).
 * The ambient term's multiple-scattering compensation makes a white surface reflect
 * exactly 1 for any split-sum scale and bias, so this test proves the shader's energy
 * bookkeeping in every term (no light added, lost, or NaN), not the accuracy of the
 * DFG fit: that fit (Karis) gives 0.45 at roughness 1 where the integral is 0.307.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { sphere } from '../src/scene/generators.js';
import { AmbientLight } from '../src/scene/light.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { pbrDirect } from './helpers/pbr-reference.js';
import { regionOf } from './helpers/reflection-reference.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 64;
const { device, renderer } = headlessRenderer(size);
const camera = new PerspectiveCamera({ position: [0, 0, 3], target: [0, 0, 0], fovY: 0.8, near: 0.1, far: 10 });

/** Directional albedo of single scattering seen along the normal: ∫ BRDF cos dω, by quadrature over the light's polar angle. */
function singleScatteringAlbedo(metallic: number, roughness: number): number {
  const steps = 20000;
  let sum = 0;
  for (let k = 0; k < steps; k++) {
    const theta = ((k + 0.5) / steps) * (Math.PI / 2);
    const l: [number, number, number] = [Math.sin(theta), 0, Math.cos(theta)];
    const out = pbrDirect({ base: [1, 1, 1], metallic, roughness }, [0, 0, 1], [0, 0, 1], l, [1, 1, 1])[0]!;
    // pbrDirect is π·BRDF·cosθ; the azimuth gives 2π, the solid angle sinθ dθ.
    sum += (out / Math.PI) * 2 * Math.PI * Math.sin(theta) * (Math.PI / 2 / steps);
  }
  return sum;
}

describe('white furnace: a white sphere in a uniform white environment is uniformly white', () => {
  for (const metallic of [1, 0]) {
    for (const roughness of [0, 0.25, 0.5, 0.75, 1]) {
      test(`metallic ${metallic}, roughness ${roughness}: every sphere pixel within 2/255 of white`, () => {
        const scene = new Scene(
          [
            new AmbientLight({ intensity: 1 }),
            new PBRShading({ metallic, roughness }),
            new Shape(sphere({ radius: 1, widthSegments: 64, heightSegments: 32 }), {
              name: 'ball',
              material: { diffuse: [1, 1, 1] },
            }),
          ],
          { background: [0, 0, 0, 1] },
        );
        renderer.render(scene, camera);
        const pixels = device.readPixels();
        const region = regionOf(scene, camera, 'ball', size);
        let worst = 0;
        let count = 0;
        for (let p = 0; p < size * size; p++) {
          if (!region[p]) continue;
          count++;
          for (let c = 0; c < 3; c++) worst = Math.max(worst, 255 - pixels[4 * p + c]!);
        }
        writePng(join(outputDir, 'pbr', `furnace-m${metallic}-r${roughness}.png`), {
          width: size,
          height: size,
          data: pixels,
        });
        const albedo = singleScatteringAlbedo(metallic, roughness);
        console.log(
          `furnace metallic ${metallic} roughness ${roughness}: ${count} px, worst ${worst}/255 below white; single scattering alone would reflect ${(albedo * 100).toFixed(1)} % at normal view`,
        );
        assert.ok(count > 1500, `the sphere covers ${count} px`);
        assert.ok(worst <= 2, `a pixel is ${worst}/255 below white`);
      });
    }
  }
});
