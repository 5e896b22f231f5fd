/**
 * The gallery's animation page in Chromium: it renders without errors with the shadow
 * map, the mirror and the outline in its plan; held at one time (`?t=`) two frames are
 * the same, and the frame at another time differs. Its two Khronos glTF samples load
 * and play.
 */
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { test } from 'node:test';
import { PNG } from 'pngjs';
import type { Page } from 'puppeteer-core';
import { useGallerySession } from './helpers/gallery-session.js';
import { outputDir, differingPixels } from './helpers/image-compare.js';
import { patient } from './helpers/patience.js';

const session = useGallerySession();

/** Which of the page's Khronos sample files were imported, and why others were not. */
interface SampleStatus {
  loaded: string[];
  failed: string[];
}

async function open(time: number): Promise<{ page: Page; problems: string[]; samples: SampleStatus }> {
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
  // The Khronos samples join the scene once fetched: frames compared must all have them.
  const samples = (await page.evaluate('window.effectgraphAnimationDemo.samples')) as SampleStatus;
  return { page, problems, samples };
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

test('the animation page renders its shadow, mirror and outline, and the frame follows the animation time', {
  timeout: patient(240_000),
}, async () => {
  const early = await open(0.3);
  const first = await frameAfter(early.page, 2);
  const again = await frameAfter(early.page, 2);
  const plan = (await early.page.evaluate('window.effectgraphAnimationDemo.renderer.explain()')) as string;
  const late = await open(2.9);
  const other = await frameAfter(late.page, 2);
  const same = differingPixels(first, again);
  const moved = differingPixels(first, other);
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

test('the Khronos samples AnimatedMorphCube and SimpleSkin load on the animation page and play', {
  timeout: patient(240_000),
}, async () => {
  // The page's own clips repeat every 24 s (8, 1.2 and 2 s long); the samples' (4.2 and 5.5 s) do not, so
  // between 0.3 s and 24.3 s only the samples (and their shadows, reflections and outline) differ.
  const views = [];
  for (const time of [0.3, 24.3]) {
    const view = await open(time);
    assert.deepEqual(view.samples, { loaded: ['AnimatedMorphCube.gltf', 'simple_skin.gltf'], failed: [] });
    views.push({ ...view, frame: await frameAfter(view.page, 2) });
  }
  const [early, late] = views as [(typeof views)[0], (typeof views)[0]];
  const moved = differingPixels(early.frame, late.frame);
  console.log(`animation page: ${moved} pixels differ between 0.3 s and 24.3 s, where only the samples' clips differ`);
  assert.deepEqual([...early.problems, ...late.problems], []);
  assert.ok(moved > 300, 'the samples move between the two times');
  await early.page.close();
  await late.page.close();
});
