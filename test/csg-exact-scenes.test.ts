/**
 * OpenCSG's exact example scenes (its own meshes and matrices, test/opencsg-scenes/).
 * The Widget (sphere ∩ cube − three cylinders) through its failure-case camera, whose
 * near plane at 4.9 cuts the widget's front, at OpenCSG's 512²: every setting matches
 * the ray-traced CSG depth within 0.1 % outside the 1-pixel band (the approximated
 * widget of test/csg-clipping.test.ts did not show the per-primitive Goldfeather bug
 * this scene showed: 1 356 px of false near-plane cap). The real Cuberack (344
 * primitives, every footprint overlapping every other): `auto` with same-frame
 * occlusion queries runs SCS with them. And a strategy asked for but not run is named
 * in the report. And every exact scene × outside camera × setting of
 * test/opencsg-exact-matrix.ts within 0.1 % of the ray tracer (test/csg-exact-browser.test.ts
 * checks the same matrix in Chromium).
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { checkCSG, reference } from './csg-check.js';
import { csgSettings, gpuPrimitives, releasePrimitives } from './csg-fixtures.js';
import { CSGHarness } from './csg-harness.js';
import { compare } from './csg-reference.js';
import { exactCases } from './opencsg-exact-matrix.js';
import { loadOpenCSGScenes, sceneExtract } from './opencsg-scene-data.js';

const { scenes, cameras } = loadOpenCSGScenes(sceneExtract);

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

describe("auto with same-frame occlusion queries on OpenCSG's exact Cuberack (cube − 343 overlapping spheres)", () => {
  test('runs SCS with the queries, not per-primitive Goldfeather, which cannot batch there', () => {
    const r = checkCSG(
      'Cuberack auto+OQ',
      scenes.get('Cuberack')!,
      cameras.get('outside_rot0')!,
      { algorithm: 'auto', depthComplexity: 'occlusion-query' },
      { size: 128, maxMismatch: 0.001 },
    );
    const report = r.reports[0]!;
    const { goldfeather, scs } = report.estimates ?? {};
    console.log(
      `Cuberack auto+OQ: ${report.algorithm}, ${report.draws} draws, ${report.passes} subtractions in ${report.batches} batches, ${report.queries} queries; estimates ${JSON.stringify(report.estimates)}`,
    );
    // Before, auto weighed SCS at the footprints' bound (343 rounds, ≈ 235 000 draws) and ran per-primitive Goldfeather's 133 472.
    assert.equal(report.algorithm, 'scs');
    assert.equal(report.depthComplexity, 'occlusion-query');
    assert.ok(
      goldfeather !== undefined && scs !== undefined && goldfeather > 10 * scs,
      'Goldfeather is weighed unbatched',
    );
    assert.ok(report.draws < goldfeather / 10, `the queries ended the sequence early: ${report.draws} draws`);
  });
});

describe("auto with the default depth complexity on OpenCSG's exact Cuberack", () => {
  test("weighs same-frame queries itself: SCS + OQ's schedule, within 1.1× of its draws, not per-primitive Goldfeather", () => {
    const cuberack = scenes.get('Cuberack')!;
    const cam = cameras.get('outside_rot0')!;
    const best = checkCSG(
      'Cuberack SCS+OQ',
      cuberack,
      cam,
      { algorithm: 'scs', depthComplexity: 'occlusion-query' },
      { size: 128, maxMismatch: 0.001 },
    ).reports[0]!;
    const auto = checkCSG('Cuberack auto', cuberack, cam, { algorithm: 'auto' }, { size: 128, maxMismatch: 0.001 })
      .reports[0]!;
    console.log(
      `Cuberack default auto: ${auto.algorithm}+${auto.depthComplexity}, ${auto.draws} draws (SCS+OQ ${best.draws}), ${auto.queries} queries; ${auto.reason}`,
    );
    // Before, the default planned without queries and ran per-primitive Goldfeather: 344 batches, 133 472 draws.
    assert.equal(auto.algorithm, 'scs');
    assert.equal(auto.depthComplexity, 'occlusion-query');
    assert.equal(auto.unusedDepthComplexity, undefined, 'nothing was asked for, so nothing is unused');
    assert.ok(auto.draws <= 1.1 * best.draws, `${auto.draws} draws against SCS+OQ's ${best.draws}`);
  });
  test('an explicit none is kept: no queries', () => {
    const report = checkCSG('Widget auto+none', scenes.get('Widget')!, cameras.get('outside_rot0')!, {
      algorithm: 'auto',
      depthComplexity: 'none',
    }).reports[0]!;
    assert.equal(report.depthComplexity, 'none');
    assert.equal(report.queries, 0);
  });
});

describe("'stencil' on OpenCSG's exact Cuberack, where an 8-bit count would saturate", () => {
  const cuberack = scenes.get('Cuberack')!;
  const cam = cameras.get('outside_rot0')!;
  for (const algorithm of ['scs', 'auto'] as const) {
    test(`${algorithm} + stencil: no count (the footprints allow 343 rounds), SCS ended by a readback per round, within 2× of SCS + OQ's draws`, () => {
      const best = checkCSG(
        'Cuberack SCS+OQ',
        cuberack,
        cam,
        { algorithm: 'scs', depthComplexity: 'occlusion-query' },
        { size: 128, maxMismatch: 0.001 },
      ).reports[0]!;
      const report = checkCSG(
        `Cuberack ${algorithm}+stencil`,
        cuberack,
        cam,
        { algorithm, depthComplexity: 'stencil' },
        { size: 128, maxMismatch: 0.001 },
      ).reports[0]!;
      console.log(
        `Cuberack ${algorithm}+stencil: ${report.algorithm}, k = ${report.measuredDepthComplexity}, ${report.passes} subtractions, ${report.draws} draws (SCS+OQ ${best.passes}, ${best.draws}); ${report.reason}`,
      );
      // Before, SCS ran 255 rounds (≈ 175 000 draws, 67 s per frame at 512²) and auto per-primitive Goldfeather (133 472);
      // then it counted, found the count saturated and ended by readback.
      assert.equal(report.algorithm, 'scs');
      assert.equal(report.measuredDepthComplexity, undefined, 'no stencil count that could only saturate');
      assert.match(report.reason, /not counted by stencil: the footprints allow 343 rounds/);
      assert.ok(report.draws <= 2 * best.draws, `${report.draws} draws against SCS+OQ's ${best.draws}`);
    });
  }
});

describe("occlusion-query answers that arrive frames late (headless-gl told so) on OpenCSG's exact Cuberack", () => {
  for (const options of [
    { algorithm: 'scs', depthComplexity: 'occlusion-query' } as const,
    { algorithm: 'auto' } as const,
  ]) {
    test(`${JSON.stringify(options)}: the first frame, answers pending, plans for the footprints' bound without a stencil count (it would saturate), the second reuses the answers; both right`, () => {
      const size = 128;
      const device = createHeadlessDevice(size, size);
      // The browser's case: queries answer frames late, so the first frame has none.
      Object.defineProperty(device, 'capabilities', {
        value: { ...device.capabilities, synchronousOcclusionQueries: false },
      });
      const harness = new CSGHarness(device, size);
      const products = scenes.get('Cuberack')!;
      const cam = cameras.get('outside_rot0')!;
      const ref = reference(products, cam, size);
      const gpu = products.map((p) => gpuPrimitives(device, p, cam));
      try {
        const frames = [0, 1].map(() => harness.render(gpu, options));
        const [first, second] = frames.map((f) => f.reports[0]!);
        for (const [i, f] of frames.entries()) {
          const e = compare(f.depth, ref);
          const r = f.reports[0]!;
          console.log(
            `Cuberack ${JSON.stringify(options)}, lagged, frame ${i}: ${r.algorithm}+${r.depthComplexity} (${r.queryResults}), ${r.passes} subtractions, ${r.draws} draws; mismatch ${(e.mismatch * 100).toFixed(3)} %, depth error ${e.maxDepthError.toExponential(1)}`,
          );
          assert.ok(e.mismatch <= 0.001, `frame ${i}: ${(e.mismatch * 100).toFixed(3)} % mismatch`);
        }
        // Before, the first frame counted by stencil to 255, 344 draws more.
        assert.equal(first!.queryResults, 'pending');
        assert.equal(first!.measuredDepthComplexity, undefined);
        assert.equal(first!.depthComplexity, 'none');
        assert.equal(first!.unusedDepthComplexity, undefined, 'the queries are in flight, not unused');
        assert.match(first!.reason, /not counted by stencil: the footprints allow 343 rounds/);
        assert.ok(first!.draws < 5000, `${first!.draws} draws`);
        assert.equal(second!.queryResults, 'earlier-frame');
        assert.ok(second!.draws <= first!.draws);
      } finally {
        for (const p of gpu) releasePrimitives(device.gl, p);
        harness.dispose();
        device.dispose();
      }
    });
  }
});

describe('a depth-complexity strategy asked for but not run is reported', () => {
  const products = scenes.get('Widget')!;
  const cam = cameras.get('outside_rot0')!;
  test('per-primitive Goldfeather with occlusion queries: it has no schedule they could shorten', () => {
    const report = checkCSG('Widget GF+OQ', products, cam, {
      algorithm: 'goldfeather',
      goldfeatherVariant: 'per-primitive',
      depthComplexity: 'occlusion-query',
    }).reports[0]!;
    assert.equal(report.depthComplexity, 'none');
    assert.equal(report.unusedDepthComplexity, 'occlusion-query');
  });
  test('auto with queries where the footprints bound SCS to 3 rounds: no queries, and it says so', () => {
    const report = checkCSG('Widget auto+OQ', products, cam, { algorithm: 'auto', depthComplexity: 'occlusion-query' })
      .reports[0]!;
    console.log(`Widget auto+OQ: ${report.reason}`);
    assert.equal(report.algorithm, 'scs');
    assert.equal(report.queries, 0);
    assert.equal(report.unusedDepthComplexity, 'occlusion-query');
    assert.match(report.reason, /occlusion queries are not used/);
  });
  test('SCS with queries runs them, and says nothing is unused', () => {
    const report = checkCSG('Widget SCS+OQ', products, cam, { algorithm: 'scs', depthComplexity: 'occlusion-query' })
      .reports[0]!;
    assert.equal(report.depthComplexity, 'occlusion-query');
    assert.equal(report.unusedDepthComplexity, undefined);
    assert.ok(report.queries > 0);
  });
});

describe("OpenCSG's exact scenes × every setting against the ray-traced reference (≤ 0.1 % outside the band)", () => {
  for (const c of exactCases()) {
    test(`${c.scene} ${c.camera}, ${c.size}²: ${c.settings.map((s) => s.label).join(', ')}`, () => {
      for (const s of c.settings) {
        const { reports } = checkCSG(`${c.scene} ${c.camera} ${s.label}`, c.products, c.view, s.options, {
          size: c.size,
          maxMismatch: 0.001,
          minCoverage: 0.01,
        });
        for (const r of reports)
          assert.ok(
            !(r.depthComplexity === 'stencil' && r.measuredDepthComplexity === 255),
            `counted by a stencil that saturated at 255: ${r.reason}`,
          );
      }
    });
  }
});
