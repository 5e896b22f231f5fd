/**
 * The CSG benchmark (`node bench/run.mjs --csg`, issue 8): ms/frame medians of every
 * scene × algorithm × variant × depth-complexity setting (test/csg-fixtures.ts's
 * matrix) on headless-gl and in Chromium, with the error of the timed image against
 * the ray-traced reference (test/csg-reference.ts) and what `auto` chose; the gain of
 * the footprint optimisations (§7.2.3: primitive batches, the footprints' depth
 * bound), measured by switching them off side by side; and scaling sweeps over the
 * primitive count n and the depth complexity k. A frame is clear + renderCSG + the
 * depth-encoding EQUAL shading pass + a 1-pixel readPixels, which is what OpenCSG's
 * peer figures in platform.md time (clear + CSG + EQUAL shading).
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { footprintOptimisations } from '../src/csg/primitive-batches.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { gpuPrimitives, groovesScene, releasePrimitives, stackedHolesScene, views } from '../test/csg-fixtures.js';
import { compare, unionReference, type ReferenceImage } from '../test/csg-reference.js';
import { openBenchPage } from './bench-page.js';
import type { CsgGainRequest, CsgGainResult, CsgPageRequest, CsgPageResult } from './csg-page.js';
import { csgScalingSvg } from './csg-plot.js';
import { csgFrame, csgGainCases, csgScenes, csgSettings, type CsgFrameFigures, type CsgSetting } from './csg-scenes.js';
import type { Backend } from './records.js';
import { summarize, timeFrames } from './frame-timer.js';

/** One timed scene × setting. */
export interface CsgRun {
  readonly backend: Backend;
  readonly scene: string;
  readonly setting: string;
  readonly median: number;
  readonly p90: number;
  readonly frames: number;
  /** Coverage mismatch against the ray caster outside the 1-px band, fraction of all pixels. */
  readonly mismatch: number;
  readonly maxDepthError: number;
  readonly k?: number;
  readonly layers?: number;
  readonly passes: number;
  readonly draws: number;
  readonly batches?: number;
  /** What ran: algorithm/variant and strategy (auto's choice, the OQ fallback). */
  readonly ran: string;
  readonly estimates?: CsgFrameFigures['estimates'];
  /** Chromium OQ settings: timed one frame per animation frame, reusing earlier frames' answers. */
  readonly acrossFrames?: boolean;
}

/** The footprint optimisations' gain: one scene × setting timed without and with them, side by side. */
export interface CsgGain {
  readonly backend: Backend;
  readonly scene: string;
  readonly setting: string;
  readonly off: number;
  readonly on: number;
  readonly drawsOff: number;
  readonly drawsOn: number;
  readonly passesOff: number;
  readonly passesOn: number;
}

function toGain(
  backend: Backend,
  scene: string,
  setting: string,
  samples: { off: number[]; on: number[] },
  off: CsgFrameFigures,
  on: CsgFrameFigures,
  log: (line: string) => void,
): CsgGain {
  const gain: CsgGain = {
    backend,
    scene,
    setting,
    off: summarize(samples.off).median,
    on: summarize(samples.on).median,
    drawsOff: off.draws,
    drawsOn: on.draws,
    passesOff: off.passes,
    passesOn: on.passes,
  };
  log(
    `csg ${backend} footprint optimisations ${scene} ${setting}: off ${gain.off.toFixed(1)} ms (${gain.drawsOff} draws), on ${gain.on.toFixed(1)} ms (${gain.drawsOn} draws)`,
  );
  return gain;
}

/** n: disjoint holes (k = 1); n-overlap: rods whose screen boxes overlap (k = 1); k: n = 32 in k-deep chains. */
export type CsgSweep = 'n' | 'n-overlap' | 'k';

/** One point of a scaling sweep. */
export interface CsgScalingPoint {
  readonly sweep: CsgSweep;
  readonly n: number;
  readonly k: number;
  readonly setting: string;
  readonly median: number;
  readonly draws: number;
}

/** The slope of log(ms) over log(n or k) between the last three points of a curve. */
export interface CsgExponent {
  readonly sweep: CsgSweep;
  readonly setting: string;
  readonly exponent: number;
  readonly drawsExponent: number;
  readonly from: number;
  readonly to: number;
}

