/**
 * OpenCSG's own example scenes, exactly (`node bench/run.mjs --csg-exact`): every
 * primitive, matrix and mesh of ../shared/benchmarks/opencsg-scenes/scenes.json (or
 * `--opencsg-scenes FILE`), at its 512² and two cameras, timed on headless-gl with
 * every setting — including `auto` with occlusion queries — as clear + renderCSG +
 * EQUAL shading (shadeCSGPrimitives: each primitive inside the box its transfers drew, where OpenCSG's frame draws
 * every primitive over its whole footprint) + a 1-pixel readback, the frame OpenCSG's figures time. Prints and
 * writes ms/frame medians, what ran, draws, and per scene how far each `auto` is from
 * the best setting, beside OpenCSG's best from that directory's README (a run on
 * another occasion: compare ratios, not absolute times), and the error of the last
 * timed image against the ray-traced CSG depth (test/csg-reference.ts). With
 * `backend: 'chromium'` the same scenes and settings run in Chromium instead
 * (bench/csg-page.ts), every frame in its own animation frame, so occlusion-query
 * answers of earlier identical frames can arrive; it also counts the frames counted
 * by a saturated stencil and lists the draws of every frame.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join } from 'node:path';
import type { CSGOptions } from '../src/csg/index.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { csgSettings, gpuPrimitives, releasePrimitives, type CSGSetting } from '../test/csg-fixtures.js';
import { compare, type ReferenceImage, unionReference } from '../test/csg-reference.js';
import { loadOpenCSGScenes, toDataScene } from '../test/opencsg-scene-data.js';
import { openBenchPage } from './bench-page.js';
import type { CsgDataRequest, CsgDataResult } from './csg-page.js';
import { csgFrame, csgShadings, shadedLabel, type CsgShading } from './csg-scenes.js';
import { summarize, timeFrames } from './frame-timer.js';
import { bestExplicit, type OpenCSGPeer } from './opencsg-peer.js';

/** OpenCSG 1.8.2's best ms/frame per scene on Mesa llvmpipe, 512², from the scenes' README (another run). */
export const openCSGBest: Readonly<Record<string, { ms: number; setting: string }>> = {
  Basic: { ms: 4.8, setting: 'SCS' },
  Widget: { ms: 16.3, setting: 'SCS+OQ' },
  Grid2D: { ms: 15.1, setting: 'SCS+OQ' },
  Grid3D: { ms: 57.8, setting: 'SCS+OQ' },
  Pipe: { ms: 25.2, setting: 'SCS+OQ' },
  Concave: { ms: 33.4, setting: 'GF' },
  Cuberack: { ms: 582, setting: 'SCS+OQ' },
};

/** The settings timed: the test matrix's plus `auto` with occlusion queries. */
const settings: readonly CSGSetting[] = [
  ...csgSettings,
  { label: 'auto+OQ', options: { algorithm: 'auto', depthComplexity: 'occlusion-query' } },
];

/**
 * Settings left out on the real Cuberack (344 primitives, every footprint overlapping
 * every other): each needs 50 000–275 000 draws, 17–120 s per frame on llvmpipe.
 */
const perPrimitiveCuberack =
  'per-primitive Goldfeather: 344 batches, 133 472 draws, 17.7 s per frame on a quiet machine';
const cuberackSkips: Readonly<Record<string, string>> = {
  GF: perPrimitiveCuberack,
  'GF layered': "344 layers (the footprints' bound) × 344 primitives ≈ 274 000 draws",
  'GF layered+stencil': 'stencil-counted k saturates at 255: ≈ 200 000 draws',
  'GF layered+OQ': 'one layer per fragment depth until an empty one: tens of thousands of draws',
  SCS: "343 rounds (the footprints' bound) × 343 subtractions ≈ 235 000 draws",
};

