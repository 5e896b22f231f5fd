/**
 * OpenCSG's exact scenes in Chromium (WebGL2 on SwiftShader) against the ray-traced
 * CSG depth: every scene × outside camera × setting of test/opencsg-exact-matrix.ts
 * (the Cuberack's fast settings at 128²), at 256² instead of OpenCSG's 512² (at 512²
 * the 254 frames, three images each sent to Node and compared, took ~25 min at load
 * 30; headless-gl checks the matrix at 512²), rendered through
 * test/csg-browser-page.ts one frame per animation frame. Settings that may use
 * occlusion queries (asked for, or `auto`, which uses frame-lagged ones by default
 * here) render three still frames: the first has no answers, later ones may reuse an
 * identical earlier frame's. Every frame must be within 0.1 % of the reference outside
 * the 1-pixel band, and no frame may count depth complexity by a stencil that
 * saturated at 255 (it would run 255 rounds or be wrong). test/csg-exact-scenes.test.ts
 * checks the same matrix on headless-gl.
 */
import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import type { BrowserCase, BrowserResult } from './csg-browser-page.js';
import { reference } from './csg-check.js';
import { assertCheck, compare, compareIds, describeCheck, unshadedPixels } from './csg-reference.js';
import { type BundledPage, openBundledPage } from './helpers/bundled-page.js';
import { patient } from './helpers/patience.js';
import { exactCases } from './opencsg-exact-matrix.js';
import { toDataScene } from './opencsg-scene-data.js';

let chromium: RunningChromium;
let bundled: BundledPage;

before(async () => {
  chromium = await launchChromium({ protocolTimeout: patient(600_000) });
  bundled = await openBundledPage(chromium, 'csg-browser-page.ts', 'csg-exact-browser-page', 'csgReference');
});

after(async () => {
  await chromium?.close();
  await bundled?.close();
});

describe("OpenCSG's exact scenes in Chromium × every setting against the ray-traced reference (≤ 0.1 % outside the band)", () => {
  for (const c of exactCases()) {
    const data = toDataScene(`${c.scene} ${c.camera}`, c.products, c.view, false);
    const size = Math.min(c.size, 256);
    for (const s of c.settings) {
      const mayQuery = s.options.algorithm === 'auto' || s.options.depthComplexity === 'occlusion-query';
      const frames = mayQuery ? 3 : 1;
      test(`${c.scene} ${c.camera} ${s.label}, ${size}²${frames > 1 ? `, ${frames} still frames` : ''}: no frame counted by a saturated stencil, every frame right`, {
        timeout: patient(600_000),
      }, async () => {
        const request: BrowserCase = { scene: data, options: s.options, size, frames };
        const result = JSON.parse(
          await bundled.page.evaluate(async (bc) => JSON.stringify(await window.csgReference.render(bc)), request),
        ) as BrowserResult;
        assert.equal(result.error, 0, 'no GL error');
        const ref = reference(c.products, c.view, size);
        result.frames.forEach((frame, f) => {
          const depthImage = new Uint8Array(Buffer.from(frame.depth, 'base64'));
          const shadedImage = new Uint8Array(Buffer.from(frame.shaded, 'base64'));
          const figures = {
            reports: frame.reports,
            depth: compare(depthImage, ref),
            shaded: compare(shadedImage, ref),
            ids: compareIds(new Uint8Array(Buffer.from(frame.ids, 'base64')), ref),
            unshaded: unshadedPixels(shadedImage, depthImage, ref),
            ms: frame.ms,
            ref,
          };
          console.log(describeCheck(`chromium ${c.scene} ${c.camera} ${s.label} frame ${f}`, figures));
          for (const r of frame.reports)
            assert.ok(
              !(r.depthComplexity === 'stencil' && r.measuredDepthComplexity === 255),
              `frame ${f} counted depth complexity by a stencil that saturated at 255: ${r.reason}`,
            );
          assertCheck(figures, {
            maxMismatch: 0.001,
            minCoverage: 0.01,
            // SwiftShader snaps vertices to a coarser subpixel grid than llvmpipe (test/csg-browser.test.ts).
            depthOk: (m) =>
              m.maxSlopeError < 0.125
                ? null
                : `max depth error ${m.maxDepthError} is ${m.maxSlopeError.toFixed(3)} px of the local depth slope`,
          });
        });
        assert.deepEqual(bundled.problems, []);
      });
    }
  }
});