/** Everything one CSG run measured. */
export interface CsgResults {
  readonly size: number;
  readonly scalingSize: number;
  readonly frames: number;
  readonly renderers: Partial<Record<Backend, string>>;
  readonly runs: CsgRun[];
  readonly skipped: { scene: string; setting: string; reason: string }[];
  readonly scaling: CsgScalingPoint[];
  readonly exponents: CsgExponent[];
  readonly gains: CsgGain[];
  readonly seconds: number;
}

/** ln-ln slope over the last three points of `points` (x, ms). */
function exponent(points: readonly [number, number][]): { exponent: number; from: number; to: number } {
  const tail = points.slice(-3);
  const xs = tail.map(([x]) => Math.log(x)),
    ys = tail.map(([, y]) => Math.log(y));
  const mx = xs.reduce((a, b) => a + b, 0) / xs.length,
    my = ys.reduce((a, b) => a + b, 0) / ys.length;
  const slope = xs.reduce((s, x, i) => s + (x - mx) * (ys[i]! - my), 0) / xs.reduce((s, x) => s + (x - mx) ** 2, 0);
  return { exponent: slope, from: tail[0]![0], to: tail[tail.length - 1]![0] };
}

/** A timed scene × setting before its image is compared. */
interface Timed {
  samples: number[];
  image: Uint8Array;
  figures: CsgFrameFigures;
  acrossFrames?: boolean;
}

function toRun(
  backend: Backend,
  scene: string,
  s: CsgSetting,
  t: Timed,
  ref: ReferenceImage,
  log: (line: string) => void,
): CsgRun {
  const sum = summarize(t.samples);
  const c = compare(t.image, ref);
  const { k, layers, passes, draws, batches, estimates } = t.figures;
  const ran = `${t.figures.algorithm === 'goldfeather' ? 'GF' : 'SCS'}${t.figures.variant === 'layered' ? ' layered' : ''}+${t.figures.depthComplexity}`;
  const run: CsgRun = {
    backend,
    scene,
    setting: s.label,
    median: sum.median,
    p90: sum.p90,
    frames: sum.frames,
    mismatch: c.mismatch,
    maxDepthError: c.maxDepthError,
    ...(k !== undefined ? { k } : {}),
    ...(layers !== undefined ? { layers } : {}),
    passes,
    draws,
    ...(batches !== undefined ? { batches } : {}),
    ran,
    ...(estimates ? { estimates } : {}),
    ...(t.acrossFrames ? { acrossFrames: true } : {}),
  };
  log(
    `csg ${backend} ${scene} ${s.label}: median ${run.median.toFixed(1)} ms, mismatch ${(run.mismatch * 100).toFixed(3)} %, ` +
      `depth error ${run.maxDepthError.toExponential(1)}, ran ${ran}, k=${k ?? '-'}, layers ${layers ?? '-'}, batches ${batches ?? '-'}, ${draws} draws, estimates ${JSON.stringify(estimates ?? {})}`,
  );
  return run;
}

/** Times every scene × setting in Chromium (bench/csg-page.ts), `frames` frames each. */
async function timeInChromium(
  size: number,
  warmup: number,
  frames: number,
  each: (scene: number, s: CsgSetting, t: Timed) => void,
  gains: CsgGain[],
  log: (line: string) => void,
): Promise<string> {
  const { page, version, problems, close } = await openBenchPage('csg-page', 'csgBench');
  try {
    const renderer = await page.evaluate((n) => window.csgBench.open(n), size);
    for (let scene = 0; scene < csgScenes.length; scene++) {
      for (const s of csgSettings) {
        if (csgScenes[scene]!.skip?.(s)) continue;
        const request: CsgPageRequest = { scene, setting: s.label, warmup, frames };
        const r: CsgPageResult = JSON.parse(
          await page.evaluate(async (q) => JSON.stringify(await window.csgBench.time(q)), request),
        ) as CsgPageResult;
        each(scene, s, {
          samples: r.samples,
          image: new Uint8Array(Buffer.from(r.image, 'base64')),
          figures: r.figures,
          acrossFrames: r.acrossFrames,
        });
      }
    }
    for (let g = 0; g < csgGainCases.length; g++) {
      for (const label of csgGainCases[g]!.settings) {
        const request: CsgGainRequest = {
          gainCase: g,
          setting: label,
          warmup,
          frames: Math.max(1, Math.ceil(frames / 2)),
          blocks: 4,
        };
        const r = JSON.parse(
          await page.evaluate(async (q) => JSON.stringify(await window.csgBench.gain(q)), request),
        ) as CsgGainResult;
        gains.push(toGain('chromium', csgGainCases[g]!.name, label, r.samples, r.off, r.on, log));
      }
    }
    if (problems.length > 0) throw new Error(`the CSG bench page reported: ${problems.join('; ')}`);
    return `${renderer}; ${version}`;
  } finally {
    await close();
  }
}

