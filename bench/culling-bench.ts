/**
 * The culling benchmark (`node bench/run.mjs --culling`, issue 11): a walkthrough of
 * the 10 000-object scene of bench/culling-scenes.ts (a shadow map, a wall mirror) on
 * headless-gl, with culling off, on with every box tested, and on with the bounds
 * hierarchy, and that with state sorting of the main pass. Per setting: median ms of a frame (a 1-pixel readback ends it), draw
 * calls, culled shape instances, render-state changes. Apart from the frames, the
 * culling queries themselves (one per view of a frame) are timed with and without the
 * hierarchy. Writes bench/results/culling.{json,md}.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { join } from 'node:path';
import { Renderer, type RendererOptions } from '../src/index.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { BoundsHierarchy } from '../src/techniques/culling/bounds-hierarchy.js';
import { inspect } from '../src/techniques/core/inspection.js';
import { passView } from '../src/techniques/core/pass-view.js';
import { ViewFrustum } from '../src/techniques/culling/view-frustum.js';
import { cullingScene } from './culling-scenes.js';
import { summarize, timeInterleaved, type TimeSummary } from './frame-timer.js';

/** One measured renderer setting. */
export interface CullingRun {
  readonly setting: string;
  readonly time: TimeSummary;
  readonly drawCalls: number;
  readonly culledShapes: number;
  readonly stateChanges: number;
  readonly triangles: number;
  /** GL calls of the measured frame: program switches (useProgram with another program) and uniform uploads. */
  readonly programSwitches: number;
  readonly uniformUploads: number;
}

/** Counts program switches and uniform uploads on a context (for the measured frame only). */
function countCalls(gl: WebGL2RenderingContext): { programSwitches: number; uniformUploads: number } {
  const counts = { programSwitches: 0, uniformUploads: 0 };
  const target = gl as unknown as Record<string, (...args: unknown[]) => unknown>;
  const use = target.useProgram!.bind(gl);
  let last: unknown = null;
  target.useProgram = (program: unknown) => {
    if (program !== last) counts.programSwitches++;
    last = program;
    return use(program);
  };
  const names = new Set<string>();
  for (let o: object | null = gl; o && o !== Object.prototype; o = Object.getPrototypeOf(o))
    for (const name of Object.getOwnPropertyNames(o)) names.add(name);
  for (const name of names) {
    if (!/^uniform(Matrix)?[1-4]/.test(name) || typeof target[name] !== 'function') continue;
    const call = target[name]!.bind(gl);
    target[name] = (...args: unknown[]) => {
      counts.uniformUploads++;
      return call(...args);
    };
  }
  return counts;
}

/** What one run measured. */
export interface CullingResults {
  readonly date: string;
  readonly quick: boolean;
  readonly width: number;
  readonly height: number;
  readonly shapes: number;
  readonly machine: { readonly cpus: number; readonly cpuModel: string; readonly load: readonly [number, number] };
  readonly runs: readonly CullingRun[];
  /** Median µs of the culling queries of one frame's views: every box tested, and the hierarchy. */
  readonly queries: {
    readonly bruteForceUs: number;
    readonly hierarchyUs: number;
    readonly buildMs: number;
    readonly refitMs: number;
    readonly boxTests: { readonly bruteForce: number; readonly hierarchy: number };
  };
}

const median = (values: number[]) => summarize(values).median;

