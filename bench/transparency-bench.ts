/**
 * The transparency benchmark (`npm run bench -- --transparency`): error against frame
 * time for depth peeling at 1–8 layers and adaptive, beside sorted transparency, on
 * headless-gl and in Chromium, each backend's settings timed interleaved in one run
 * (so their ratios hold on a shared machine). The error is measured against the
 * ray-traced per-pixel sort of every surface along each pixel's ray
 * (test/helpers/transparency-reference.ts), encoded as 8-bit sRGB.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { join } from 'node:path';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { linearToSrgb } from '../src/scene/color.js';
import { writePng } from '../test/helpers/image-compare.js';
import { composite, traceLayers } from '../test/helpers/transparency-reference.js';
import { colorError } from '../test/reference/metrics.js';
import { openBenchPage } from './bench-page.js';
import { summarize, type TimeSummary } from './frame-timer.js';
import { errorVsTimeSvg } from './plot.js';
import type { Backend, KnobRun } from './records.js';
import {
  threeLabel,
  timeTransparencySettings,
  type TransparencyFrames,
  type TransparencyTiming,
} from './transparency-frame.js';
import {
  transparencyBenchCamera,
  transparencyBenchScene,
  transparencySettingsMeasured,
} from './transparency-scenes.js';

/** One setting's figures on one backend. */
export interface TransparencyRun extends TimeSummary {
  readonly backend: Backend;
  readonly setting: string;
  readonly knob: string;
  /** Depth layers the last frame peeled, and (adaptive, synchronous) those that had fragments. */
  readonly layersPeeled?: number;
  readonly layersUsed?: number;
  readonly drawCalls: number;
  readonly rmse: number;
  readonly meanDeltaE: number;
  readonly mismatchFraction: number;
}

async function chromiumFrames(
  size: number,
  timing: TransparencyTiming,
): Promise<{ frames: TransparencyFrames; renderer: string }> {
  const { page, version, close } = await openBenchPage('transparency-page', 'transparencyBench');
  try {
    const renderer = `${await page.evaluate(() => window.transparencyBench.info())}; ${version}`;
    const r = await page.evaluate((q) => window.transparencyBench.time(q), { ...timing, width: size, height: size });
    const images = Object.fromEntries(
      Object.entries(r.images).map(([k, v]) => [k, new Uint8Array(Buffer.from(v, 'base64'))]),
    );
    return { frames: { ...r, images }, renderer };
  } finally {
    await close();
  }
}

