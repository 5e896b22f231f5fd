/**
 * PBR shading in Chromium (WebGL2 on SwiftShader): the analytic point-light test of
 * test/pbr-shading.test.ts on the other backend. The built package is bundled into a
 * page, which renders a PBR plane for each surface and returns its pixels; each is
 * compared with the BRDF evaluated on the CPU at the ray-cast surface, leaving out the
 * plane's 1-px outline (there SwiftShader's rasteriser and the ray caster disagree about
 * single edge pixels).
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { build } from 'esbuild';
import type { Page } from 'puppeteer-core';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { srgbToLinear } from '../src/scene/color.js';
import { plane } from '../src/scene/generators.js';
import { PointLight } from '../src/scene/light.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { compareCovered, insetCovered, pointLitReference } from './helpers/pbr-reference.js';
import type { Vec3 } from './reference/camera-rays.js';

const root = join(import.meta.dirname, '..');
const size = 96;
const eye: Vec3 = [0, -1.6, 2.2];
const target: Vec3 = [0, 0, 0.3];
const lightPosition: Vec3 = [0.6, -0.4, 1.6];
const intensity = 2;

/** The page's half: renders a PBR plane of the given surface under the point light and returns readPixels. */
const pageEntry = `
import { PBRShading, PerspectiveCamera, PointLight, Renderer, Scene, Shape, createBrowserDevice, plane } from ${JSON.stringify(join(root, 'dist', 'index.js'))};
const canvas = document.createElement('canvas');
canvas.width = canvas.height = ${size};
document.body.append(canvas);
const device = createBrowserDevice(canvas);
const renderer = new Renderer(device);
const camera = new PerspectiveCamera(${JSON.stringify({ position: eye, target, fovY: Math.PI / 3, near: 0.1, far: 20 })});
window.renderPBR = (surface) => {
  const scene = new Scene([
    new PointLight({ position: ${JSON.stringify(lightPosition)}, intensity: ${intensity} }),
    new Shape(plane({ width: 3, height: 3 }), { material: { diffuse: surface.color }, attributes: [new PBRShading({ metallic: surface.metallic, roughness: surface.roughness })] }),
  ]);
  renderer.render(scene, camera);
  return Array.from(device.readPixels());
};
`;

let chromium: RunningChromium;
let page: Page;
const problems: string[] = [];

before(async () => {
  const bundle = await build({
    stdin: { contents: pageEntry, resolveDir: root, sourcefile: 'pbr-page.js' },
    bundle: true,
    format: 'esm',
    platform: 'browser',
    write: false,
    logLevel: 'silent',
  });
  chromium = await launchChromium();
  page = await chromium.browser.newPage();
  page.on('pageerror', (e) => problems.push(String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });
  await page.setContent('<!doctype html><html><body></body></html>');
  await page.addScriptTag({ type: 'module', content: bundle.outputFiles[0]!.text });
  await page.waitForFunction(() => 'renderPBR' in window, { timeout: patient(20_000) });
});

after(async () => {
  await chromium?.close();
});

const surfaces = [
  { label: 'dielectric r0.2', metallic: 0, roughness: 0.2, color: [0.8, 0.3, 0.2] },
  { label: 'metal r0.1', metallic: 1, roughness: 0.1, color: [0.95, 0.75, 0.4] },
  { label: 'half-metal r1', metallic: 0.5, roughness: 1, color: [0.7, 0.5, 0.3] },
] as const;

describe('PBR shading in Chromium against the glTF BRDF evaluated on the CPU', () => {
  for (const s of surfaces) {
    test(`a plane, ${s.label}: every pixel within 2/255 of the BRDF, the plane's 1-px outline left out`, async () => {
      const pixels = Uint8Array.from(
        await page.evaluate(
          (surface) => (window as unknown as { renderPBR(s: unknown): number[] }).renderPBR(surface),
          s as unknown as Record<string, unknown>,
        ),
      );
      const camera = new PerspectiveCamera({ position: eye, target, fovY: Math.PI / 3, near: 0.1, far: 20 });
      const scene = new Scene([
        new PointLight({ position: lightPosition, intensity }),
        new Shape(plane({ width: 3, height: 3 }), {
          material: { diffuse: [...s.color] },
          attributes: [new PBRShading({ metallic: s.metallic, roughness: s.roughness })],
        }),
      ]);
      const base = s.color.map(srgbToLinear) as [number, number, number];
      const { expected, covered } = pointLitReference(
        scene,
        camera,
        size,
        { position: lightPosition, radiance: [intensity, intensity, intensity] },
        { base, metallic: s.metallic, roughness: s.roughness },
      );
      writePng(join(outputDir, 'pbr', `chromium-${s.label.replace(/ /g, '-')}.png`), {
        width: size,
        height: size,
        data: pixels,
      });
      const r = compareCovered(pixels, expected, insetCovered(covered, size), size);
      console.log(
        `Chromium ${s.label}: ${r.pixels} px compared, max error ${r.worst}/255, mean ${r.mean.toFixed(3)}/255${r.worst ? ` (${r.where})` : ''}`,
      );
      assert.deepEqual(problems, []);
      assert.ok(r.pixels > size * size * 0.5, `the plane covers ${r.pixels} px`);
      assert.ok(r.worst <= 2, `max error ${r.worst}/255`);
    });
  }
});
