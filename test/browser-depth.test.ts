/**
 * Depth precision in Chromium (WebGL2 on SwiftShader), where EXT_clip_control exists
 * and the renderer uses reversed-Z with a zero-to-one clip range and a float depth
 * buffer: the z-fighting table of test/extreme-cases.test.ts measured in the browser,
 * for every convention the browser supports. Needs Chromium (scripts/chromium.mjs).
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { useGallerySession } from './helpers/gallery-session.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');

const session = useGallerySession();

test('in Chromium the renderer uses reversed-Z with clip control, and no surface z-fights from far/near 1e3 to 1e9', {
  timeout: patient(60_000),
}, async () => {
  const page = await session.chromium.browser.newPage();
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
  // Loading the harness bundle in SwiftShader can take long while other browser tests share the cores.
  await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
  const report = await page.evaluate(() => window.depthPrecisionTable(128, 128));
  console.log(report.explain);
  console.log(
    `far/near ratio:${report.ratios.map((r) => r.toExponential(0).padStart(9)).join('')}   (Chromium, wrong-surface pixels, 128²)`,
  );
  for (const row of report.rows) {
    console.log(
      `sep ${row.separation} ${row.convention.padEnd(24)}${row.fractions.map((f) => `${(f * 100).toFixed(2)}%`.padStart(9)).join('')}`,
    );
    for (const c of row.covered) assert.ok(c > 1000, `${row.convention}: the planes cover ${c} pixels`);
  }
  assert.equal(report.chosen, 'reversed-z');
  for (const row of report.rows.filter((r) => r.convention === 'reversed-z')) {
    assert.deepEqual(
      row.fractions,
      row.fractions.map(() => 0),
      `reversed-z at separation ${row.separation}: no wrong pixels at any ratio`,
    );
  }
  const conventional = report.rows.find((r) => r.convention === 'conventional' && r.separation === 0.05)!;
  assert.ok(
    conventional.fractions[report.ratios.indexOf(1e6)]! > 0.1,
    'the measurement can fail: 24-bit conventional depth z-fights at 1e6',
  );
  assert.deepEqual(errors, []);
  await page.close();
});

test('frame time per depth convention in Chromium (printed, not judged: timing belongs in bench/)', {
  timeout: patient(90_000),
}, async () => {
  const page = await session.chromium.browser.newPage();
  await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
  // Loading the harness bundle in SwiftShader can take long while other browser tests share the cores.
  await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
  const scene = JSON.parse(readFileSync(join(root, 'demos', 'scenes', 'basic.json'), 'utf8')) as unknown;
  const times = await page.evaluate((json) => window.frameTimeByConvention(json, 512, 512, 9), scene);
  const base = times.conventional!;
  console.log(
    `demos/scenes/basic.json at 512², median of 9 frames: ${Object.entries(times)
      .map(([name, ms]) => `${name} ${ms.toFixed(1)} ms (×${(ms / base).toFixed(2)})`)
      .join(', ')}`,
  );
  for (const ms of Object.values(times)) assert.ok(ms > 0 && Number.isFinite(ms));
  await page.close();
});
