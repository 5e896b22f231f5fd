/**
 * The README's browser quick start, followed literally: its index.html and main.js
 * blocks are written to an empty folder where 'effectgraph' is installed (a link to
 * this package, so its exports resolve to the built dist), bundled by the README's own
 * esbuild command, served, and opened in Chromium at devicePixelRatio 2 and 1.5. The
 * canvas's drawing buffer must equal its CSS box × DPR, and the scene must be drawn:
 * the quick start's box stands at the camera's target, so the image centre shows it,
 * while the corners show the background.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { spawnSync } from 'node:child_process';
import { mkdirSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { PNG } from 'pngjs';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/static-server.mjs';
import { outputDir } from './helpers/image-compare.js';

const root = join(import.meta.dirname, '..');
const site = join(outputDir, 'readme-browser');

/** The code block right after the `<!-- browser-quick-start: name … -->` marker. */
function quickStartBlock(readme: string, name: string): string {
  const marker = new RegExp(
    `<!-- browser-quick-start: ${name.replace('.', '\\.')}\\b[^>]*-->\\s*\`\`\`\\w+\\n([\\s\\S]*?)\`\`\``,
  );
  const match = marker.exec(readme);
  assert.ok(match, `README.md has the quick start's ${name} block`);
  return match[1]!;
}

let server: { url: string; close(): Promise<void> };
let chromium: RunningChromium;
const readme = readFileSync(join(root, 'README.md'), 'utf8');

before(async () => {
  rmSync(site, { recursive: true, force: true });
  mkdirSync(join(site, 'node_modules'), { recursive: true });
  symlinkSync(root, join(site, 'node_modules', 'effectgraph'), 'dir');
  writeFileSync(join(site, 'index.html'), quickStartBlock(readme, 'index.html'));
  writeFileSync(join(site, 'main.js'), quickStartBlock(readme, 'main.js'));
  // The README's bundling command, as written, with the esbuild this repository installs.
  const command = quickStartBlock(readme, 'build')
    .split('\n')
    .find((line) => line.startsWith('npx esbuild '));
  assert.ok(command, 'the build block has an `npx esbuild …` line');
  const args = command.replace(/#.*$/, '').trim().split(/\s+/).slice(2);
  const bundle = spawnSync(join(root, 'node_modules', '.bin', 'esbuild'), args, { cwd: site, encoding: 'utf8' });
  assert.equal(bundle.status, 0, `\`${command}\` failed:\n${bundle.stderr}`);
  server = await startServer({ port: 0, root: site });
  chromium = await launchChromium();
});

after(async () => {
  await chromium?.close();
  await server?.close();
});

describe('the README browser quick start', () => {
  for (const dpr of [2, 1.5]) {
    test(`runs as written at devicePixelRatio ${dpr}: canvas sized to CSS × DPR, the box drawn`, async () => {
      const page = await chromium.browser.newPage();
      await page.setViewport({ width: 640, height: 400, deviceScaleFactor: dpr });
      const errors: string[] = [];
      page.on('pageerror', (error) => errors.push(`page error: ${(error as Error).message ?? String(error)}`));
      page.on('requestfailed', (request) => errors.push(`request failed: ${request.url()}`));
      await page.goto(server.url, { waitUntil: 'load' });
      // Sized when the drawing buffer matches the canvas's CSS box × DPR to the device pixel.
      await page.waitForFunction(
        () => {
          const c = document.querySelector('canvas')!;
          const r = c.getBoundingClientRect();
          return (
            Math.abs(c.width - r.width * devicePixelRatio) <= 1 &&
            Math.abs(c.height - r.height * devicePixelRatio) <= 1 &&
            c.width !== 300
          );
        },
        { timeout: patient(30_000) },
      );
      // Two animation frames later the loop has drawn at least once at that size.
      await page.evaluate(
        () => new Promise<void>((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve()))),
      );
      const size = await page.evaluate(() => {
        const c = document.querySelector('canvas')!;
        const r = c.getBoundingClientRect();
        return { buffer: [c.width, c.height], css: [r.width, r.height] };
      });
      console.log(
        `DPR ${dpr}: CSS box ${size.css.join('x')}, drawing buffer ${size.buffer.join('x')} (CSS × DPR = ${size.css.map((v) => v * dpr).join('x')})`,
      );
      assert.deepEqual(size.css, [640, 400], 'the canvas fills the window, as the CSS of the page says');
      assert.deepEqual(
        size.buffer,
        size.css.map((v) => Math.round(v * dpr)),
      );

      // The screenshot is taken in device pixels: one pixel per drawing-buffer pixel.
      const canvas = (await page.$('canvas'))!;
      const shot = PNG.sync.read(Buffer.from(await canvas.screenshot({ type: 'png' })));
      assert.deepEqual([shot.width, shot.height], size.buffer);
      writeFileSync(join(outputDir, `readme-browser-dpr${dpr}.png`), PNG.sync.write(shot));
      const at = (x: number, y: number) => {
        const i = (Math.floor(y) * shot.width + Math.floor(x)) * 4;
        return [shot.data[i]!, shot.data[i + 1]!, shot.data[i + 2]!];
      };
      const background = [0.1, 0.1, 0.12].map((c) => Math.round(c * 255));
      const distance = (a: number[], b: number[]) => Math.max(...a.map((v, i) => Math.abs(v - b[i]!)));
      const corners = [at(2, 2), at(shot.width - 3, 2), at(2, shot.height - 3), at(shot.width - 3, shot.height - 3)];
      const centre = at(shot.width / 2, shot.height / 2);
      let covered = 0;
      for (let i = 0; i < shot.data.length; i += 4) {
        if (distance([shot.data[i]!, shot.data[i + 1]!, shot.data[i + 2]!], background) > 6) covered++;
      }
      const coverage = covered / (shot.width * shot.height);
      console.log(
        `DPR ${dpr}: centre ${centre}, corners ${corners.map((c) => `(${c})`).join(' ')}, background (${background}), ${(coverage * 100).toFixed(1)}% of pixels not background`,
      );
      for (const corner of corners) assert.ok(distance(corner, background) <= 2, `a corner shows the background`);
      assert.ok(distance(centre, background) > 40, 'the box is drawn where it stands, at the image centre');
      assert.ok(coverage > 0.05 && coverage < 0.6, `the box covers part of the view (${(coverage * 100).toFixed(1)}%)`);
      assert.deepEqual(errors, []);
      await page.close();
    });
  }
});
