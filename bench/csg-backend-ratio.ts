/**
 * The Chromium / headless-gl ratio of OpenCSG's exact scenes against the plain
 * grid-25 scene's, measured side by side (`node bench/run.mjs --csg-exact --backend
 * node --backend chromium`). Every case — grid-25 (the standard scene, no effect) and
 * each scene × camera × candidate setting — is prepared once on both backends; then
 * each round times a block of frames of every case on headless-gl and the same block
 * in Chromium right after it (the backend that goes first alternates by round), so a
 * slow phase of the shared machine hits a case on both backends alike. Chromium draws
 * every frame in its own animation frame (bench/csg-ratio-page.ts), where
 * occlusion-query answers of earlier identical frames have arrived. Per scene the
 * ratio is Chromium's best setting over headless-gl's best, divided by grid-25's ratio
 * of the same run; it also prints every setting's own ratio, the draws per frame, the
 * frames counted by a saturated stencil and both last images' error against the
 * ray-traced CSG depth.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join } from 'node:path';
import type { CSGOptions } from '../src/csg/index.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { csgSettings, gpuPrimitives, releasePrimitives } from '../test/csg-fixtures.js';
import { compare, unionReference } from '../test/csg-reference.js';
import { loadOpenCSGScenes, toDataScene } from '../test/opencsg-scene-data.js';
import { openBenchPage } from './bench-page.js';
import type { RatioBlock, RatioImage } from './csg-ratio-page.js';
import { csgFrame, csgShadings, shadedLabel, type CsgShading } from './csg-scenes.js';
import { effectgraphFrame } from './effectgraph-frame.js';
import { summarize, timeFrames, type TimedFrame } from './frame-timer.js';
import { type CallFigure, profileCalls } from './gl-call-profile.js';
import { benchScene } from './scenes.js';

/**
 * The settings timed per scene unless `--csg-setting` names others: `auto` and the
 * explicit settings that were fastest on either backend in the runs of
 * docs/benchmarks.md.
 */
export const ratioCandidates: Readonly<Record<string, readonly string[]>> = {
  Basic: ['SCS', 'SCS+OQ', 'auto'],
  Widget: ['SCS', 'SCS+OQ', 'auto'],
  Grid2D: ['SCS', 'SCS+OQ', 'auto'],
  Grid3D: ['SCS+OQ', 'auto'],
  Pipe: ['SCS', 'SCS+OQ', 'auto'],
  Concave: ['GF layered+OQ', 'GF layered', 'auto'],
  Cuberack: ['SCS+OQ', 'auto'],
};

const allSettings: readonly { label: string; options: CSGOptions }[] = [
  ...csgSettings,
  { label: 'auto+OQ', options: { algorithm: 'auto', depthComplexity: 'occlusion-query' } },
];

/** One case's figures on both backends. */
export interface RatioRun {
  readonly scene: string;
  readonly camera: string;
  readonly setting: string;
  readonly node: { median: number; frames: number; draws?: number; mismatch?: number; ran?: string };
  /** Per frame of a profiled run: every WebGL call counted and timed (wrappers included). */
  readonly profile: Record<'node' | 'chromium', CallSummary>;
  readonly chromium: {
    median: number;
    frames: number;
    draws?: readonly number[];
    saturated?: number;
    mismatch?: number;
    ran?: string;
  };
}

/** One backend's profiled frame: GL calls, the waits of readbacks and query results, and the whole frame, ms. */
export interface CallSummary {
  readonly frame: number;
  readonly calls: number;
  readonly readPixels: CallFigure;
  readonly queryResults: CallFigure;
  /** Every other call's time. */
  readonly otherMs: number;
}

function callSummary(p: { total: number; calls: Record<string, CallFigure> }, frames: number): CallSummary {
  const per = (f: CallFigure | undefined): CallFigure => ({
    calls: (f?.calls ?? 0) / frames,
    ms: (f?.ms ?? 0) / frames,
  });
  const all = Object.values(p.calls);
  const readPixels = per(p.calls.readPixels);
  const queryResults = per(p.calls.getQueryParameter);
  return {
    frame: p.total / frames,
    calls: all.reduce((a, f) => a + f.calls, 0) / frames,
    readPixels,
    queryResults,
    otherMs: all.reduce((a, f) => a + f.ms, 0) / frames - readPixels.ms - queryResults.ms,
  };
}

const profiledFrames = 3;