/** One scene × camera × setting. */
export interface CsgExactRun {
  readonly scene: string;
  readonly camera: string;
  readonly setting: string;
  readonly median: number;
  readonly frames: number;
  /** What ran: algorithm, variant, strategy. */
  readonly ran: string;
  readonly draws: number;
  readonly passes: number;
  readonly batches?: number;
  /** Coverage mismatch of the last timed image against the ray tracer outside the 1-px band, fraction of all pixels. */
  readonly mismatch: number;
  /** Largest window-depth error where both cover. */
  readonly maxDepthError: number;
  readonly reason: string;
  /** Chromium: frames (warm-up included) counted by stencil that saturated at 255, and the draws of each frame. */
  readonly saturatedFrames?: number;
  readonly frameDraws?: readonly number[];
}

/** One untimed frame (it compiles and measures), then 7 timed ones (3 with `quick`; 1 where a frame takes over 2 s). */
function timeNodeFrame(frame: () => void, quick: boolean): number[] {
  const first = timeFrames(frame, 1)[0]!;
  return timeFrames(frame, first > 2000 ? 1 : quick ? 3 : 7);
}

/**
 * Times effectgraph's and OpenCSG's best settings of `scene` at `camera` against each
 * other by turns ({@link OpenCSGPeer.headToHead}) and logs the ratios.
 */
function headToHead<T>(
  peer: OpenCSGPeer,
  scene: string,
  camera: string,
  ref: ReferenceImage,
  runs: readonly CsgExactRun[],
  timedOf: ReadonlyMap<string, T>,
  timeOurs: (setting: T) => number,
): void {
  const ours = bestExplicit(runs.filter((r) => r.scene === scene && r.camera === camera));
  const theirs = peer.bestSetting(scene, camera);
  const setting = ours && timedOf.get(ours.setting);
  if (!ours || !theirs || !setting) {
    const why = ours
      ? 'OpenCSG timed no explicit setting whose coverage matched'
      : 'effectgraph timed no explicit setting whose image matched';
    peer.options.log(`csg-exact ${scene} ${camera} head to head left out: ${why}`);
    return;
  }
  const h = peer.headToHead(scene, camera, ours.setting, theirs, ref, () => timeOurs(setting));
  const ratios = h.turns.map((t) => (t.ours / t.theirs.median).toFixed(2));
  peer.options.log(
    `csg-exact ${scene} ${camera} head to head, ${ours.setting} / OpenCSG ${theirs}: ${ratios.join(', ')}`,
  );
}

function isConvexOnly(options: CSGOptions): boolean {
  return options.algorithm === 'scs' || options.goldfeatherVariant === 'per-primitive';
}

