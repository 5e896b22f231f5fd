/**
 * The A/B profile of effectgraph's frame (`node bench/run.mjs --profile`): on each
 * standard scene asked for (grid-25 and many-small by default), the raw loop with each
 * suspect switched on alone, and effectgraph, timed interleaved on headless-gl and in
 * Chromium (bench/profile-variants.ts). Writes bench/results/profile.{json,md}.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { join } from 'node:path';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { measureDifference } from '../test/helpers/image-compare.js';
import { openBenchPage } from './bench-page.js';
import { summarize } from './frame-timer.js';
import { profileVariants, timeProfile, type ProfileRequest, type ProfileTiming } from './profile-variants.js';
import type { Backend } from './records.js';

/** One variant's medians on one scene and backend. */
export interface ProfileRun {
  readonly backend: Backend;
  readonly scene: string;
  readonly variant: string;
  readonly adds: string;
  readonly frameMedian: number;
  readonly cpuMedian: number;
  /** Frame median minus the bare loop's, ms. */
  readonly frameCost: number;
  /** Frame median over the bare loop's. */
  readonly ratio: number;
  /** Image RMSE against the bare loop, 0..255. */
  readonly rmse: number;
}

function runsOf(backend: Backend, request: ProfileRequest, timings: readonly ProfileTiming[]): ProfileRun[] {
  const pixels = (t: ProfileTiming) => new Uint8Array(Buffer.from(t.image, 'base64'));
  const bare = timings.find((t) => t.variant === 'raw')!;
  const bareMedian = summarize(bare.frame).median;
  return timings.map((t) => {
    const frameMedian = summarize(t.frame).median;
    return {
      backend,
      scene: request.scene,
      variant: t.variant,
      adds: profileVariants.find((v) => v.name === t.variant)!.adds,
      frameMedian,
      cpuMedian: summarize(t.cpu).median,
      frameCost: frameMedian - bareMedian,
      ratio: frameMedian / bareMedian,
      rmse: measureDifference(
        { width: request.width, height: request.height, data: pixels(t) },
        { width: request.width, height: request.height, data: pixels(bare) },
      ).rmse,
    };
  });
}

/** Runs the profile and writes its files; returns their paths. */
export async function writeProfileBench(
  resultsDir: string,
  options: {
    quick: boolean;
    backends: readonly Backend[];
    scenes: readonly string[];
    /** Names of the variants to time besides the bare loop; absent: all. */
    variants?: readonly string[];
    log: (line: string) => void;
  },
): Promise<string[]> {
  const { log } = options;
  const load0 = loadavg()[0]!;
  const started = performance.now();
  const runs: ProfileRun[] = [];
  const renderers: Partial<Record<Backend, string>> = {};
  for (const scene of options.scenes) {
    const request: ProfileRequest = {
      scene,
      width: 512,
      height: 512,
      warmup: options.quick ? 1 : 3,
      rounds: options.quick ? 2 : 6,
      framesPerRound: options.quick ? 2 : 4,
      variants: profileVariants
        .map((v) => v.name)
        .filter((n) => n === 'raw' || (options.variants?.includes(n) ?? true)),
    };
    for (const backend of options.backends) {
      let timings: ProfileTiming[];
      if (backend === 'node') {
        const raw = createHeadlessDevice(request.width, request.height);
        const device = createHeadlessDevice(request.width, request.height);
        renderers.node = device.capabilities.renderer;
        try {
          timings = timeProfile(raw.gl, device, request, (b) => Buffer.from(b).toString('base64'));
        } finally {
          device.dispose();
          raw.dispose();
        }
      } else {
        const page = await openBenchPage('profile-page', 'profileBench');
        try {
          renderers.chromium = `${await page.page.evaluate(() => window.profileBench.info())}; ${page.version}`;
          timings = await page.page.evaluate((r) => window.profileBench.time(r), request);
        } finally {
          await page.close();
        }
      }
      for (const run of runsOf(backend, request, timings)) {
        log(
          `profile ${backend} ${scene} ${run.variant}: frame ${run.frameMedian.toFixed(1)} ms (${run.frameCost >= 0 ? '+' : ''}${run.frameCost.toFixed(1)} ms, ${run.ratio.toFixed(2)}×), CPU ${run.cpuMedian.toFixed(2)} ms, RMSE ${run.rmse.toFixed(2)}`,
        );
        runs.push(run);
      }
    }
  }
  const results = {
    date: new Date().toISOString(),
    seconds: (performance.now() - started) / 1000,
    quick: options.quick,
    machine: {
      cpus: availableParallelism(),
      cpuModel: cpus()[0]?.model ?? 'unknown',
      node: process.version,
      load: [load0, loadavg()[0]!],
    },
    renderers,
    runs,
  };
  const lines = [
    `A/B profile, ${results.date}, ${results.seconds.toFixed(0)} s, 512×512, 1-min load ${results.machine.load.map((l) => l.toFixed(1)).join(' → ')} on ${results.machine.cpus} CPUs`,
    ...Object.entries(renderers).map(([b, name]) => `- ${b}: ${name}`),
    '',
    '| scene | backend | variant | frame median ms | cost vs raw ms | × raw | CPU median ms | RMSE vs raw |',
    '|---|---|---|---|---|---|---|---|',
    ...runs.map(
      (r) =>
        `| ${r.scene} | ${r.backend} | ${r.variant} | ${r.frameMedian.toFixed(1)} | ${r.frameCost.toFixed(1)} | ${r.ratio.toFixed(2)} | ${r.cpuMedian.toFixed(2)} | ${r.rmse.toFixed(2)} |`,
    ),
  ];
  mkdirSync(resultsDir, { recursive: true });
  const files = [
    ['profile.json', `${JSON.stringify(results, null, 2)}\n`],
    ['profile.md', `${lines.join('\n')}\n`],
  ] as const;
  for (const [file, text] of files) writeFileSync(join(resultsDir, file), text);
  return files.map(([f]) => join(resultsDir, f));
}