/** Runs the CSG benchmark on headless-gl and, unless `node` only, in Chromium. */
export async function runCsgBench(options: {
  quick: boolean;
  backends: readonly Backend[];
  log: (line: string) => void;
}): Promise<CsgResults> {
  const started = performance.now();
  const { log } = options;
  const size = 512,
    scalingSize = 256;
  const warmup = options.quick ? 1 : 2,
    frames = options.quick ? 3 : 9;
  const runs: CsgRun[] = [];
  const skipped: CsgResults['skipped'] = [];
  const scaling: CsgScalingPoint[] = [];
  const renderers: CsgResults['renderers'] = {};
  const chromiumGains: CsgGain[] = [];
  const refs = csgScenes.map((scene) => unionReference(scene.products, scene.camera, size, size));
  for (const scene of csgScenes) {
    for (const s of csgSettings) {
      const reason = scene.skip?.(s);
      if (reason) skipped.push({ scene: scene.name, setting: s.label, reason });
    }
  }
  if (options.backends.includes('node')) {
    const device = createHeadlessDevice(size, size);
    renderers.node = `${String(device.gl.getParameter(device.gl.RENDERER))} (headless-gl, Xvfb)`;
    try {
      const prepare = csgFrame(device);
      csgScenes.forEach((scene, i) => {
        const gpu = scene.products.map((p) => gpuPrimitives(device, p, scene.camera));
        for (const s of csgSettings) {
          if (scene.skip?.(s)) continue;
          const { frame, figures } = prepare(gpu, s.options);
          timeFrames(frame, warmup);
          const samples = timeFrames(frame, frames);
          // The last timed frame's image, read in full after the timing.
          runs.push(
            toRun('node', scene.name, s, { samples, image: device.readPixels(), figures: figures() }, refs[i]!, log),
          );
        }
      });
    } finally {
      device.dispose();
    }
  }
  if (options.backends.includes('chromium')) {
    // Fewer frames: SwiftShader's slowest settings take about a second each.
    renderers.chromium = await timeInChromium(
      size,
      1,
      Math.max(3, Math.ceil(frames / 2)),
      (i, s, t) => runs.push(toRun('chromium', csgScenes[i]!.name, s, t, refs[i]!, log)),
      chromiumGains,
      log,
    );
  }

  // The footprint optimisations' gain at 512²: each case timed with them off and on, in alternating blocks (the machines drift).
  const gains: CsgGain[] = [];
  if (options.backends.includes('node')) {
    const device = createHeadlessDevice(size, size);
    try {
      const prepare = csgFrame(device);
      for (const g of csgGainCases) {
        const gpu = g.products.map((p) => gpuPrimitives(device, p, g.camera));
        for (const label of g.settings) {
          const s = csgSettings.find((x) => x.label === label)!;
          const { frame, figures } = prepare(gpu, s.options);
          const samples = { off: [] as number[], on: [] as number[] },
            figs: Record<string, CsgFrameFigures> = {};
          for (let block = 0; block < 4; block++) {
            for (const on of [false, true]) {
              footprintOptimisations.batches = footprintOptimisations.depthBound = on;
              timeFrames(frame, block === 0 ? warmup : 0);
              samples[on ? 'on' : 'off'].push(...timeFrames(frame, Math.max(1, Math.ceil((frames - 4) / 4))));
              figs[String(on)] = figures();
            }
          }
          footprintOptimisations.batches = footprintOptimisations.depthBound = true;
          gains.push(toGain('node', g.name, label, samples, figs.false!, figs.true!, log));
        }
        for (const p of gpu) releasePrimitives(device.gl, p);
      }
    } finally {
      footprintOptimisations.batches = footprintOptimisations.depthBound = true;
      device.dispose();
    }
  }
  gains.push(...chromiumGains);

  // Sweeps at 256²: slab − n spheres in k-deep chains. SCS without depth complexity runs n(n−1)+1 subtractions, so it stops at n = 64.
  const sweepDevice = createHeadlessDevice(scalingSize, scalingSize);
  try {
    const prepare = csgFrame(sweepDevice);
    const front = views.front();
    const sweepSettings = ['GF', 'GF layered+stencil', 'SCS', 'SCS+stencil'].map(
      (label) => csgSettings.find((x) => x.label === label)!,
    );
    const point = (sweep: CsgSweep, n: number, k: number, s: CsgSetting) => {
      const { frame, figures } = prepare(
        [gpuPrimitives(sweepDevice, sweep === 'n-overlap' ? groovesScene(n) : stackedHolesScene(n, k), front)],
        s.options,
      );
      timeFrames(frame, warmup);
      const median = summarize(timeFrames(frame, Math.max(3, frames - 4))).median;
      const draws = figures().draws;
      log(`csg sweep ${sweep}: n=${n} k=${k} ${s.label}: ${median.toFixed(1)} ms, ${draws} draws`);
      scaling.push({ sweep, n, k, setting: s.label, median, draws });
    };
    for (const sweep of ['n', 'n-overlap'] as const) {
      // SCS without k on overlapping rods: n(n − 1) + 1 subtractions (no batches, no footprint bound), so it stops at n = 64.
      for (const n of [4, 8, 16, 32, 64, 128])
        for (const s of sweepSettings)
          if (!(s.label === 'SCS' && sweep === 'n-overlap' && n > 64)) point(sweep, n, 1, s);
    }
    for (const k of [1, 2, 4, 8, 16]) for (const s of sweepSettings) point('k', 32, k, s);
  } finally {
    sweepDevice.dispose();
  }
  const exponents: CsgExponent[] = [];
  for (const sweep of ['n', 'n-overlap', 'k'] as const) {
    for (const label of new Set(scaling.filter((p) => p.sweep === sweep).map((p) => p.setting))) {
      const curve = scaling.filter((p) => p.sweep === sweep && p.setting === label);
      const x = (p: CsgScalingPoint) => (sweep === 'k' ? p.k : p.n);
      const e = exponent(curve.map((p): [number, number] => [x(p), p.median]));
      const drawsExponent = exponent(curve.map((p): [number, number] => [x(p), p.draws])).exponent;
      exponents.push({ sweep, setting: label, ...e, drawsExponent });
      log(
        `csg exponent over ${sweep} (${e.from}…${e.to}) ${label}: time ${e.exponent.toFixed(2)}, draws ${drawsExponent.toFixed(2)}`,
      );
    }
  }
  return {
    size,
    scalingSize,
    frames,
    renderers,
    runs,
    skipped,
    scaling,
    exponents,
    gains,
    seconds: (performance.now() - started) / 1000,
  };
}