/** Runs the benchmark and writes bench/results/csg-exact.{json,md} (Chromium: csg-exact-chromium.{json,md}). */
export async function writeCsgExactBench(
  dir: string,
  options: {
    file: string;
    quick: boolean;
    scenes?: readonly string[];
    backend?: 'node' | 'chromium';
    /** Only these settings (labels of the tables). */
    settings?: readonly string[];
    /** Only these shadings (default both: the EQUAL pass, and shading in the transfer). */
    shadings?: readonly CsgShading[];
    /** OpenCSG timed natively after each scene × camera, alternating with effectgraph (headless-gl only). */
    peer?: OpenCSGPeer;
    log: (line: string) => void;
  },
): Promise<string[]> {
  const { scenes, cameras } = loadOpenCSGScenes(options.file);
  const unknown = options.settings?.filter((l) => !settings.some((s) => s.label === l)) ?? [];
  if (unknown.length > 0)
    throw new Error(`unknown CSG setting ${unknown.join(', ')}; use one of ${settings.map((s) => s.label).join(', ')}`);
  const size = 512;
  const device = createHeadlessDevice(size, size);
  const frameOf = csgFrame(device);
  const load = [loadavg()[0]!];
  const runs: CsgExactRun[] = [];
  const skipped: string[] = [];
  const started = performance.now();
  const browser = options.backend === 'chromium' ? await openBenchPage('csg-page', 'csgBench') : undefined;
  const renderer = browser ? await browser.page.evaluate((n) => window.csgBench.open(n), size) : 'headless-gl';
  const cameraNames = options.quick ? ['outside_rot0'] : ['outside_rot0', 'outside_rot30'];
  try {
    for (const [scene, products] of scenes) {
      if (options.scenes && !options.scenes.includes(scene)) continue;
      const concave = products.flat().some((p) => (p.convexity ?? 1) > 1);
      for (const cameraName of cameraNames) {
        const cam = cameras.get(cameraName)!;
        const ref = unionReference(products, cam, size, size);
        options.log(`csg-exact ${scene} ${cameraName}: reference traced in ${(ref.ms / 1000).toFixed(1)} s`);
        const gpu = browser ? [] : products.map((p) => gpuPrimitives(device, p, cam));
        const data = browser ? toDataScene(`${scene} ${cameraName}`, products, cam, false) : undefined;
        try {
          const timed = (options.shadings ?? csgShadings).flatMap((shading) =>
            settings.map((s) => ({ ...s, shading })),
          );
          const timedOf = new Map(timed.map((t) => [shadedLabel(t.label, t.shading), t]));
          for (const s of options.peer ? options.peer.alternate(timed, scene, cameraName, ref, runs) : timed) {
            if (concave && isConvexOnly(s.options)) continue;
            if (options.settings && !options.settings.includes(s.label)) continue;
            const skip = scene === 'Cuberack' ? cuberackSkips[s.label] : undefined;
            if (skip) {
              const line = `${scene} ${cameraName} ${s.label}: ${skip}`;
              if (!skipped.includes(line)) skipped.push(line);
              continue;
            }
            let samples: number[];
            let f: ReturnType<ReturnType<typeof frameOf>['figures']>;
            let image: Uint8Array;
            let chromium: { saturatedFrames: number; frameDraws: readonly number[] } | undefined;
            if (browser && data) {
              const request: CsgDataRequest = {
                scene: data,
                options: s.options,
                shading: s.shading,
                warmup: 1,
                frames: options.quick ? 3 : scene === 'Cuberack' ? 5 : 7,
              };
              const r = JSON.parse(
                await browser.page.evaluate(async (q) => JSON.stringify(await window.csgBench.timeData(q)), request),
              ) as CsgDataResult;
              samples = r.samples;
              f = r.figures;
              image = new Uint8Array(Buffer.from(r.image, 'base64'));
              chromium = { saturatedFrames: r.saturated, frameDraws: r.frameDraws };
            } else {
              const { frame, figures } = frameOf(gpu, s.options, s.shading);
              samples = timeNodeFrame(frame, options.quick);
              f = figures();
              image = device.readPixels();
            }
            const sum = summarize(samples);
            const error = compare(image, ref);
            const run: CsgExactRun = {
              scene,
              camera: cameraName,
              setting: shadedLabel(s.label, s.shading),
              median: sum.median,
              frames: sum.frames,
              ran: `${f.algorithm === 'goldfeather' ? 'GF' : 'SCS'}${f.variant === 'layered' ? ' layered' : ''}+${f.depthComplexity}${f.unusedDepthComplexity ? ` (${f.unusedDepthComplexity} unused)` : ''}`,
              draws: f.draws,
              passes: f.passes,
              ...(f.batches !== undefined ? { batches: f.batches } : {}),
              mismatch: error.mismatch,
              maxDepthError: error.maxDepthError,
              reason: f.reason,
              ...chromium,
            };
            runs.push(run);
            options.log(
              `csg-exact${browser ? ' chromium' : ''} ${scene} ${cameraName} ${run.setting}: ${run.median.toFixed(1)} ms (${run.frames} frames), ${chromium ? `${chromium.saturatedFrames} frame(s) counted by a saturated stencil, draws per frame ${chromium.frameDraws.join('/')}, ` : ''}ran ${run.ran}, ${run.draws} draws, ${run.passes} passes, batches ${run.batches ?? '-'}, mismatch ${(run.mismatch * 100).toFixed(3)} %, depth error ${run.maxDepthError.toExponential(1)}; ${run.reason}`,
            );
          }
          if (options.peer && options.peer.options.headToHead > 0 && !browser)
            headToHead(options.peer, scene, cameraName, ref, runs, timedOf, (t) => {
              const median = summarize(timeNodeFrame(frameOf(gpu, t.options, t.shading).frame, options.quick)).median;
              const error = compare(device.readPixels(), ref);
              if (error.mismatch > 0.001)
                throw new Error(
                  `${scene} ${cameraName} ${shadedLabel(t.label, t.shading)}: ${(error.mismatch * 100).toFixed(3)} % mismatch in a head-to-head turn`,
                );
              return median;
            });
        } finally {
          for (const p of gpu) releasePrimitives(device.gl, p);
        }
      }
    }
  } finally {
    device.dispose();
    await browser?.close();
  }
  if (browser && browser.problems.length > 0)
    throw new Error(`the CSG bench page reported: ${browser.problems.join('; ')}`);
  load.push(loadavg()[0]!);
  const markdown = exactMarkdown(runs, skipped, load, (performance.now() - started) / 1000, renderer);
  options.log(`\n${markdown}`);
  mkdirSync(dir, { recursive: true });
  const base = browser ? 'csg-exact-chromium' : 'csg-exact';
  const files: [string, string][] = [
    [`${base}.json`, `${JSON.stringify({ size, renderer, load, runs, skipped }, null, 2)}\n`],
    [`${base}.md`, `${markdown}\n`],
  ];
  for (const [file, text] of files) writeFileSync(join(dir, file), text);
  return files.map(([file]) => join(dir, file));
}

