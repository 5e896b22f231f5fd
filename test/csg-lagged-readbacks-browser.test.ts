/**
 * Frame-lagged ID-texture readbacks in Chromium (src/csg/lagged-readbacks.ts): where a
 * readback would stall the pipeline, a call on input identical to an earlier call's —
 * geometry keys included — reuses that call's copies of the ID texture. Through
 * test/csg-lagged-readbacks-page.ts, a bare context per run whose pixel-pack buffers
 * are counted: a primitive given other triangles inside the same bounds is never drawn
 * with the old boxes, a moving view leaves no copies behind, and the still frames that
 * reuse copies are the frames rendered without them, byte for byte.
 */
import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import { cubeMesh, opencsgCases, turned, type OpenCSGCaseName } from './csg-fixtures.js';
import type { LaggedCase, LaggedFrame } from './csg-lagged-readbacks-page.js';
import { compare, unionReference } from './csg-reference.js';
import { type BundledPage, openBundledPage } from './helpers/bundled-page.js';
import { differingPixels } from './helpers/image-compare.js';

let chromium: RunningChromium;
let bundled: BundledPage;

before(async () => {
  chromium = await launchChromium();
  bundled = await openBundledPage(chromium, 'csg-lagged-readbacks-page.ts', 'csg-lagged-readbacks-page', 'csgLagged');
});

after(async () => {
  await chromium?.close();
  await bundled?.close();
});

async function render(c: LaggedCase): Promise<LaggedFrame[]> {
  const result = JSON.parse(
    await bundled.page.evaluate(async (lc) => JSON.stringify(await window.csgLagged.render(lc)), c),
  ) as { frames: LaggedFrame[]; error: number };
  assert.equal(result.error, 0, 'no GL error');
  assert.deepEqual(bundled.problems, []);
  return result.frames;
}

const bytes = (base64: string) => new Uint8Array(Buffer.from(base64, 'base64'));

/** Pixels whose RGBA differs between two images. */
function differing(a: string, b: string): number {
  return differingPixels(bytes(a), bytes(b), { alpha: true });
}

const settings = {
  SCS: { algorithm: 'scs' },
  'SCS+OQ': { algorithm: 'scs', depthComplexity: 'occlusion-query' },
  'GF layered': { algorithm: 'goldfeather', goldfeatherVariant: 'layered' },
  'GF layered+OQ': { algorithm: 'goldfeather', goldfeatherVariant: 'layered', depthComplexity: 'occlusion-query' },
  auto: { algorithm: 'auto' },
} as const;
type SettingLabel = keyof typeof settings;

const reuses = (r: LaggedFrame['reports'][number]) => r.transferBoxes === 'earlier-frame';

