/**
 * The CSG library in Chromium (WebGL2 on SwiftShader, via puppeteer), through the
 * demos/csg page: there EXT_depth_clamp exists (native clamping instead of the
 * emulation) and occlusion queries answer frames late (the query strategy falls back
 * to stencil counting and says so). And through test/csg-browser-page.ts: the
 * browser's depth image by image against the CPU reference computed here in Node.
 */
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import * as esbuild from 'esbuild';
import type { Page } from 'puppeteer-core';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/static-server.mjs';
import type { BrowserCase, BrowserResult } from './csg-browser-page.js';
import { basicScene, camera, compare, referenceDepth, widgetScene } from './csg-fixtures.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
let server: { url: string; close(): Promise<void> };
let chromium: RunningChromium;
let page: Page;
const problems: string[] = [];

interface DemoReport { algorithm: string; reason: string; depthComplexity: string; depthClamp: string; variant?: string; measuredDepthComplexity?: number }

before(async () => {
  const build = spawnSync(process.execPath, [join(root, 'scripts', 'build-demos.mjs')], { encoding: 'utf8' });
  assert.equal(build.status, 0, `building the demos failed:\n${build.stdout}${build.stderr}`);
  server = await startServer({ port: 0, root: join(root, 'demos') });
  chromium = await launchChromium();
  page = await chromium.browser.newPage();
  await page.setViewport({ width: 400, height: 400 });
  page.on('pageerror', (e) => problems.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
  await page.goto(new URL('csg/index.html', server.url.endsWith('/') ? server.url : `${server.url}/`).href);
  await page.waitForFunction(() => (window.effectgraphCsgDemo?.frames ?? 0) > 2, { timeout: 20000 });
});

after(async () => {
  await chromium?.close();
  await server?.close();
});

/** Selects the page's options and returns the report of a frame rendered with them. */
async function show(scene: string, algorithm: string, depthComplexity: string, distance?: number): Promise<DemoReport> {
  await page.evaluate((s, a, d, dist) => {
    const form = document.getElementById('controls') as HTMLFormElement;
    (form.elements.namedItem('scene') as HTMLSelectElement).value = s;
    (form.elements.namedItem('algorithm') as HTMLSelectElement).value = a;
    (form.elements.namedItem('depthComplexity') as HTMLSelectElement).value = d;
    const demo = window.effectgraphCsgDemo!;
    if (dist !== undefined) { demo.orbit.distance = dist; demo.orbit.apply(); }
  }, scene, algorithm, depthComplexity, distance);
  const start = await page.evaluate(() => window.effectgraphCsgDemo!.frames);
  await page.waitForFunction((f) => window.effectgraphCsgDemo!.frames > f + 1, { timeout: 20000 }, start);
  return JSON.parse(await page.evaluate(() => JSON.stringify(window.effectgraphCsgDemo!.report))) as DemoReport;
}

describe('CSG in Chromium', () => {
  test('auto picks SCS for the convex widget; no page errors', async () => {
    const r = await show('widget', 'auto', 'none', 5.5);
    console.log(`chromium widget: ${JSON.stringify(r)}`);
    assert.equal(r.algorithm, 'scs');
    assert.match(r.reason, /convex/);
    assert.deepEqual(problems, []);
  });
  test('occlusion queries arrive frames late: the strategy falls back to stencil counting and reports it', async () => {
    const r = await show('widget', 'goldfeather', 'occlusion-query');
    console.log(`chromium widget GF+OQ: ${JSON.stringify(r)}`);
    assert.equal(r.depthComplexity, 'stencil');
    assert.equal(r.measuredDepthComplexity, 5);
    assert.match(r.reason, /frames late/);
  });
  test('the near plane cutting the widget uses native EXT_depth_clamp', async () => {
    const r = await show('widget', 'scs', 'none', 1.4);
    console.log(`chromium near cut: ${JSON.stringify(r)}`);
    assert.equal(r.depthClamp, 'native');
    assert.deepEqual(problems, []);
  });
});

describe('CSG in Chromium against the CPU reference', () => {
  const pageDir = join(root, 'test', 'output', 'csg-browser-page');
  let referencePage: Page;
  let pageServer: { url: string; close(): Promise<void> };
  const pageProblems: string[] = [];
  before(async () => {
    mkdirSync(pageDir, { recursive: true });
    await esbuild.build({ entryPoints: [join(root, 'test', 'csg-browser-page.ts')], outfile: join(pageDir, 'main.js'), bundle: true,
      format: 'esm', platform: 'browser', target: 'es2022', logLevel: 'warning' });
    writeFileSync(join(pageDir, 'index.html'), '<!doctype html><meta charset="utf-8"><link rel="icon" href="data:,"><script type="module" src="main.js"></script>\n');
    pageServer = await startServer({ port: 0, root: pageDir });
    referencePage = await chromium.browser.newPage();
    referencePage.on('pageerror', (e) => pageProblems.push(String(e)));
    referencePage.on('console', (m) => { if (m.type() === 'error') pageProblems.push(m.text()); });
    await referencePage.goto(new URL('index.html', pageServer.url.endsWith('/') ? pageServer.url : `${pageServer.url}/`).href);
    await referencePage.waitForFunction(() => window.csgReference !== undefined, { timeout: 20000 });
  });
  after(async () => { await pageServer?.close(); });

  const scenes = { basic: basicScene, widget: widgetScene };
  const overview = { eye: [2.2, 1.8, 3.6] as [number, number, number], near: 1, far: 20 };
  const nearCut = { eye: [0.4, 0.3, 3.2] as [number, number, number], near: 2.3, far: 10 };
  const convexSettings = [
    { algorithm: 'goldfeather', depthComplexity: 'none' }, { algorithm: 'goldfeather', depthComplexity: 'stencil' },
    { algorithm: 'scs', depthComplexity: 'none' }, { algorithm: 'scs', depthComplexity: 'stencil' },
  ] as const;
  const cases: [string, BrowserCase][] = [
    ...convexSettings.map((options): [string, BrowserCase] => ['basic', { scene: 'basic', ...overview, options }]),
    ...convexSettings.map((options): [string, BrowserCase] => ['widget', { scene: 'widget', ...overview, options }]),
    ...convexSettings.map((options): [string, BrowserCase] => ['near cut', { scene: 'widget', ...nearCut, options }]),
  ];
  for (const [name, c] of cases) {
    test(`${name}, ${c.options.algorithm} + ${c.options.depthComplexity}: depth attachment and EQUAL shading match the ray caster`, async () => {
      const result: BrowserResult = JSON.parse(await referencePage.evaluate((bc) => JSON.stringify(window.csgReference.render(bc)), c)) as BrowserResult;
      const size = await referencePage.evaluate(() => window.csgReference.size);
      const ref = referenceDepth(scenes[c.scene](), camera(c.eye, 1, c.near, c.far), size, size);
      const depth = compare(new Uint8Array(Buffer.from(result.depth, 'base64')), ref);
      const shaded = compare(new Uint8Array(Buffer.from(result.shaded, 'base64')), ref);
      const caps = ref.depth.filter((d) => d === 0).length;
      console.log(`chromium ${name} [${result.report.algorithm}, ${result.report.depthComplexity}, clamp ${result.report.depthClamp}, k=${result.report.measuredDepthComplexity ?? '-'}]: ` +
        `depth attachment mismatch ${(depth.mismatch * 100).toFixed(3)} % (${depth.mismatchPixels} px of ${depth.covered} covered, ${caps} cap px), ` +
        `max depth error ${depth.maxDepthError.toExponential(2)} (${depth.maxSlopeError.toFixed(3)} px of slope) rms ${depth.rmsDepthError.toExponential(2)}; EQUAL shading mismatch ${(shaded.mismatch * 100).toFixed(3)} %, ` +
        `max depth error ${shaded.maxDepthError.toExponential(2)} (${shaded.maxSlopeError.toFixed(3)} px)`);
      assert.equal(result.error, 0, 'no GL error');
      assert.equal(result.report.algorithm, c.options.algorithm);
      assert.equal(result.report.depthClamp, name === 'near cut' ? 'native' : 'off');
      assert.ok(depth.covered > size * size * 0.1, 'the scene covers a good part of the image');
      for (const [what, m] of [['depth attachment', depth], ['EQUAL shading', shaded]] as const) {
        assert.ok(m.mismatch <= 0.005, `${what}: coverage mismatch ${(m.mismatch * 100).toFixed(3)} % exceeds 0.5 %`);
        // SwiftShader snaps vertices to a coarser subpixel grid than llvmpipe: at grazing faces that is a depth error
        // of ~1e-4 (headless-gl: < 1e-6), so the bound is a fraction of a pixel of the local depth slope.
        assert.ok(m.maxSlopeError < 0.125, `${what}: max depth error ${m.maxDepthError} is ${m.maxSlopeError} px of the local depth slope`);
      }
      if (name === 'near cut') assert.ok(caps > 500, 'the view has a sizeable cap');
      assert.deepEqual(pageProblems, []);
    });
  }
});