/** The results as Markdown: per backend the time table, the error table and auto's choices; the footprint gains; the exponents. */
export function csgMarkdown(results: CsgResults): string {
  const lines: string[] = [];
  const scenes = (runs: readonly CsgRun[]) => [
    ...new Set(runs.map((r) => r.scene).concat(results.skipped.map((s) => s.scene))),
  ];
  for (const backend of ['node', 'chromium'] as const) {
    const runs = results.runs.filter((r) => r.backend === backend);
    if (runs.length === 0) continue;
    const cell = (scene: string, label: string, f: (r: CsgRun) => string) => {
      const r = runs.find((x) => x.scene === scene && x.setting === label);
      return r ? f(r) : '—';
    };
    lines.push(
      `CSG on ${results.renderers[backend] ?? backend}, ${results.size}², median ms of ${runs[0]!.frames} frames (clear + renderCSG + EQUAL shading ` +
        `+ near caps + 1-px readback)${backend === 'chromium' ? '; OQ settings timed one frame per animation frame, reusing the answers of the identical earlier frame' : ''}. — = not run (see below).`,
      '',
      `| scene | ${csgSettings.map((s) => s.label).join(' | ')} |`,
      `|---|${csgSettings.map(() => '---:|').join('')}`,
    );
    for (const scene of scenes(runs))
      lines.push(
        `| ${scene} | ${csgSettings.map((s) => cell(scene, s.label, (r) => r.median.toFixed(1))).join(' | ')} |`,
      );
    lines.push(
      '',
      `Coverage mismatch against the ray-traced reference (outside the 1-px band) / max depth error, worst over all settings, and what auto ran (${backend}):`,
      '',
      '| scene | mismatch | depth error | auto ran | auto+stencil ran | estimates GF / SCS draws (auto) |',
      '|---|---:|---:|---|---|---|',
    );
    for (const scene of scenes(runs)) {
      const rs = runs.filter((r) => r.scene === scene);
      if (rs.length === 0) continue;
      const auto = rs.find((r) => r.setting === 'auto'),
        autoK = rs.find((r) => r.setting === 'auto+stencil');
      lines.push(
        `| ${scene} | ${(Math.max(...rs.map((r) => r.mismatch)) * 100).toFixed(3)} % | ${Math.max(...rs.map((r) => r.maxDepthError)).toExponential(1)} | ` +
          `${auto?.ran ?? '—'} | ${autoK ? `${autoK.ran}${autoK.k !== undefined ? ` (k = ${autoK.k})` : ''}` : '—'} | ${auto?.estimates ? `${auto.estimates.goldfeather ?? '-'} / ${auto.estimates.scs ?? '-'}` : '—'} |`,
      );
    }
    lines.push('');
  }
  lines.push('Not run:', '');
  const reasons = new Map<string, string[]>();
  for (const s of results.skipped)
    reasons.set(`${s.scene}: ${s.reason}`, [...(reasons.get(`${s.scene}: ${s.reason}`) ?? []), s.setting]);
  for (const [reason, labels] of reasons) lines.push(`- ${labels.join(', ')} — ${reason}`);
  if (results.gains.length > 0) {
    lines.push(
      '',
      `Footprint optimisations (§7.2.3: primitive batches and the footprints' depth bound) off vs on, ${results.size}², median ms, off and on timed in alternating blocks:`,
      '',
      '| backend | scene | setting | off ms | on ms | speed-up | draws off → on | passes off → on |',
      '|---|---|---|---:|---:|---:|---|---|',
    );
    for (const g of results.gains)
      lines.push(
        `| ${g.backend} | ${g.scene} | ${g.setting} | ${g.off.toFixed(1)} | ${g.on.toFixed(1)} | ${(g.off / g.on).toFixed(2)}× | ${g.drawsOff} → ${g.drawsOn} | ${g.passesOff} → ${g.passesOn} |`,
      );
  }
  lines.push(
    '',
    `Scaling on headless-gl at ${results.scalingSize}² (n: slab − n disjoint spheres; n-overlap: slab − n diagonal rods whose screen boxes overlap; k: slab − 32 spheres in k-deep chains): exponent = slope of ln(ms), and of ln(draws), ` +
      'over ln(n or k) across the last three points:',
    '',
  );
  lines.push('| sweep | setting | range | time exponent | draws exponent |', '|---|---|---|---|---|');
  for (const e of results.exponents)
    lines.push(
      `| ${e.sweep} | ${e.setting} | ${e.from}…${e.to} | ${e.exponent.toFixed(2)} | ${e.drawsExponent.toFixed(2)} |`,
    );
  lines.push('', `Took ${results.seconds.toFixed(0)} s.`);
  return lines.join('\n');
}

/** Runs the CSG benchmark and writes csg.json, csg.md and csg-scaling.svg into `dir`; returns the files written. */
export async function writeCsgBench(
  dir: string,
  options: { quick: boolean; backends: readonly Backend[]; log: (line: string) => void },
): Promise<string[]> {
  const results = await runCsgBench(options);
  mkdirSync(dir, { recursive: true });
  const files: [string, string][] = [
    ['csg.json', `${JSON.stringify(results, null, 2)}\n`],
    ['csg.md', `${csgMarkdown(results)}\n`],
    [
      'csg-scaling.svg',
      csgScalingSvg(
        results.scaling,
        results.exponents,
        `CSG scaling on headless-gl, ${results.scalingSize}², median ms/frame`,
      ),
    ],
  ];
  for (const [file, text] of files) writeFileSync(join(dir, file), text);
  options.log(`csg: done in ${results.seconds.toFixed(0)} s`);
  return files.map(([file]) => join(dir, file));
}