describe('frame-lagged ID readbacks in Chromium', () => {
  // The review's case: a primitive's mesh swapped for a cube of its bounds, the view still; frames 1–4 after it.
  const swaps: { scene: OpenCSGCaseName; setting: SettingLabel; primitive: number; what: string }[] = [
    { scene: 'basic', setting: 'SCS', primitive: 0, what: 'intersected sphere A' },
    { scene: 'widget', setting: 'SCS+OQ', primitive: 0, what: 'intersected sphere' },
    { scene: 'concave', setting: 'GF layered+OQ', primitive: 2, what: 'subtracted sphere' },
    { scene: 'concave', setting: 'GF layered', primitive: 2, what: 'subtracted sphere' },
  ];
  for (const s of swaps) {
    test(`${s.scene}, ${s.setting}: the ${s.what} swapped for a cube of its bounds under a still view is drawn as a cube from the first frame on (as a fresh context draws it, and as the ray tracer sees it)`, async () => {
      const size = 128;
      const before = 4;
      const frames = await render({
        scene: s.scene,
        options: settings[s.setting],
        size,
        angles: Array(before + 4).fill(0),
        swap: { frame: before, product: 0, primitive: s.primitive },
      });
      const [fresh] = await render({
        scene: s.scene,
        options: settings[s.setting],
        size,
        angles: [0],
        swap: { frame: 0, product: 0, primitive: s.primitive },
      });
      const named = opencsgCases[s.scene];
      const cube = cubeMesh();
      const swapped = named
        .products()
        .map((product, p) => product.map((q, i) => (p === 0 && i === s.primitive ? { ...q, mesh: cube } : q)));
      const ref = unionReference(swapped, turned(named.camera(), 0), size, size);
      assert.ok(
        frames.slice(0, before).some((f) => f.reports.some(reuses)),
        `the still frames before the swap reuse readbacks: ${frames.map((f) => f.reports.map((r) => r.transferBoxes).join(',')).join(' | ')}`,
      );
      frames.slice(before).forEach((frame, n) => {
        const wrong = differing(frame.depth, fresh!.depth);
        const traced = compare(bytes(frame.depth), ref);
        console.log(
          `chromium ${s.scene} ${s.setting}, frame ${n + 1} after the swap: ${wrong} px differ from a fresh context's frame; ${traced.mismatchPixels} px differ from the ray tracer outside the 1-px band (the fresh frame ${compare(bytes(fresh!.depth), ref).mismatchPixels}); transfer boxes ${frame.reports.map((r) => r.transferBoxes).join(',')}`,
        );
        assert.equal(wrong, 0, `frame ${n + 1} after the swap`);
        assert.equal(traced.mismatchPixels, 0, `frame ${n + 1} after the swap against the ray tracer`);
      });
      assert.ok(
        frames[frames.length - 1]!.reports.every(reuses),
        'the last frames reuse readbacks of the new geometry',
      );
    });
  }

  // A view turning every frame never repeats its input: no copy is made, none is left behind.
  const moving: { scene: OpenCSGCaseName; setting: SettingLabel }[] = [
    { scene: 'concave', setting: 'GF layered+OQ' },
    { scene: 'widget', setting: 'SCS+OQ' },
    { scene: 'pipe', setting: 'SCS' },
  ];
  for (const m of moving) {
    test(`${m.scene}, ${m.setting}, 256²: a view turning for 40 frames makes and leaves no pixel-pack buffer, nor does a turn after 4 still frames`, async () => {
      const turning = (from: number, n: number) => Array.from({ length: n }, (_, i) => (from + i) * 0.02);
      const angles = [...turning(0, 40), 0.8, 0.8, 0.8, 0.8, ...turning(41, 3)];
      const frames = await render({ scene: m.scene, options: settings[m.setting], size: 256, angles });
      const created = frames.map((f) => f.createdPackBuffers);
      const live = frames.map((f) => f.livePackBuffers);
      console.log(
        `chromium ${m.scene} ${m.setting}: pixel-pack buffers made in each frame ${created.join(' ')}; alive after each frame ${live.join(' ')}`,
      );
      assert.ok(
        created.slice(0, 40).every((n) => n === 0),
        'no copies while the view turns',
      );
      assert.ok(
        live.slice(0, 40).every((n) => n === 0),
        'none alive while the view turns',
      );
      assert.equal(created[40], 0, 'no copy of a view seen once');
      assert.ok(created[41]! > 0, 'the repeated still view is copied');
      assert.equal(created[42]! + created[43]!, 0, 'one set of copies per call, not one per frame');
      assert.ok(frames[43]!.reports.every(reuses), 'the last still frame reuses the copies');
      assert.equal(live[44], 0, 'none alive once the view turns again');
      assert.equal(live[46], 0, 'none alive at the end');
    });
  }

  // Still frames that reuse copies against the same frames of primitives without geometry keys (no readbacks).
  const steady: { scene: OpenCSGCaseName; setting: SettingLabel }[] = [
    { scene: 'basic', setting: 'SCS' },
    { scene: 'basic', setting: 'SCS+OQ' },
    { scene: 'widget', setting: 'SCS+OQ' },
    { scene: 'widget', setting: 'auto' },
    { scene: 'pipe', setting: 'SCS' },
    { scene: 'grid2d', setting: 'SCS+OQ' },
    { scene: 'concave', setting: 'GF layered+OQ' },
    { scene: 'concave', setting: 'GF layered' },
    { scene: 'concave', setting: 'auto' },
  ];
  for (const s of steady) {
    test(`${s.scene}, ${s.setting}: still frames reusing readbacks match the frames without them byte for byte`, async () => {
      const angles = Array(5).fill(0.3);
      const keyed = await render({ scene: s.scene, options: settings[s.setting], size: 160, angles });
      const keyless = await render({ scene: s.scene, options: settings[s.setting], size: 160, angles, keyless: true });
      const boxes = (frames: LaggedFrame[]) =>
        frames.map((f) => f.reports.map((r) => r.transferBoxes ?? '-').join(',')).join(' | ');
      console.log(
        `chromium ${s.scene} ${s.setting}: transfer boxes ${boxes(keyed)}; without geometry keys ${boxes(keyless)}; draws ${keyed.map((f) => f.reports.reduce((n, r) => n + r.draws, 0)).join(' ')} against ${keyless.map((f) => f.reports.reduce((n, r) => n + r.draws, 0)).join(' ')}`,
      );
      keyed.forEach((frame, f) => {
        assert.equal(differing(frame.depth, keyless[f]!.depth), 0, `frame ${f}: depth attachment`);
        assert.equal(differing(frame.shaded, keyless[f]!.shaded), 0, `frame ${f}: EQUAL shading`);
      });
      assert.ok(keyed[keyed.length - 1]!.reports.every(reuses), 'the last keyed frame reuses readbacks');
      assert.ok(
        keyless.every((f) => f.reports.every((r) => r.transferBoxes !== 'earlier-frame')),
        'no frame without geometry keys reuses readbacks',
      );
    });
  }
});

