/**
 * The global-effect benchmark (`node bench/run.mjs --global`, issue 10): error against
 * time for depth of field and supersampling on headless-gl. The scene is the focus
 * series of the gallery (five procedural skulls, 230k triangles, on a table); the
 * reference of depth of field is the same accumulation with 256 lens samples, that of
 * supersampling the plain image rendered at 4× the size and averaged down in linear
 * light. Per setting: the median ms of a frame (a 1-pixel readback ends it) and the
 * RMSE in 8-bit units against the reference. Writes bench/results/global.{json,md} and
 * global-error-vs-time.svg.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { join } from 'node:path';
import { skullModel } from '../demos/shared/skull-model.js';
import {
  AmbientLight,
  DepthOfField,
  DirectionalLight,
  Group,
  PerspectiveCamera,
  Renderer,
  Scene,
  Shape,
  Supersampling,
  Transform,
  plane,
} from '../src/index.js';
import type { GlobalEffect } from '../src/extend.js';
import { srgbToLinear } from '../src/scene/color.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { summarize, timeInterleaved, type TimeSummary } from './frame-timer.js';
import { errorVsTimeSvg } from './plot.js';
import type { KnobRun } from './records.js';

/** One measured setting. */
export interface GlobalRun {
  readonly effect: 'depth-of-field' | 'supersampling';
  readonly setting: string;
  readonly samples: number;
  readonly time: TimeSummary;
  /** RMSE against the reference, 0–255 units. */
  readonly rmse: number;
}

/** What one run measured. */
export interface GlobalResults {
  readonly date: string;
  readonly quick: boolean;
  readonly width: number;
  readonly height: number;
  readonly machine: { readonly cpus: number; readonly cpuModel: string; readonly load: readonly [number, number] };
  readonly runs: readonly GlobalRun[];
}

function focusSeries(): Scene {
  const skull = skullModel();
  const bone = {
    diffuse: [0.86, 0.81, 0.7] as [number, number, number],
    specular: [0.25, 0.24, 0.22] as [number, number, number],
    shininess: 24,
  };
  return new Scene(
    [
      new AmbientLight({ intensity: 0.22 }),
      new DirectionalLight({ direction: [-0.4, -0.6, -0.8] }),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 40, height: 40 }), { material: { diffuse: [0.38, 0.32, 0.27] } }),
      ]),
      ...[0, 1, 2, 3, 4].map(
        (i) =>
          new Group([
            Transform.translate(-2.6 + i * 1.35, 0.95, 2 - i * 2.4),
            Transform.rotate(0.25 - i * 0.08, [0, 1, 0]),
            new Shape(skull, { material: bone }),
          ]),
      ),
    ],
    { background: [0.05, 0.05, 0.07, 1] },
  );
}

const toLinear = (v: number) => srgbToLinear(v / 255);
const toSrgb = (l: number) =>
  Math.round(255 * (l <= 0.0031308 ? 12.92 * l : 1.055 * Math.min(1, l) ** (1 / 2.4) - 0.055));

function rmse(a: Uint8Array, b: Uint8Array): number {
  let sum = 0;
  for (let i = 0; i < a.length; i++) if (i % 4 !== 3) sum += (a[i]! - b[i]!) ** 2;
  return Math.sqrt(sum / ((a.length / 4) * 3));
}