interface PreparedCase {
  readonly scene: string;
  readonly camera: string;
  /** The table's label: the setting's, marked where it shades in the transfer. */
  readonly setting: string;
  /** The CSG setting's own label and the shading (absent for grid-25). */
  readonly base?: string;
  readonly shading?: CsgShading;
  readonly node: {
    gl: WebGL2RenderingContext;
    frame: TimedFrame;
    figures?: () => { draws: number; ran: string };
    image(): Uint8Array;
  };
  readonly chromiumId: number;
  readonly ref?: ReturnType<typeof unionReference>;
  readonly release: () => void;
  nodeSamples: number[];
  chromium: RatioBlock;
}

const ranOf = (f: { algorithm: string; variant?: string; depthComplexity: string }) =>
  `${f.algorithm === 'goldfeather' ? 'GF' : 'SCS'}${f.variant === 'layered' ? ' layered' : ''}+${f.depthComplexity}`;

/** Runs the interleaved comparison and writes bench/results/csg-backend-ratio.{json,md}. */
export async function writeCsgBackendRatio(
  dir: string,
  options: {
    file: string;
    quick: boolean;
    scenes?: readonly string[];
    settings?: readonly string[];
    /** Only these shadings (default both: the EQUAL pass, and shading in the transfer). */
    shadings?: readonly CsgShading[];
    log: (line: string) => void;
  },
): Promise<string[]> {
  const { scenes, cameras } = loadOpenCSGScenes(options.file);
  const unknown = options.settings?.filter((l) => !allSettings.some((s) => s.label === l)) ?? [];
  if (unknown.length > 0)
    throw new Error(
      `unknown CSG setting ${unknown.join(', ')}; use one of ${allSettings.map((s) => s.label).join(', ')}`,
    );
  const size = 512;
  const rounds = options.quick ? 3 : 5;
  const framesPerBlock = 3;
  const warmup = 3;
  const load = [loadavg()[0]!];
  const started = performance.now();
  const device = createHeadlessDevice(size, size);
  const gridDevice = createHeadlessDevice(size, size);
  const frameOf = csgFrame(device);
  const browser = await openBenchPage('csg-ratio-page', 'csgRatio');
  const page = browser.page;
  const cases: PreparedCase[] = [];
  let renderer = '';
  try {
    renderer = await page.evaluate((n) => window.csgRatio.open(n), size);
    const grid = effectgraphFrame(gridDevice, benchScene('grid-25'));
    cases.push({
      scene: 'grid-25 (standard scene)',
      camera: '-',
      setting: '-',
      node: { gl: gridDevice.gl, frame: grid.frame, image: grid.image },
      chromiumId: await page.evaluate(() => window.csgRatio.standard('grid-25')),
      release: () => grid.dispose(),
      nodeSamples: [],
      chromium: { samples: [], draws: [], saturated: 0 },
    });
    const cameraNames = options.quick ? ['outside_rot0'] : ['outside_rot0', 'outside_rot30'];
    for (const [scene, products] of scenes) {
      if (options.scenes && !options.scenes.includes(scene)) continue;
      const labels = options.settings ?? ratioCandidates[scene] ?? ['auto'];
      for (const cameraName of cameraNames) {
        const cam = cameras.get(cameraName)!;
        const ref = unionReference(products, cam, size, size);
        options.log(`csg-ratio ${scene} ${cameraName}: reference traced in ${(ref.ms / 1000).toFixed(1)} s`);
        const gpu = products.map((p) => gpuPrimitives(device, p, cam));
        const data = toDataScene(`${scene} ${cameraName}`, products, cam, false);
        const timed = (options.shadings ?? csgShadings).flatMap((shading) =>
          labels.map((label) => ({ label, shading })),
        );
        timed.forEach(({ label, shading }, i) => {
          const s = allSettings.find((x) => x.label === label)!;
          const { frame, figures } = frameOf(gpu, s.options, shading);
          cases.push({
            scene,
            camera: cameraName,
            setting: shadedLabel(label, shading),
            shading,
            base: label,
            node: {
              gl: device.gl,
              frame,
              figures: () => {
                const f = figures();
                return { draws: f.draws, ran: ranOf(f) };
              },
              image: () => device.readPixels(),
            },
            chromiumId: 0,
            ref,
            // The primitives are shared by the scene's settings: the last one releases them.
            release: i === timed.length - 1 ? () => releasePrimitives(device.gl, gpu.flat()) : () => {},
            nodeSamples: [],
            chromium: { samples: [], draws: [], saturated: 0 },
          });
        });
        for (const c of cases.filter((x) => x.scene === scene && x.camera === cameraName)) {
          const s = allSettings.find((x) => x.label === c.base)!;
          (c as { chromiumId: number }).chromiumId = await page.evaluate(
            (d, o, shading) => window.csgRatio.csg(d, o, shading),
            data,
            s.options,
            c.shading ?? 'equal',
          );
        }
      }
    }
    // Warm-up: compiles, and lets the browser's query answers of identical earlier frames arrive.
    for (const c of cases) {
      timeFrames(c.node.frame, warmup);
      await page.evaluate((id, n) => window.csgRatio.block(id, n), c.chromiumId, warmup);
      options.log(`csg-ratio warm ${c.scene} ${c.camera} ${c.setting}`);
    }
    for (let r = 0; r < rounds; r++) {
      for (const c of cases) {
        const chromiumBlock = () =>
          page.evaluate((id, n) => window.csgRatio.block(id, n), c.chromiumId, framesPerBlock);
        let block: RatioBlock;
        if (r % 2 === 0) {
          c.nodeSamples.push(...timeFrames(c.node.frame, framesPerBlock));
          block = await chromiumBlock();
        } else {
          block = await chromiumBlock();
          c.nodeSamples.push(...timeFrames(c.node.frame, framesPerBlock));
        }
        c.chromium.samples.push(...block.samples);
        c.chromium.draws.push(...block.draws);
        c.chromium.saturated += block.saturated;
      }
      options.log(`csg-ratio round ${r + 1} of ${rounds} done, load ${loadavg()[0]!.toFixed(1)}`);
    }
    const runs: RatioRun[] = [];
    for (const c of cases) {
      // Each backend's image right after a frame of this case (the CSG cases share a canvas per backend).
      c.node.frame();
      const nodeImage = c.node.image();
      await page.evaluate((id) => window.csgRatio.block(id, 1), c.chromiumId);
      const wire: RatioImage = await page.evaluate((id) => window.csgRatio.image(id), c.chromiumId);
      const nodeFigures = c.node.figures?.();
      const nodeProfile = await profileCalls(c.node.gl, () => {
        for (let i = 0; i < profiledFrames; i++) c.node.frame();
      });
      const chromiumProfile = await page.evaluate(
        (id, n) => window.csgRatio.profile(id, n),
        c.chromiumId,
        profiledFrames,
      );
      const n = summarize(c.nodeSamples);
      const ch = summarize(c.chromium.samples);
      const nodeError = c.ref ? compare(nodeImage, c.ref) : undefined;
      const chromiumError = c.ref ? compare(new Uint8Array(Buffer.from(wire.image, 'base64')), c.ref) : undefined;
      runs.push({
        scene: c.scene,
        camera: c.camera,
        setting: c.setting,
        profile: {
          node: callSummary(nodeProfile, profiledFrames),
          chromium: callSummary(chromiumProfile, profiledFrames),
        },
        node: {
          median: n.median,
          frames: n.frames,
          ...(nodeFigures ? { draws: nodeFigures.draws, ran: nodeFigures.ran } : {}),
          ...(nodeError ? { mismatch: nodeError.mismatch } : {}),
        },
        chromium: {
          median: ch.median,
          frames: ch.frames,
          ...(wire.figures
            ? { draws: [...new Set(c.chromium.draws)], saturated: c.chromium.saturated, ran: ranOf(wire.figures) }
            : {}),
          ...(chromiumError ? { mismatch: chromiumError.mismatch } : {}),
        },
      });
      const last = runs[runs.length - 1]!;
      options.log(
        `csg-ratio ${c.scene} ${c.camera} ${c.setting}: node ${n.median.toFixed(1)} ms (${last.node.ran ?? ''}), chromium ${ch.median.toFixed(1)} ms (${last.chromium.ran ?? ''}) = ${(ch.median / n.median).toFixed(2)}×; mismatch ${fmtPct(last.node.mismatch)} / ${fmtPct(last.chromium.mismatch)}; saturated ${last.chromium.saturated ?? '-'}`,
      );
    }
    load.push(loadavg()[0]!);
    if (browser.problems.length > 0) throw new Error(`the ratio page reported: ${browser.problems.join('; ')}`);
    const markdown = ratioMarkdown(runs, load, (performance.now() - started) / 1000, renderer, rounds * framesPerBlock);
    options.log(`\n${markdown}`);
    const files: [string, string][] = [
      ['csg-backend-ratio.json', `${JSON.stringify({ size, renderer, load, runs }, null, 2)}\n`],
      ['csg-backend-ratio.md', `${markdown}\n`],
    ];
    mkdirSync(dir, { recursive: true });
    for (const [file, text] of files) writeFileSync(join(dir, file), text);
    return files.map(([file]) => join(dir, file));
  } finally {
    for (const c of cases) c.release();
    device.dispose();
    gridDevice.dispose();
    await browser.close();
  }
}

