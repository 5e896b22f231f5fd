/**
 * The transparency benchmark (`npm run bench -- --transparency`): error against frame
 * time for depth peeling at 1–8 layers and adaptive, beside sorted transparency, on
 * headless-gl, all timed interleaved in one run (the ratios hold on a shared machine).
 * The error is measured against the ray-traced per-pixel sort of every surface along
 * each pixel's ray (test/helpers/transparency-reference.ts), encoded as 8-bit sRGB.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { join } from 'node:path';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { linearToSrgb } from '../src/scene/color.js';
import { Renderer } from '../src/techniques/renderer.js';
import { writePng } from '../test/helpers/image-compare.js';
import { composite, traceLayers } from '../test/helpers/transparency-reference.js';
import { colorError } from '../test/reference/metrics.js';
import { summarize, timeInterleaved, type TimeSummary } from './frame-timer.js';
import { errorVsTimeSvg } from './plot.js';
import type { KnobRun } from './records.js';
import { transparencyBenchCamera, transparencyBenchScene, transparencySettingsMeasured } from './transparency-scenes.js';

/** One setting's figures. */
export interface TransparencyRun extends TimeSummary {
  readonly setting: string;
  readonly knob: string;
  /** Depth layers the frame used (adaptive: the count the occlusion queries gave). */
  readonly layersUsed?: number;
  readonly drawCalls: number;
  readonly rmse: number;
  readonly meanDeltaE: number;
  readonly mismatchFraction: number;
}

