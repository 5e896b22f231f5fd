/**
 * Glass in Chromium, where WebGL's drawingBufferStorage makes the canvas's drawing
 * buffer sRGB-encoded: the frame blends in linear light straight in the canvas, and
 * its image is byte for byte the one the sRGB frame target and its copy to the canvas
 * give (the route of a browser without drawingBufferStorage, and of headless-gl).
 * Needs Chromium (scripts/chromium.mjs) and the built demos.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { saveScene } from '../src/scene/scene-file.js';
import { useGallerySession } from './helpers/gallery-session.js';
import { patient } from './helpers/patience.js';
import { interpenetratingCamera, interpenetratingScene } from './helpers/transparency-scenes.js';

const session = useGallerySession();

test('sorted glass drawn into the sRGB canvas gives the frame target’s image without the target and its copy', {
  timeout: patient(90_000),
}, async () => {
  const page = await session.chromium.browser.newPage();
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
  await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
  const json = JSON.parse(
    JSON.stringify(saveScene(interpenetratingScene({ technique: 'sorted' }), interpenetratingCamera)),
  );
  const size = 160;
  const report = await page.evaluate((j, w) => window.srgbCanvasAgainstFrameTarget(j, w, w), json, size);
  const a = Buffer.from(report.canvas.pixels, 'base64'),
    b = Buffer.from(report.frameTarget.pixels, 'base64');
  let differing = 0,
    worst = 0,
    glass = 0;
  for (let i = 0; i < a.length; i++) {
    const d = Math.abs(a[i]! - b[i]!);
    if (d > 0) differing++;
    worst = Math.max(worst, d);
  }
  for (let i = 0; i < a.length; i += 4) if (a[i]! + a[i + 1]! + a[i + 2]! > 0) glass++;
  console.log(
    `sRGB canvas against the frame target, ${size}²: ${differing} of ${a.length} channels differ (at most ${worst}/255); ${glass} pixels lit; draws ${report.canvas.drawCalls} against ${report.frameTarget.drawCalls}`,
  );
  console.log(report.canvas.explain.split('\n').find((l) => l.startsWith('frame:')));
  assert.match(report.canvas.explain, /draws into the canvas with an sRGB-encoded drawing buffer/);
  assert.match(report.frameTarget.explain, /draws into an sRGB frame target/);
  assert.ok(glass > size * size * 0.1, `the glass covers the view (${glass} pixels lit)`);
  assert.equal(report.canvas.drawCalls, report.frameTarget.drawCalls - 1, 'no copy to the canvas');
  assert.equal(differing, 0, 'the same bytes as through the frame target');
  assert.deepEqual(errors, []);
  await page.close();
});
