/**
 * OpenCSG's exact Widget (sphere ∩ cube − three cylinders, its own meshes and
 * matrices) seen through its failure-case camera, whose near plane at 4.9 cuts the
 * widget's front, at OpenCSG's 512²: every setting matches the ray-traced CSG depth
 * within 0.1 % outside the 1-pixel band. The approximated widget of the fixtures
 * (test/csg-clipping.test.ts) did not show the per-primitive Goldfeather bug this
 * scene showed: 1 356 px (2.15 %) of false near-plane cap.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { checkCSG } from './csg-check.js';
import { csgSettings } from './csg-fixtures.js';
import { loadOpenCSGScenes, widgetData } from './opencsg-scene-data.js';

const { scenes, cameras } = loadOpenCSGScenes(widgetData);

describe("OpenCSG's Widget cut by the near plane at 4.9, 512², against the ray-traced reference", () => {
  const products = scenes.get('Widget')!;
  const cam = cameras.get('outside_rot0_near4.9')!;
  for (const s of csgSettings) {
    test(`${s.label}: the cut leaves a cap at the near plane and nothing more (≤ 0.1 % outside the band)`, () => {
      const r = checkCSG(`Widget near 4.9 ${s.label}`, products, cam, s.options, { size: 512, maxMismatch: 0.001 });
      assert.ok(r.ref.caps > 5000, `the near plane cuts a sizeable cap (${r.ref.caps} px)`);
      assert.notEqual(r.reports[0]!.depthClamp, 'off', 'the cut was seen');
    });
  }
});
