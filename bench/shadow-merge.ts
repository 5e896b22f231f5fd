/**
 * The gain of merging shadow-map lookups into the main pass (§6.5), on headless-gl:
 * the directional shadow scene with a 2048² 9-tap map, once with the lookup in the
 * main pass (the default) and once with the light taken out of the main pass and
 * added in a light pass of its own, timed interleaved in one run; static frames (map
 * reused) and dynamic ones (a caster moves). Run: `xvfb-run -a node --import tsx
 * bench/shadow-merge.ts` (the full shadow bench has the same row as
 * "separate light pass").
 */
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { summarize, timeInterleaved } from './frame-timer.js';
import { effectgraphShadowFrame } from './shadow-frame.js';
import { shadowBenchScene } from './shadow-scenes.js';

const device = createHeadlessDevice(512, 512);
const spec = shadowBenchScene('directional');
const settings = { mapSize: 2048, filterTaps: 9 as const };
for (const motion of ['static', 'dynamic'] as const) {
  const merged = effectgraphShadowFrame(
    device,
    spec,
    { scene: 'directional', technique: 'shadow-map', settings },
    motion,
  );
  const separate = effectgraphShadowFrame(
    device,
    spec,
    { scene: 'directional', technique: 'shadow-map', settings, renderer: { mergeShadowLookups: false } },
    motion,
  );
  const times = timeInterleaved(
    { merged: merged.frame, separate: separate.frame },
    { warmup: 3, rounds: 5, framesPerRound: 6 },
  );
  const m = summarize(times.merged),
    s = summarize(times.separate);
  const fm = merged.figures(),
    fs = separate.figures();
  console.log(
    `${motion}: merged ${m.median.toFixed(1)} ms (${fm.passes} passes, ${fm.drawCalls} draws), separate light pass ${s.median.toFixed(1)} ms (${fs.passes} passes, ${fs.drawCalls} draws): separate/merged ${(s.median / m.median).toFixed(2)}x over ${m.frames} frames each`,
  );
  merged.dispose();
  separate.dispose();
}
device.dispose();
