/**
 * renderCSG's `shade` option in Chromium (SwiftShader, a bare WebGL2 context): each frame
 * is rendered twice through test/csg-browser-page.ts, shaded by the EQUAL pass and during
 * the transfer, and the two depth-encoded images must be the same to the byte; the IDs
 * shaded during the transfer must match the ray tracer's (≤ 0.1 % outside the 1-pixel
 * band). The near-cut Widget runs under Chromium's native EXT_depth_clamp, whose cap pass
 * differs from headless-gl's emulation; settings with occlusion queries run three still
 * frames, the later ones on an earlier frame's answers and ID readbacks.
 */
import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import type { BrowserCase, BrowserResult } from './csg-browser-page.js';
import { reference } from './csg-check.js';
import { csgSettings, opencsgCases, type OpenCSGCaseName } from './csg-fixtures.js';
import { compare, compareIds } from './csg-reference.js';
import { type BundledPage, openBundledPage } from './helpers/bundled-page.js';
import { patient } from './helpers/patience.js';
import { differingPixels } from './helpers/image-compare.js';

let chromium: RunningChromium;
let bundled: BundledPage;

before(async () => {
  chromium = await launchChromium({ protocolTimeout: patient(600_000) });
  bundled = await openBundledPage(chromium, 'csg-browser-page.ts', 'csg-shade-in-transfer-page', 'csgReference');
});

after(async () => {
  await chromium?.close();
  await bundled?.close();
});

const cases: { scene: OpenCSGCaseName; settings: string[] }[] = [
  { scene: 'near cut', settings: ['SCS', 'GF', 'GF layered', 'auto'] },
  { scene: 'basic', settings: ['SCS', 'SCS+OQ'] },
  { scene: 'grid2d', settings: ['SCS+OQ', 'auto'] },
  { scene: 'concave', settings: ['GF layered+OQ', 'auto'] },
];

describe('shading during the transfer in Chromium: the EQUAL pass image, every frame', () => {
  const size = 128;
  for (const c of cases) {
    for (const label of c.settings) {
      const setting = csgSettings.find((s) => s.label === label)!;
      const mayQuery = setting.options.algorithm === 'auto' || setting.options.depthComplexity === 'occlusion-query';
      const frames = mayQuery ? 3 : 1;
      test(`${c.scene} ${label}, ${size}², ${frames} still frame(s)`, { timeout: patient(300_000) }, async () => {
        const request: BrowserCase = { scene: c.scene, options: setting.options, size, frames, alsoInTransfer: true };
        const result = JSON.parse(
          await bundled.page.evaluate(async (bc) => JSON.stringify(await window.csgReference.render(bc)), request),
        ) as BrowserResult;
        assert.equal(result.error, 0, 'no GL error');
        const named = opencsgCases[c.scene];
        const ref = reference(named.products(), named.camera(), size);
        result.frames.forEach((frame, f) => {
          const decode = (s: string) => new Uint8Array(Buffer.from(s, 'base64'));
          const fused = frame.inTransfer!;
          const shaded = differingPixels(decode(frame.shaded), decode(fused.shaded), { alpha: true });
          const ids = compareIds(decode(fused.ids), ref);
          const error = compare(decode(fused.shaded), ref);
          const r = fused.reports[0]!;
          console.log(
            `chromium ${c.scene} ${label} frame ${f}: ${shaded} px of the shaded image differ from the EQUAL pass's; mismatch ${(error.mismatch * 100).toFixed(3)} %, ID mismatch ${(ids.mismatch * 100).toFixed(3)} %; ran ${r.algorithm}${r.variant ? ` ${r.variant}` : ''}, depth clamp ${r.depthClamp}, transfer boxes ${r.transferBoxes ?? '-'}`,
          );
          if (c.scene === 'near cut') assert.notEqual(r.depthClamp, 'off');
          assert.equal(shaded, 0, `frame ${f}: shaded image differs from the EQUAL pass`);
          assert.ok(error.mismatch <= 0.001, `frame ${f}: mismatch ${error.mismatch}`);
          assert.ok(ids.mismatch <= 0.001, `frame ${f}: ID mismatch ${ids.mismatch}`);
        });
        assert.deepEqual(bundled.problems, []);
      });
    }
  }
});
