/**
 * The gallery's animation page in Chromium: it renders without errors with the shadow
 * map, the mirror and the outline in its plan; held at one time (`?t=`) two frames are
 * the same, and the frame at another time differs.
 */
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { test } from 'node:test';
import { PNG } from 'pngjs';
import type { Page } from 'puppeteer-core';
import { useGallerySession } from './helpers/gallery-session.js';
import { outputDir } from './helpers/image-compare.js';
import { patient } from './helpers/patience.js';

const session = useGallerySession();

async function open(time: number): Promise<{ page: Page; problems: string[] }> {
  const page = await session.chromium.browser.newPage();
  await page.setViewport({ width: 480, height: 320 });
  const problems: string[] = [];
  page.on('pageerror', (error) => problems.push(`page error: ${(error as Error).message ?? String(error)}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
  });
  const response = await page.goto(new URL(`/animation/?t=${time}`, session.server.url).href, { waitUntil: 'load' });
  assert.equal(response?.status(), 200);
  // The overlay's frame-rate line changes every second and lies over the canvas.
  await page.addStyleTag({ content: '.overlay { display: none !important; }' });
  return { page, problems };
}

/** Waits until the page has drawn `n` more frames, then returns the canvas as RGBA. */
async function frameAfter(page: Page, n: number): Promise<Uint8Array> {
  const start = (await page.evaluate('window.effectgraphAnimationDemo.frames()')) as number;
  await page.waitForFunction(`window.effectgraphAnimationDemo.frames() >= ${start + n}`, {
    timeout: patient(60_000),
  });
  const canvas = await page.$('#view');
  const bytes = Buffer.from(await canvas!.screenshot({ type: 'png' }));
  mkdirSync(outputDir, { recursive: true });
  writeFileSync(join(outputDir, 'animation-page.png'), bytes);
  return new Uint8Array(PNG.sync.read(bytes).data);
}

function differing(a: Uint8Array, b: Uint8Array): number {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) n++;
  return n;
}

test('the animation page renders its shadow, mirror and outline, and the frame follows the animation time', {
  timeout: patient(240_000),
}, async () => {
  const early = await open(0.3);
  const first = await frameAfter(early.page, 2);
  const again = await frameAfter(early.page, 2);
  const plan = (await early.page.evaluate('window.effectgraphAnimationDemo.renderer.explain()')) as string;
  const late = await open(2.9);
  const other = await frameAfter(late.page, 2);
  const same = differing(first, again);
  const moved = differing(first, other);
  console.log(
    `animation page: ${same} pixels differ between two frames held at 0.3 s, ${moved} between 0.3 s and 2.9 s (of ${first.length / 4})`,
  );
  assert.deepEqual([...early.problems, ...late.problems], []);
  assert.match(plan, /shadow/i, plan);
  assert.match(plan, /mirror/i, plan);
  assert.match(plan, /silhouette/i, plan);
  assert.equal(same, 0, 'held at one time, the scene stands still');
  assert.ok(moved > 500, 'the arm and the block are elsewhere at 2.9 s');
  await early.page.close();
  await late.page.close();
});