/** Runs the benchmark and writes bench/results/transparency.{json,md} and transparency-error-vs-time.svg. */
export async function writeTransparencyBench(resultsDir: string, options: { quick: boolean; log: (line: string) => void }): Promise<string[]> {
  const { log } = options;
  const size = options.quick ? 256 : 512;
  const timing = options.quick ? { warmup: 1, rounds: 2, framesPerRound: 2 } : { warmup: 2, rounds: 4, framesPerRound: 3 };
  const started = performance.now();
  const load0 = loadavg()[0]!;
  const t0 = performance.now();
  const reference = traceLayers(transparencyBenchScene({}), transparencyBenchCamera, size, size, (shape) => ({ color: shape.material!.emissive, alpha: shape.material!.alpha }));
  const complexity = reference.reduce((m, p) => Math.max(m, p.layers.length), 0);
  const referenceImage = { width: size, height: size, data: new Uint8Array(size * size * 4) };
  reference.forEach((p, i) => {
    const c = composite(p);
    for (let k = 0; k < 3; k++) referenceImage.data[i * 4 + k] = Math.round(255 * linearToSrgb(Math.min(1, c[k]!)));
    referenceImage.data[i * 4 + 3] = 255;
  });
  const referenceSeconds = (performance.now() - t0) / 1000;
  log(`transparency: ray-traced reference ${size}×${size} in ${referenceSeconds.toFixed(1)} s, depth complexity ${complexity}`);
  mkdirSync(join(resultsDir, 'transparency-images'), { recursive: true });
  writePng(join(resultsDir, 'transparency-images', 'reference.png'), referenceImage);

  const device = createHeadlessDevice(size, size);
  const renderers = transparencySettingsMeasured.map((m) => ({ ...m, renderer: new Renderer(device), scene: transparencyBenchScene(m.settings) }));
  const pixel = new Uint8Array(4);
  try {
    const frames = Object.fromEntries(renderers.map((r) => [r.label, () => {
      r.renderer.render(r.scene, transparencyBenchCamera);
      device.gl.readPixels(0, 0, 1, 1, device.gl.RGBA, device.gl.UNSIGNED_BYTE, pixel);
    }]));
    const samples = timeInterleaved(frames, timing);
    const runs: TransparencyRun[] = renderers.map((r) => {
      r.renderer.render(r.scene, transparencyBenchCamera);
      const image = { width: size, height: size, data: device.readPixels() };
      writePng(join(resultsDir, 'transparency-images', `${r.label}.png`), image);
      const e = colorError(image, referenceImage, 0.1);
      const used = /(\d+) depth layers? used/.exec(r.renderer.explain())?.[1];
      const run: TransparencyRun = {
        setting: r.label, knob: r.knob, ...summarize(samples[r.label]!), drawCalls: r.renderer.stats.drawCalls,
        ...(used ? { layersUsed: Number(used) } : {}), rmse: e.rmse, meanDeltaE: e.meanDeltaE, mismatchFraction: e.fraction,
      };
      log(`transparency ${r.knob} ${r.label}: median ${run.median.toFixed(1)} ms, RMSE ${run.rmse.toFixed(2)}, mean ΔE ${run.meanDeltaE.toFixed(3)}, ${(100 * run.mismatchFraction).toFixed(2)} % differ${used ? `, ${used} layers used` : ''}`);
      return run;
    });
    const seconds = (performance.now() - started) / 1000;
    const machine = { cpus: availableParallelism(), cpuModel: cpus()[0]?.model ?? 'unknown', node: process.version, load: [load0, loadavg()[0]!] };
    const results = { date: new Date().toISOString(), seconds, quick: options.quick, machine, renderer: `headless-gl, ${device.capabilities.renderer}`,
      size, timing, complexity, referenceSeconds, runs };
    mkdirSync(resultsDir, { recursive: true });
    const knobs: KnobRun[] = runs.map((r) => ({
      technique: 'transparency', knob: r.knob === 'depth-peeling adaptive' ? 'depth-peeling layers' : r.knob, value: r.setting,
      setup: { antialias: false, supersample: 1 }, backend: 'node', scene: 'transparency-grid', width: size, height: size,
      frames: r.frames, median: r.median, p90: r.p90, min: r.min, rmse: r.rmse, meanDeltaE: r.meanDeltaE, mismatchFraction: r.mismatchFraction,
    }));
    const files = [
      ['transparency.json', `${JSON.stringify(results, null, 2)}\n`],
      ['transparency.md', `${markdown(results)}\n`],
      ['transparency-error-vs-time.svg', errorVsTimeSvg(knobs, `transparency, 3×3 interpenetrating clusters at ${size}×${size}: error vs frame time (headless-gl)`)],
    ] as const;
    for (const [file, text] of files) writeFileSync(join(resultsDir, file), text);
    return files.map(([f]) => join(resultsDir, f));
  } finally {
    for (const r of renderers) r.renderer.dispose();
    device.dispose();
  }
}

function markdown(r: { date: string; seconds: number; size: number; complexity: number; renderer: string; machine: { load: number[] }; runs: readonly TransparencyRun[] }): string {
  const sorted = r.runs.find((x) => x.setting === 'sorted')!;
  const lines = [
    `Transparency benchmark, ${r.date}, ${r.seconds.toFixed(0)} s, ${r.renderer}, ${r.size}×${r.size}, depth complexity ${r.complexity}, load ${r.machine.load.map((l) => l.toFixed(2)).join(' → ')}`,
    '',
    '| setting | layers used | median ms | p90 ms | min ms | median × sorted | min × sorted | draws | RMSE (0–255) | mean ΔE | pixels differ |',
    '|---|---|---|---|---|---|---|---|---|---|---|',
    ...r.runs.map((x) => `| ${x.knob === 'sorted' ? 'sorted' : `depth peeling ${x.setting}`} | ${x.layersUsed ?? '–'} | ${x.median.toFixed(1)} | ${x.p90.toFixed(1)} | ${x.min.toFixed(1)} | ${(x.median / sorted.median).toFixed(2)} | ${(x.min / sorted.min).toFixed(2)} | ${x.drawCalls} | ${x.rmse.toFixed(2)} | ${x.meanDeltaE.toFixed(3)} | ${(100 * x.mismatchFraction).toFixed(2)} % |`),
  ];
  return lines.join('\n');
}
