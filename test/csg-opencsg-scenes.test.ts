/**
 * Issue 8's done-when on headless-gl: every OpenCSG example scene (two spheres ∩ −
 * ellipsoid, the widget, Grid2D, Grid3D, Cuberack, the three-product pipe, the
 * concave torus product, the near-plane cut) × every algorithm, variant and
 * depth-complexity setting that can render it matches the ray-traced CSG depth:
 * coverage mismatch ≤ 0.5 % outside the 1-pixel band, max depth error printed (and
 * < 1e-4). test/csg-browser.test.ts runs the same matrix in Chromium.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { checkCSG } from './csg-check.js';
import {
  csgSettings,
  groovesScene,
  matrixSize,
  opencsgCases,
  settingApplies,
  stackedHolesScene,
  views,
  type OpenCSGCaseName,
} from './csg-fixtures.js';

describe("OpenCSG's example scenes × every setting against the ray-traced reference", () => {
  for (const name of Object.keys(opencsgCases) as OpenCSGCaseName[]) {
    const c = opencsgCases[name];
    const settings = csgSettings.filter((s) => settingApplies(c, s));
    test(`${name}: ${settings.map((s) => s.label).join(', ')}`, () => {
      const products = c.products(),
        cam = c.camera();
      for (const s of settings) {
        const { reports } = checkCSG(`${name} ${s.label}`, products, cam, s.options, {
          size: matrixSize(name),
          minCoverage: 0.1,
        });
        if (s.options.algorithm !== 'auto') assert.equal(reports[0]!.algorithm, s.options.algorithm);
        if (s.options.goldfeatherVariant) assert.equal(reports[0]!.variant, s.options.goldfeatherVariant);
      }
    });
  }
});

describe("the scaling benchmark's scenes render correctly (bench/csg-bench.ts times them without a reference)", () => {
  const front = views.front();
  const some = csgSettings.filter((s) => s.options.depthComplexity !== 'occlusion-query');
  test('slab − 32 spheres in 4-deep chains', () => {
    const products = [stackedHolesScene(32, 4)];
    for (const s of some) checkCSG(`chains 32×4 ${s.label}`, products, front, s.options);
  });
  test('slab − 32 diagonal rods with overlapping screen boxes', () => {
    const products = [groovesScene(32)];
    for (const s of some) checkCSG(`grooves 32 ${s.label}`, products, front, s.options);
  });
});
