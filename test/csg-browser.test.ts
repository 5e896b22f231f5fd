/**
 * The CSG library in Chromium (WebGL2 on SwiftShader, via puppeteer), through the
 * demos/csg page: there EXT_depth_clamp exists (native clamping instead of the
 * emulation) and occlusion queries answer frames late (the query strategy falls back
 * to stencil counting and says so).
 */
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { dirname, join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import type { Page } from 'puppeteer-core';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/static-server.mjs';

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
