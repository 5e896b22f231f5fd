/**
 * The gallery index's thumbnails are the pages' own first frames: every page linked
 * from demos/index.html is opened in Chromium, its canvas is photographed after its
 * first frames (the page's panels hidden), cropped to 3:2 and box-filtered to 240×160, and compared with
 * demos/thumbnails/<page>.png. A page whose picture changed (or broke) fails until its
 * thumbnail is made again with `npm run test:update-golden`, which writes them.
 *
 * Tolerance: a mean absolute error of 6/255 over the RGB channels of the small image
 * (two runs measured 0–1.1/255).
 * Pages that animate are held at a fixed time (their "animate" box off and their
 * `seconds` hook at 0; the animation page at t = 1 s), so what is left is rasterisation
 * noise. The closest two pages' pictures differ by 8.7/255 (silhouette, transparency)
 * and a black canvas by 35/255 or more; an effect missing from a page may differ by
 * less than the tolerance, which the pages' own tests check.
 */
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { PNG } from 'pngjs';
import { useGallerySession } from './helpers/gallery-session.js';
import { flipRows, type Image, readPng, updatingGoldens, writePng } from './helpers/image-compare.js';
import { patient } from './helpers/patience.js';

const root = join(import.meta.dirname, '..');
const index = readFileSync(join(root, 'demos', 'index.html'), 'utf8');
const pages = [...index.matchAll(/<li><a href="([a-z-]+)\/">/g)].map((m) => m[1]!);
const session = useGallerySession();

const WIDTH = 240;
const HEIGHT = 160;
const MAX_MEAN_ERROR = 6;

/** Crops `png` (rows top to bottom) to 3:2 about its centre and box-filters it to WIDTH × HEIGHT, rows bottom to top. */
function thumbnail(png: PNG): Image {
  const crop =
    png.width * HEIGHT > png.height * WIDTH
      ? { w: Math.round((png.height * WIDTH) / HEIGHT), h: png.height }
      : { w: png.width, h: Math.round((png.width * HEIGHT) / WIDTH) };
  const x0 = Math.floor((png.width - crop.w) / 2);
  const y0 = Math.floor((png.height - crop.h) / 2);
  const out = new Uint8Array(WIDTH * HEIGHT * 4);
  for (let ty = 0; ty < HEIGHT; ty++) {
    const ya = y0 + Math.floor((ty * crop.h) / HEIGHT);
    const yb = Math.max(ya + 1, y0 + Math.floor(((ty + 1) * crop.h) / HEIGHT));
    for (let tx = 0; tx < WIDTH; tx++) {
      const xa = x0 + Math.floor((tx * crop.w) / WIDTH);
      const xb = Math.max(xa + 1, x0 + Math.floor(((tx + 1) * crop.w) / WIDTH));
      const sum = [0, 0, 0];
      for (let y = ya; y < yb; y++) {
        for (let x = xa; x < xb; x++) {
          const i = (y * png.width + x) * 4;
          sum[0]! += png.data[i]!;
          sum[1]! += png.data[i + 1]!;
          sum[2]! += png.data[i + 2]!;
        }
      }
      const n = (yb - ya) * (xb - xa);
      const o = (ty * WIDTH + tx) * 4;
      out[o] = Math.round(sum[0]! / n);
      out[o + 1] = Math.round(sum[1]! / n);
      out[o + 2] = Math.round(sum[2]! / n);
      out[o + 3] = 255;
    }
  }
  return { width: WIDTH, height: HEIGHT, data: flipRows(out, WIDTH, HEIGHT) };
}

/** Mean absolute RGB difference, 0..255. */
function meanError(a: Image, b: Image): number {
  let sum = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    sum +=
      Math.abs(a.data[i]! - b.data[i]!) +
      Math.abs(a.data[i + 1]! - b.data[i + 1]!) +
      Math.abs(a.data[i + 2]! - b.data[i + 2]!);
  }
  return sum / ((a.data.length / 4) * 3);
}

/** The spread of the luminance over the image, 0..255: a blank canvas has about 0. */
function spread(image: Image): number {
  let min = 255;
  let max = 0;
  for (let i = 0; i < image.data.length; i += 4) {
    const l = (image.data[i]! + image.data[i + 1]! + image.data[i + 2]!) / 3;
    min = Math.min(min, l);
    max = Math.max(max, l);
  }
  return max - min;
}

describe('the gallery index shows each page by its own first frame', () => {
  test('every page on the index has a thumbnail image on it', () => {
    assert.ok(pages.length >= 14, `pages on the index: ${pages.join(', ')}`);
    for (const name of pages) {
      assert.ok(
        index.includes(`<img class="thumbnail" src="thumbnails/${name}.png"`),
        `${name}: thumbnail on the index`,
      );
    }
  });

  for (const name of pages) {
    test(`${name}: the thumbnail matches the page`, { timeout: patient(300_000) }, async () => {
      const page = await session.chromium.browser.newPage();
      try {
        await page.setViewport({ width: 720, height: 480 });
        const errors: string[] = [];
        page.on('pageerror', (e) => errors.push((e as Error).message ?? String(e)));
        // The animation page holds its clips at t = 1 s so that its picture does not depend on load.
        const query = name === 'animation' ? '?t=1' : '';
        await page.goto(new URL(`/${name}/${query}`, session.server.url).href, { waitUntil: 'load' });
        // Pages that animate by the clock are stopped at time 0: "animate" off, the page's `seconds` hook set.
        await page.evaluate(`(() => {
          const animate = document.querySelector('input[name="animate"]');
          if (animate && animate.checked) animate.click();
          for (const key of Object.keys(window)) {
            const hooks = window[key];
            if (/^effectgraph\\w*Demo$/.test(key) && hooks && 'seconds' in hooks) hooks.seconds = 0;
          }
        })()`);
        await page.evaluate(
          'new Promise((done) => { let left = 8; const step = () => (--left <= 0 ? done() : requestAnimationFrame(step)); requestAnimationFrame(step); })',
        );
        // The picture without the page's panels and its frame meter, whose text changes every frame.
        await page.addStyleTag({
          content: '* { visibility: hidden !important; } canvas { visibility: visible !important; }',
        });
        const canvas = await page.$('canvas');
        assert.ok(canvas, `${name}: a canvas`);
        const shot = PNG.sync.read(Buffer.from(await canvas.screenshot({ type: 'png' })));
        const image = thumbnail(shot);
        assert.deepEqual(errors, [], `${name}: page errors`);
        assert.ok(
          spread(image) > 40,
          `${name}: the canvas shows a picture (luminance spread ${spread(image).toFixed(0)})`,
        );
        const path = join(root, 'demos', 'thumbnails', `${name}.png`);
        if (updatingGoldens()) {
          writePng(path, image);
          console.log(`${name}: thumbnail written to demos/thumbnails/${name}.png`);
          return;
        }
        assert.ok(
          existsSync(path),
          `demos/thumbnails/${name}.png is missing; make it with \`npm run test:update-golden\``,
        );
        const error = meanError(image, readPng(path));
        console.log(`${name}: thumbnail mean error ${error.toFixed(2)}/255 (tolerance ${MAX_MEAN_ERROR})`);
        if (error > MAX_MEAN_ERROR) writePng(join(root, 'test', 'output', `thumbnail-${name}-actual.png`), image);
        assert.ok(
          error <= MAX_MEAN_ERROR,
          `${name}: the page no longer looks like its thumbnail (${error.toFixed(2)}/255)`,
        );
      } finally {
        await page.close();
      }
    });
  }
});