/** Runs the benchmark and writes its files; returns their paths. */
export async function writeCullingBench(
  resultsDir: string,
  options: { quick: boolean; log: (line: string) => void },
): Promise<string[]> {
  const { quick, log } = options;
  const width = 320,
    height = 240;
  const side = quick ? 40 : 100;
  const loadStart = loadavg()[0]!;
  const spec = cullingScene({ side });
  const device = createHeadlessDevice(width, height);
  const settings: [string, RendererOptions][] = [
    ['culling off', { culling: false }],
    ['culling, every box tested', { culling: 'brute-force' }],
    ['culling, bounds hierarchy', {}],
    ['hierarchy + state sorting', { stateSorting: true }],
  ];
  const renderers = settings.map(([, o]) => new Renderer(device, o));
  const runs: CullingRun[] = [];
  let pose = 0;
  try {
    const frames = Object.fromEntries(
      settings.map(([name], i) => [
        name,
        () => {
          spec.pose(pose++ % spec.steps);
          renderers[i]!.render(spec.scene, spec.camera);
          device.readPixels(0, 0, 1, 1);
        },
      ]),
    );
    // Walkthrough frames only: each renderer's first frame renders the shadow map and builds its caches.
    const times = timeInterleaved(frames, { warmup: 1, rounds: quick ? 1 : 3, framesPerRound: quick ? 2 : 3 });
    const calls = countCalls(device.gl);
    settings.forEach(([setting], i) => {
      const renderer = renderers[i]!;
      spec.pose(5);
      calls.programSwitches = 0;
      calls.uniformUploads = 0;
      renderer.render(spec.scene, spec.camera);
      const { drawCalls, culledShapes, stateChanges, triangles } = renderer.stats;
      const run: CullingRun = {
        setting,
        time: summarize(times[setting]!),
        drawCalls,
        culledShapes,
        stateChanges,
        triangles,
        ...calls,
      };
      runs.push(run);
      log(
        `${setting}: ${run.time.median.toFixed(1)} ms, ${drawCalls} draw calls, ${culledShapes} culled, ${stateChanges} state changes, ${calls.programSwitches} program switches, ${calls.uniformUploads} uniform uploads`,
      );
    });
  } finally {
    for (const r of renderers) r.dispose();
  }

  // The queries alone: per walkthrough pose, the camera's frustum, every box against it, and the hierarchy.
  const inspection = inspect(spec.scene);
  const bounds = inspection.shapes.map((s) => s.bounds);
  const convention = new Renderer(device).depthConvention;
  const frustums = Array.from({ length: spec.steps }, (_, n) => {
    spec.pose(n);
    return ViewFrustum.ofView(passView(spec.camera, convention, width, height, 'linear'));
  });
  const visible = new Uint8Array(bounds.length);
  const buildTimes: number[] = [],
    refitTimes: number[] = [],
    bruteTimes: number[] = [],
    hierarchyTimes: number[] = [];
  let hierarchy = BoundsHierarchy.build(bounds);
  const boxTests = { bruteForce: bounds.length, hierarchy: 0 };
  for (let repeat = 0; repeat < (quick ? 3 : 10); repeat++) {
    let t = performance.now();
    hierarchy = BoundsHierarchy.build(bounds);
    buildTimes.push(performance.now() - t);
    t = performance.now();
    hierarchy.refit(bounds);
    refitTimes.push(performance.now() - t);
    for (const frustum of frustums) {
      t = performance.now();
      for (let i = 0; i < bounds.length; i++) visible[i] = frustum.intersects(bounds[i]!) ? 1 : 0;
      bruteTimes.push(1000 * (performance.now() - t));
      const tests = { count: 0 };
      t = performance.now();
      hierarchy.query(frustum, visible, tests);
      hierarchyTimes.push(1000 * (performance.now() - t));
      if (repeat === 0) boxTests.hierarchy += tests.count / frustums.length;
    }
  }
  device.dispose();
  const queries = {
    bruteForceUs: median(bruteTimes),
    hierarchyUs: median(hierarchyTimes),
    buildMs: median(buildTimes),
    refitMs: median(refitTimes),
    boxTests: { bruteForce: boxTests.bruteForce, hierarchy: Math.round(boxTests.hierarchy) },
  };
  log(
    `queries: every box ${queries.bruteForceUs.toFixed(0)} µs, hierarchy ${queries.hierarchyUs.toFixed(0)} µs (build ${queries.buildMs.toFixed(1)} ms, refit ${queries.refitMs.toFixed(2)} ms)`,
  );
  const results: CullingResults = {
    date: new Date().toISOString(),
    quick,
    width,
    height,
    shapes: spec.shapes,
    machine: {
      cpus: availableParallelism(),
      cpuModel: cpus()[0]?.model ?? 'unknown',
      load: [loadStart, loadavg()[0]!],
    },
    runs,
    queries,
  };
  const base = runs[0]!.time.median;
  const md = [
    `Culling on headless-gl, ${width}×${height}, ${spec.shapes} shapes (${side}² boxes and spheres, a shadow map, a wall mirror), walkthrough of ${spec.steps} poses, median of the timed frames (${results.date}, load ${loadStart.toFixed(1)} → ${results.machine.load[1].toFixed(1)} on ${results.machine.cpus} cores)`,
    '',
    '| setting | median ms | × of off | draw calls | culled shapes | state changes | program switches | uniform uploads | triangles |',
    '|---|---:|---:|---:|---:|---:|---:|---:|---:|',
    ...runs.map(
      (r) =>
        `| ${r.setting} | ${r.time.median.toFixed(1)} | ${(r.time.median / base).toFixed(2)} | ${r.drawCalls} | ${r.culledShapes} | ${r.stateChanges} | ${r.programSwitches} | ${r.uniformUploads} | ${r.triangles} |`,
    ),
    '',
    `Culling queries alone (the camera's frustum at each pose, ${bounds.length} boxes): every box tested ${queries.bruteForceUs.toFixed(0)} µs, bounds hierarchy ${queries.hierarchyUs.toFixed(0)} µs (×${(queries.hierarchyUs / queries.bruteForceUs).toFixed(2)}; ${queries.boxTests.hierarchy} box-plane tests instead of ${queries.boxTests.bruteForce}); building the hierarchy ${queries.buildMs.toFixed(1)} ms, refitting it ${queries.refitMs.toFixed(2)} ms.`,
    '',
  ].join('\n');
  mkdirSync(resultsDir, { recursive: true });
  const files = [join(resultsDir, 'culling.json'), join(resultsDir, 'culling.md')];
  writeFileSync(files[0]!, JSON.stringify(results, null, 2));
  writeFileSync(files[1]!, md);
  return files;
}