function exactMarkdown(
  runs: readonly CsgExactRun[],
  skipped: readonly string[],
  load: number[],
  seconds: number,
  renderer: string,
): string {
  const lines = [
    `# OpenCSG's exact scenes on ${renderer}, 512² (load ${load.map((l) => l.toFixed(1)).join(' → ')}, ${seconds.toFixed(0)} s)`,
    '',
    'Settings marked "in transfer" shade each product during its visibility transfer (renderCSG\'s `shade`); the others shade with an EQUAL pass after renderCSG, as OpenCSG\'s frame does.',
    '',
    '| scene | camera | best setting | best ms | auto | auto+stencil | auto+OQ | auto in transfer | auto+OQ in transfer | OpenCSG best ms (another run) | best / OpenCSG |',
    '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |',
  ];
  const groups = new Map<string, CsgExactRun[]>();
  for (const r of runs) {
    const key = `${r.scene}|${r.camera}`;
    groups.set(key, [...(groups.get(key) ?? []), r]);
  }
  for (const [key, group] of groups) {
    const [scene, camera] = key.split('|') as [string, string];
    const best = group.reduce((a, b) => (b.median < a.median ? b : a));
    const auto = (label: string) => {
      const r = group.find((g) => g.setting === label);
      return r ? `${r.median.toFixed(1)} ms = ${(r.median / best.median).toFixed(2)}× (${r.ran})` : '-';
    };
    const peer = openCSGBest[scene];
    lines.push(
      `| ${scene} | ${camera} | ${best.setting} (${best.ran}) | ${best.median.toFixed(1)} | ${auto('auto')} | ${auto('auto+stencil')} | ${auto('auto+OQ')} | ${auto('auto in transfer')} | ${auto('auto+OQ in transfer')} | ${peer ? `${peer.ms} (${peer.setting})` : '-'} | ${peer ? (best.median / peer.ms).toFixed(2) : '-'} |`,
    );
  }
  lines.push(
    '',
    '| scene | camera | setting | ran | median ms | frames | draws | passes | batches | mismatch % | max depth error |',
  );
  lines.push('| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |');
  for (const r of runs) {
    lines.push(
      `| ${r.scene} | ${r.camera} | ${r.setting} | ${r.ran} | ${r.median.toFixed(1)} | ${r.frames} | ${r.draws} | ${r.passes} | ${r.batches ?? '-'} | ${(r.mismatch * 100).toFixed(3)} | ${r.maxDepthError.toExponential(1)} |`,
    );
  }
  if (skipped.length > 0) lines.push('', 'Not timed:', '', ...skipped.map((s) => `- ${s}`));
  return lines.join('\n');
}