describe('frame-lagged ID readbacks in Chromium, under what the caller leaves set', () => {
  const boxes = (frames: LaggedFrame[]) =>
    frames
      .map((f) => `${f.reports.map((r) => r.transferBoxes ?? '-').join(',')}${f.thrown ? ' THREW' : ''}`)
      .join(' | ');

  test('basic, SCS, 96²: under PACK_ALIGNMENT 8 (an odd-width product rectangle) the still frames reusing copies match the frames without readbacks, and the alignment is given back', async () => {
    const base: LaggedCase = {
      scene: 'basic',
      options: settings.SCS,
      size: 96,
      angles: Array(5).fill(0),
      packAlignment: 8,
    };
    const keyed = await render(base);
    const keyless = await render({ ...base, keyless: true });
    const wrong = keyed.map((f, i) => differing(f.depth, keyless[i]!.depth));
    console.log(
      `chromium basic SCS PACK_ALIGNMENT 8: transfer boxes ${boxes(keyed)}; px differing from the frames without readbacks ${wrong.join(' ')}`,
    );
    assert.ok(keyed[keyed.length - 1]!.reports.every(reuses), 'the last frame reuses readbacks');
    assert.deepEqual(wrong, Array(wrong.length).fill(0), 'px differing per frame');
    assert.ok(
      keyed.every((f) => f.packAlignment === 8),
      'PACK_ALIGNMENT 8 after every frame',
    );
  });

  test('basic, SCS, 96²: polygon offset switched on under a still view is keyed: every frame matches the frames without readbacks', async () => {
    const base: LaggedCase = {
      scene: 'basic',
      options: settings.SCS,
      size: 96,
      angles: Array(7).fill(0.3),
      polygonOffset: { frame: 4, factor: 8, units: 0 },
    };
    const keyed = await render(base);
    const keyless = await render({ ...base, keyless: true });
    const wrong = keyed.map((f, i) => differing(f.depth, keyless[i]!.depth));
    console.log(
      `chromium basic SCS polygon offset from frame 4: transfer boxes ${boxes(keyed)}; px differing from the frames without readbacks ${wrong.join(' ')}`,
    );
    assert.ok(keyed[3]!.reports.every(reuses), 'frame 3 (no offset) reuses readbacks');
    assert.ok(!keyed[4]!.reports.some(reuses), 'frame 4 (offset on) reuses none');
    assert.deepEqual(wrong, Array(wrong.length).fill(0), 'px differing per frame');
  });

  test('concave, GF layered, 64²: a draw callback throwing after the call made copies leaves no pixel-pack buffer behind', async () => {
    const frames = await render({
      scene: 'concave',
      options: settings['GF layered'],
      size: 64,
      angles: Array(6).fill(0),
      throwFrom: 1,
    });
    const live = frames.map((f) => f.livePackBuffers);
    console.log(
      `chromium concave GF layered, throwing draws: ${boxes(frames)}; made ${frames.map((f) => f.createdPackBuffers).join(' ')}; alive after each frame ${live.join(' ')}`,
    );
    assert.ok(
      frames.some((f) => f.thrown && f.createdPackBuffers > 0),
      'a frame threw after making copies',
    );
    assert.deepEqual(live, Array(live.length).fill(0), 'pixel-pack buffers alive after each frame');
  });

  for (const setting of ['SCS', 'GF layered'] as const) {
    test(`pipe, ${setting}, 96²: a product rendered twice a frame before another (keys A, A, B) reuses its copies instead of copying every frame`, async () => {
      const frames = await render({
        scene: 'pipe',
        options: settings[setting],
        size: 96,
        angles: Array(6).fill(0),
        order: [0, 0, 1],
      });
      const created = frames.map((f) => f.createdPackBuffers);
      console.log(
        `chromium pipe ${setting}, products 0, 0, 1 each frame: transfer boxes ${boxes(frames)}; pixel-pack buffers made ${created.join(' ')}`,
      );
      assert.ok(
        frames.slice(-2).every((f) => f.reports.every(reuses)),
        'the last two frames reuse readbacks in every call',
      );
      assert.equal(created[4]! + created[5]!, 0, 'no copies in the last two frames');
    });
  }
});