const fmtPct = (x: number | undefined) => (x === undefined ? '-' : `${(x * 100).toFixed(3)} %`);

function ratioMarkdown(runs: readonly RatioRun[], load: number[], seconds: number, renderer: string, frames: number) {
  const grid = runs[0]!;
  const gridRatio = grid.chromium.median / grid.node.median;
  const lines = [
    `# Chromium (${renderer}) / headless-gl, interleaved, 512² (load ${load.map((l) => l.toFixed(1)).join(' → ')}, ${seconds.toFixed(0)} s, ${frames} frames per case and backend)`,
    '',
    `grid-25 (standard scene): headless-gl ${grid.node.median.toFixed(1)} ms, Chromium ${grid.chromium.median.toFixed(1)} ms, ratio **${gridRatio.toFixed(2)}**`,
    '',
    '| scene | camera | headless-gl best (ms) | Chromium best (ms) | Chromium / headless-gl | ÷ grid-25 ratio |',
    '| --- | --- | --- | --- | ---: | ---: |',
  ];
  const groups = new Map<string, RatioRun[]>();
  for (const r of runs.slice(1)) {
    const key = `${r.scene}|${r.camera}`;
    groups.set(key, [...(groups.get(key) ?? []), r]);
  }
  for (const [key, group] of groups) {
    const [scene, camera] = key.split('|') as [string, string];
    const bestNode = group.reduce((a, b) => (b.node.median < a.node.median ? b : a));
    const bestChromium = group.reduce((a, b) => (b.chromium.median < a.chromium.median ? b : a));
    const ratio = bestChromium.chromium.median / bestNode.node.median;
    lines.push(
      `| ${scene} | ${camera} | ${bestNode.setting}: ${bestNode.node.median.toFixed(1)} | ${bestChromium.setting}: ${bestChromium.chromium.median.toFixed(1)} | ${ratio.toFixed(2)} | ${(ratio / gridRatio).toFixed(2)} |`,
    );
  }
  lines.push(
    '',
    '| scene | camera | setting | headless-gl ms (ran, draws) | Chromium ms (ran, draws per frame) | ratio | saturated frames | mismatch headless-gl / Chromium |',
    '| --- | --- | --- | --- | --- | ---: | ---: | --- |',
  );
  for (const r of runs.slice(1)) {
    lines.push(
      `| ${r.scene} | ${r.camera} | ${r.setting} | ${r.node.median.toFixed(1)} (${r.node.ran}, ${r.node.draws}) | ${r.chromium.median.toFixed(1)} (${r.chromium.ran}, ${r.chromium.draws?.join('/')}) | ${(r.chromium.median / r.node.median).toFixed(2)} | ${r.chromium.saturated} | ${fmtPct(r.node.mismatch)} / ${fmtPct(r.chromium.mismatch)} |`,
    );
  }
  const fmt = (p: CallSummary) =>
    `${p.frame.toFixed(1)} | ${p.calls.toFixed(0)} | ${p.readPixels.calls.toFixed(1)}: ${p.readPixels.ms.toFixed(1)} | ${p.queryResults.calls.toFixed(0)}: ${p.queryResults.ms.toFixed(1)} | ${p.otherMs.toFixed(1)}`;
  lines.push(
    '',
    `Every WebGL call counted and timed, per frame (${profiledFrames} frames; wrappers included):`,
    '',
    '| scene | camera | setting | backend | frame ms | GL calls | readPixels: ms | query results: ms | other calls ms |',
    '| --- | --- | --- | --- | ---: | ---: | ---: | ---: | ---: |',
  );
  for (const r of runs) {
    for (const b of ['node', 'chromium'] as const)
      lines.push(`| ${r.scene} | ${r.camera} | ${r.setting} | ${b} | ${fmt(r.profile[b])} |`);
  }
  return lines.join('\n');
}
