/**
 * Smoke test of the combo benchmark (bench/combo-bench.ts) in Chromium: its page
 * times two frames of every effect subset with effectgraph and with the three.js
 * twin, and frame 0 of both shows the same scene — a reflection in the wall mirror
 * and the highlight's outline, which neither draws without its effect. No timing is
 * judged here: the ratio belongs to the bench's output.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { openComboPage, type ComboPage } from '../bench/combo-bench.js';
import { differingShare, mirrorPixels, outlinePixelCount } from '../bench/combo-check.js';
import { comboBenchScene, comboRenderers, comboSubsets } from '../bench/combo-scenes.js';
import { measureDifference, outputDir, writePng } from './helpers/image-compare.js';

const size = 256;
let page: ComboPage;
before(async () => {
  page = await openComboPage();
});
after(async () => {
  await page?.close();
});

test('the combo bench times two frames of every subset with effectgraph and three.js (and OutlinePass where it highlights)', {
  timeout: patient(240_000),
}, async () => {
  const runs = await page.time({
    width: size,
    height: size,
    warmup: 0,
    rounds: 2,
    framesPerRound: 1,
    subsets: comboSubsets.map((s) => s.name),
  });
  assert.deepEqual(
    runs.map((r) => `${r.subset} ${r.renderer}`),
    comboSubsets.flatMap((s) => comboRenderers(s.name).map((r) => `${s.name} ${r}`)),
  );
  for (const r of runs) {
    assert.equal(r.samples.length, 2, `${r.subset} ${r.renderer}: two timed frames`);
    assert.ok(
      r.samples.every((s) => Number.isFinite(s) && s > 0),
      `${r.subset} ${r.renderer}: frame times are positive`,
    );
    console.log(
      `${r.subset} ${r.renderer}: ${r.figures.drawCalls} draws, ${r.figures.triangles} triangles; ${r.figures.techniques.join(', ')}`,
    );
  }
  const draws = (subset: string, renderer: string) =>
    runs.find((r) => r.subset === subset && r.renderer === renderer)!.figures.drawCalls;
  for (const renderer of ['effectgraph', 'three']) {
    // Shadow maps and the reflection are passes of their own: the full scene draws more than the plain one.
    assert.ok(
      draws('+ transparency', renderer) > draws('plain', renderer) + 50,
      `${renderer}: shadow maps and the reflection add draw calls`,
    );
  }
  // OutlinePass renders the scene again (depth, mask) and filters the frame.
  assert.ok(
    draws('+ transparency', 'three-outlinepass') > draws('+ transparency', 'three') + 20,
    'OutlinePass adds its own passes',
  );
  const full = runs.find((r) => r.subset === '+ transparency' && r.renderer === 'effectgraph')!.figures.techniques;
  for (const t of ['ShadowMapTechnique', 'StencilMirrorTechnique', 'SilhouetteTechnique', 'TransparencyTechnique'])
    assert.ok(full.includes(t), `effectgraph draws the full scene with ${t}`);
});

test('both renderers draw the reflection in the mirror and the outline of the highlighted ball', {
  timeout: patient(240_000),
}, async () => {
  const spec = comboBenchScene();
  const mirror = mirrorPixels(spec, size, size);
  assert.ok(mirror.length > 2000, `the mirror covers ${mirror.length} px of frame 0`);
  const frames = Object.fromEntries(
    await Promise.all(
      ['shadows', '+ mirror', '+ highlight'].map(async (s) => [s, await page.images(s, size, size)] as const),
    ),
  );
  for (const renderer of ['effectgraph', 'three'] as const) {
    const wall = frames.shadows![renderer],
      mirrored = frames['+ mirror']![renderer],
      highlighted = frames['+ highlight']![renderer];
    writePng(join(outputDir, `combo-bench-${renderer}.png`), { width: size, height: size, data: highlighted });
    const covered = differingShare(highlighted, mirror, spec.base.background);
    const reflected = differingShare(mirrored, mirror, wall);
    const outlined = outlinePixelCount(highlighted),
      without = outlinePixelCount(mirrored);
    console.log(
      `${renderer}: mirror area ${(covered * 100).toFixed(1)} % not background, ${(reflected * 100).toFixed(1)} % changed by the reflection; ` +
        `outline-coloured pixels ${outlined} with the highlight, ${without} without`,
    );
    // Above the reflected floor and grid a mirror shows the background; three.js's Reflector nothing else there.
    assert.ok(covered > 0.4, `${renderer}: the reflected floor and grid fill the mirror's lower part`);
    assert.ok(reflected > 0.3, `${renderer}: the mirror shows a reflection, not the plain wall`);
    assert.ok(outlined > 200, `${renderer}: the highlighted ball is outlined`);
    assert.ok(without < 5, `${renderer}: nothing but the outline has its colour`);
  }
  const d = measureDifference(
    { width: size, height: size, data: frames['+ highlight']!.effectgraph },
    { width: size, height: size, data: frames['+ highlight']!.three },
  );
  console.log(
    `frame 0 effectgraph vs three.js: RMSE ${d.rmse.toFixed(1)}/255 (same scene; shading, shadow filters and the mirror's own surface differ)`,
  );
});