/** Runs the benchmark and writes its files; returns their paths. */
export async function writeGlobalBench(
  resultsDir: string,
  options: { quick: boolean; log: (line: string) => void },
): Promise<string[]> {
  const { quick, log } = options;
  const width = quick ? 160 : 320,
    height = quick ? 120 : 240;
  // Settings take turns, round by round, so a busy phase of the shared machine hits them alike.
  const timing = { warmup: 1, rounds: quick ? 1 : 4, framesPerRound: quick ? 1 : 2 };
  const frames = timing.rounds * timing.framesPerRound;
  const loadStart = loadavg()[0]!;
  const device = createHeadlessDevice(width, height);
  const scene = focusSeries();
  const camera = new PerspectiveCamera({
    fovY: 0.7,
    near: 0.1,
    far: 80,
    position: [-3, 3.2, 8],
    target: [0, 0.9, -2.5],
  });
  const renderer = new Renderer(device);
  const frame = (effects: readonly GlobalEffect[]) => () => {
    scene.effects = effects;
    renderer.render(scene, camera);
    device.readPixels(0, 0, 1, 1);
  };
  const image = (effects: readonly GlobalEffect[]) => {
    scene.effects = effects;
    renderer.render(scene, camera);
    return device.readPixels();
  };
  const runs: GlobalRun[] = [];
  try {
    const lens = { aperture: 0.35, focusDistance: 9 };
    const reference = image([new DepthOfField({ ...lens, samples: 256 })]);
    const dofSettings: [string, GlobalEffect[], number][] = [
      ['image (depth buffer)', [new DepthOfField({ ...lens, mode: 'image' })], 1],
      ...(quick ? [1, 4, 16] : [1, 2, 4, 8, 16, 32, 64]).map((n): [string, GlobalEffect[], number] => [
        `accumulation ${n}`,
        [new DepthOfField({ ...lens, samples: n })],
        n,
      ]),
    ];
    const dofTimes = timeInterleaved(
      Object.fromEntries(dofSettings.map(([setting, effects]) => [setting, frame(effects)])),
      timing,
    );
    for (const [setting, effects, samples] of dofSettings) {
      const time = summarize(dofTimes[setting]!);
      const run: GlobalRun = {
        effect: 'depth-of-field',
        setting,
        samples,
        time,
        rmse: rmse(image(effects), reference),
      };
      runs.push(run);
      log(`depth of field, ${setting}: ${time.median.toFixed(1)} ms, RMSE ${run.rmse.toFixed(2)}`);
    }
    // Supersampling against the plain image at 4x4 the pixels, averaged in linear light.
    const big = createHeadlessDevice(width * 4, height * 4);
    let ssReference: Uint8Array;
    try {
      scene.effects = [];
      new Renderer(big).render(scene, camera);
      const pixels = big.readPixels();
      ssReference = new Uint8Array(width * height * 4);
      for (let y = 0; y < height; y++) {
        for (let x = 0; x < width; x++) {
          for (let c = 0; c < 3; c++) {
            let sum = 0;
            for (let j = 0; j < 4; j++)
              for (let i = 0; i < 4; i++) sum += toLinear(pixels[4 * ((y * 4 + j) * width * 4 + x * 4 + i) + c]!);
            ssReference[4 * (y * width + x) + c] = toSrgb(sum / 16);
          }
          ssReference[4 * (y * width + x) + 3] = 255;
        }
      }
    } finally {
      big.dispose();
    }
    const ssSettings = (quick ? [1, 4] : [1, 2, 4, 8, 16]).map((n) => ({
      n,
      effects: n === 1 ? [] : [new Supersampling({ samples: n })],
    }));
    const ssTimes = timeInterleaved(
      Object.fromEntries(ssSettings.map(({ n, effects }) => [String(n), frame(effects)])),
      timing,
    );
    for (const { n, effects } of ssSettings) {
      const time = summarize(ssTimes[String(n)]!);
      const run: GlobalRun = {
        effect: 'supersampling',
        setting: n === 1 ? 'off' : `${n} samples`,
        samples: n,
        time,
        rmse: rmse(image(effects), ssReference),
      };
      runs.push(run);
      log(`supersampling, ${run.setting}: ${time.median.toFixed(1)} ms, RMSE ${run.rmse.toFixed(2)}`);
    }
  } finally {
    renderer.dispose();
    device.dispose();
  }
  const results: GlobalResults = {
    date: new Date().toISOString(),
    quick,
    width,
    height,
    machine: {
      cpus: availableParallelism(),
      cpuModel: cpus()[0]?.model ?? 'unknown',
      load: [loadStart, loadavg()[0]!],
    },
    runs,
  };
  const md = [
    `Global effects on headless-gl, ${width}×${height}, median of ${frames} frames (${results.date}, load ${results.machine.load[0].toFixed(1)} → ${results.machine.load[1].toFixed(1)} on ${results.machine.cpus} cores)`,
    '',
    '| effect | setting | scene evaluations | median ms | min ms | RMSE /255 |',
    '|---|---|---:|---:|---:|---:|',
    ...runs.map(
      (r) =>
        `| ${r.effect} | ${r.setting} | ${r.samples} | ${r.time.median.toFixed(1)} | ${r.time.min.toFixed(1)} | ${r.rmse.toFixed(2)} |`,
    ),
    '',
  ].join('\n');
  mkdirSync(resultsDir, { recursive: true });
  // The shared plot draws one curve per knob: here per effect, each point a setting.
  const points: KnobRun[] = runs.map((r) => ({
    ...r.time,
    technique: r.effect,
    knob:
      r.effect === 'depth-of-field' && r.setting.startsWith('image')
        ? 'depth of field, image'
        : r.effect.replaceAll('-', ' '),
    value: r.setting.startsWith('image') ? 'image' : String(r.samples),
    setup: { antialias: false, supersample: 1 },
    backend: 'node',
    scene: 'focus series',
    width,
    height,
    rmse: r.rmse,
    meanDeltaE: Number.NaN,
    mismatchFraction: Number.NaN,
  }));
  const files = [
    join(resultsDir, 'global.json'),
    join(resultsDir, 'global.md'),
    join(resultsDir, 'global-error-vs-time.svg'),
  ];
  writeFileSync(files[0]!, JSON.stringify(results, null, 2));
  writeFileSync(files[1]!, md);
  writeFileSync(
    files[2]!,
    errorVsTimeSvg(
      points,
      `Global effects, headless-gl, ${width}x${height}: RMSE against the reference vs median frame time`,
    ),
  );
  return files;
}