/** Runs the benchmark and writes bench/results/transparency.{json,md} and transparency-error-vs-time.svg. */
export async function writeTransparencyBench(
  resultsDir: string,
  options: { quick: boolean; backends: readonly Backend[]; log: (line: string) => void },
): Promise<string[]> {
  const { log } = options;
  const size = options.quick ? 256 : 512;
  const timing: TransparencyTiming = options.quick
    ? { warmup: 2, rounds: 2, framesPerRound: 2 }
    : { warmup: 3, rounds: 4, framesPerRound: 3 };
  const started = performance.now();
  const load0 = loadavg()[0]!;
  const t0 = performance.now();
  const reference = traceLayers(transparencyBenchScene({}), transparencyBenchCamera, size, size, (shape) => ({
    color: shape.material!.emissive,
    alpha: shape.material!.alpha,
  }));
  const complexity = reference.reduce((m, p) => Math.max(m, p.layers.length), 0);
  const referenceImage = { width: size, height: size, data: new Uint8Array(size * size * 4) };
  reference.forEach((p, i) => {
    const c = composite(p);
    for (let k = 0; k < 3; k++) referenceImage.data[i * 4 + k] = Math.round(255 * linearToSrgb(Math.min(1, c[k]!)));
    referenceImage.data[i * 4 + 3] = 255;
  });
  const referenceSeconds = (performance.now() - t0) / 1000;
  log(
    `transparency: ray-traced reference ${size}×${size} in ${referenceSeconds.toFixed(1)} s, depth complexity ${complexity}`,
  );
  const imageDir = join(resultsDir, 'transparency-images');
  mkdirSync(imageDir, { recursive: true });
  writePng(join(imageDir, 'reference.png'), referenceImage);

  const runs: TransparencyRun[] = [];
  const renderers: Partial<Record<Backend, string>> = {};
  for (const backend of options.backends) {
    let frames: TransparencyFrames;
    if (backend === 'node') {
      const device = createHeadlessDevice(size, size);
      try {
        renderers.node = `headless-gl, ${device.capabilities.renderer}`;
        frames = await timeTransparencySettings(device, timing);
      } finally {
        device.dispose();
      }
    } else {
      const result = await chromiumFrames(size, timing);
      renderers.chromium = result.renderer;
      frames = result.frames;
    }
    // In Chromium the three.js twin of sorted transparency was timed among the settings.
    const peers = threeLabel in frames.samples ? [{ label: threeLabel, knob: threeLabel }] : [];
    for (const m of [...transparencySettingsMeasured, ...peers]) {
      const image = { width: size, height: size, data: frames.images[m.label]! };
      writePng(join(imageDir, `${backend}-${m.label}.png`), image);
      const e = colorError(image, referenceImage, 0.1);
      const explain = frames.explanations[m.label] ?? '';
      const peeled = /: (\d+) depth layers? (?:used of (\d+) )?peeled/.exec(explain);
      const run: TransparencyRun = {
        backend,
        setting: m.label,
        knob: m.knob,
        ...summarize(frames.samples[m.label]!),
        drawCalls: frames.drawCalls[m.label]!,
        ...(peeled
          ? { layersPeeled: Number(peeled[2] ?? peeled[1]), ...(peeled[2] ? { layersUsed: Number(peeled[1]) } : {}) }
          : {}),
        rmse: e.rmse,
        meanDeltaE: e.meanDeltaE,
        mismatchFraction: e.fraction,
      };
      log(
        `transparency ${backend} ${m.knob} ${m.label}: median ${run.median.toFixed(1)} ms, min ${run.min.toFixed(1)} ms, RMSE ${run.rmse.toFixed(2)}, mean ΔE ${run.meanDeltaE.toFixed(3)}${peeled ? `, ${run.layersPeeled} peeled` : ''}`,
      );
      runs.push(run);
    }
    const three = runs.find((r) => r.backend === backend && r.knob === threeLabel);
    const sorted = runs.find((r) => r.backend === backend && r.setting === 'sorted');
    if (three && sorted)
      log(
        `transparency ${backend}: effectgraph sorted / three.js ${(sorted.median / three.median).toFixed(2)}× (median), ${(sorted.min / three.min).toFixed(2)}× (min), draws ${sorted.drawCalls} / ${three.drawCalls}`,
      );
  }
  const seconds = (performance.now() - started) / 1000;
  const machine = {
    cpus: availableParallelism(),
    cpuModel: cpus()[0]?.model ?? 'unknown',
    node: process.version,
    load: [load0, loadavg()[0]!],
  };
  const results = {
    date: new Date().toISOString(),
    seconds,
    quick: options.quick,
    machine,
    renderers,
    size,
    timing,
    complexity,
    referenceSeconds,
    runs,
  };
  const knobs: KnobRun[] = runs
    .filter((r) => r.knob !== threeLabel)
    .map((r) => ({
      technique: 'transparency',
      knob: r.knob === 'sorted' ? 'sorted' : 'depth peeling',
      value: r.setting === 'adaptive' ? 'adapt.' : r.setting,
      setup: { antialias: false, supersample: 1 },
      backend: r.backend,
      scene: 'transparency-grid',
      width: size,
      height: size,
      frames: r.frames,
      median: r.median,
      p90: r.p90,
      min: r.min,
      rmse: r.rmse,
      meanDeltaE: r.meanDeltaE,
      mismatchFraction: r.mismatchFraction,
    }));
  const files = [
    ['transparency.json', `${JSON.stringify(results, null, 2)}\n`],
    ['transparency.md', `${markdown(results)}\n`],
    [
      'transparency-error-vs-time.svg',
      errorVsTimeSvg(knobs, `transparency, 3×3 interpenetrating clusters at ${size}×${size}: error vs frame time`),
    ],
  ] as const;
  for (const [file, text] of files) writeFileSync(join(resultsDir, file), text);
  return files.map(([f]) => join(resultsDir, f));
}

function markdown(r: {
  date: string;
  seconds: number;
  size: number;
  complexity: number;
  renderers: Partial<Record<Backend, string>>;
  machine: { load: number[] };
  runs: readonly TransparencyRun[];
}): string {
  const lines = [
    `Transparency benchmark, ${r.date}, ${r.seconds.toFixed(0)} s, ${r.size}×${r.size}, depth complexity ${r.complexity}, load ${r.machine.load.map((l) => l.toFixed(2)).join(' → ')}`,
    ...Object.entries(r.renderers).map(([b, name]) => `- ${b}: ${name}`),
    '',
    '| backend | setting | layers peeled (used) | median ms | p90 ms | min ms | median × sorted | min × sorted | draws | RMSE (0–255) | mean ΔE | pixels differ |',
    '|---|---|---|---|---|---|---|---|---|---|---|---|',
  ];
  for (const x of r.runs) {
    const sorted = r.runs.find((y) => y.backend === x.backend && y.setting === 'sorted')!;
    const setting =
      x.knob === 'sorted' ? 'sorted' : x.knob === threeLabel ? 'three.js, sorted' : `depth peeling ${x.setting}`;
    const layers =
      x.layersPeeled === undefined ? '–' : `${x.layersPeeled}${x.layersUsed === undefined ? '' : ` (${x.layersUsed})`}`;
    lines.push(
      `| ${x.backend} | ${setting} | ${layers} | ${x.median.toFixed(1)} | ${x.p90.toFixed(1)} | ${x.min.toFixed(1)} | ${(x.median / sorted.median).toFixed(2)} | ${(x.min / sorted.min).toFixed(2)} | ${x.drawCalls} | ${x.rmse.toFixed(2)} | ${x.meanDeltaE.toFixed(3)} | ${(100 * x.mismatchFraction).toFixed(2)} % |`,
    );
  }
  for (const three of r.runs.filter((x) => x.knob === threeLabel)) {
    const sorted = r.runs.find((y) => y.backend === three.backend && y.setting === 'sorted')!;
    lines.push(
      '',
      `${three.backend}: effectgraph sorted / three.js ${(sorted.median / three.median).toFixed(2)}× (median), ${(sorted.min / three.min).toFixed(2)}× (min), draws ${sorted.drawCalls} / ${three.drawCalls}; three.js blends in sRGB values in the canvas, effectgraph in linear light.`,
    );
  }
  return lines.join('\n');
}
