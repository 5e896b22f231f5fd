/**
 * The PBR benchmark (`node bench/run.mjs --pbr`): the grid of spheres of
 * bench/pbr-scenes.ts shaded Blinn-Phong and `PBRShading` by effectgraph and
 * `MeshStandardMaterial` by three.js, without and with an environment light, the three
 * interleaved in one Chromium session (bench/pbr-page.ts); effectgraph's two shadings
 * also interleaved on headless-gl. Reports medians, PBR / Blinn-Phong and
 * effectgraph PBR / three.js, and the RMSE between effectgraph's PBR image and
 * three.js's; writes bench/results/pbr.{json,md} and each last frame as pbr-*.png.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join } from 'node:path';
import { createHeadlessDevice } from '../src/node.js';
import { Renderer } from '../src/index.js';
import { measureDifference, writePng, type Image } from '../test/helpers/image-compare.js';
import { openBenchPage } from './bench-page.js';
import { quartiles, timeInterleaved } from './frame-timer.js';
import type { PbrRenderer, PbrRequest } from './pbr-page.js';
import { effectgraphPbrScene, type PbrShadingKind } from './pbr-scenes.js';

/** One backend and environment setting: frame times per renderer. */
interface PbrRun {
  readonly backend: 'chromium' | 'node';
  readonly environment: boolean;
  readonly samples: Partial<Record<PbrRenderer, number[]>>;
  /** RMSE (0..255) of effectgraph's PBR image against three.js's, over all pixels and over the spheres' pixels. */
  readonly rmse?: { all: number; spheres: number; max: number };
  readonly load: readonly [number, number];
}

/** Everything one run measured. */
export interface PbrResults {
  readonly date: string;
  readonly renderer: string;
  readonly runs: readonly PbrRun[];
  readonly seconds: number;
}

const SIZE = 512;

function image(base64: string): Image {
  return { width: SIZE, height: SIZE, data: new Uint8Array(Buffer.from(base64, 'base64')) };
}

/** RMSE over the pixels where either image is not the background (its corner pixel). */
function sphereRmse(a: Image, b: Image): number {
  const bg = [a.data[0]!, a.data[1]!, a.data[2]!];
  let sum = 0;
  let count = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const covered = [0, 1, 2].some((c) => a.data[i + c] !== bg[c] || b.data[i + c] !== bg[c]);
    if (!covered) continue;
    for (let c = 0; c < 3; c++) sum += (a.data[i + c]! - b.data[i + c]!) ** 2;
    count += 3;
  }
  return Math.sqrt(sum / Math.max(count, 1));
}

/** effectgraph's two shadings interleaved on headless-gl. */
function timeNode(environment: boolean, options: Omit<PbrRequest, 'environment' | 'size'>, dir: string): PbrRun {
  const before = loadavg()[0]!;
  const runs = (['blinn-phong', 'pbr'] as const).map((shading: PbrShadingKind) => {
    const device = createHeadlessDevice(SIZE, SIZE);
    const renderer = new Renderer(device);
    const { scene, camera } = effectgraphPbrScene(shading, environment);
    const pixel = new Uint8Array(4);
    return {
      shading,
      frame: () => {
        renderer.render(scene, camera);
        device.gl.readPixels(0, 0, 1, 1, device.gl.RGBA, device.gl.UNSIGNED_BYTE, pixel);
      },
      image: () => {
        renderer.render(scene, camera);
        return device.readPixels();
      },
      dispose: () => {
        renderer.dispose();
        device.dispose();
      },
    };
  });
  try {
    const samples = timeInterleaved(
      { 'blinn-phong': runs[0]!.frame, pbr: runs[1]!.frame },
      { ...options, rotate: true },
    );
    for (const r of runs)
      writePng(join(dir, `pbr-node-${environment ? 'env' : 'lights'}-${r.shading}.png`), {
        width: SIZE,
        height: SIZE,
        data: r.image(),
      });
    return { backend: 'node', environment, samples, load: [before, loadavg()[0]!] };
  } finally {
    for (const r of runs) r.dispose();
  }
}

/** Runs the benchmark. */
export async function runPbrBench(options: {
  quick: boolean;
  backends: readonly ('node' | 'chromium')[];
  dir: string;
  log: (line: string) => void;
}): Promise<PbrResults> {
  const started = Date.now();
  const timing = {
    warmup: options.quick ? 2 : 5,
    rounds: options.quick ? 3 : 8,
    framesPerRound: options.quick ? 3 : 5,
  };
  const runs: PbrRun[] = [];
  let renderer = 'headless-gl only';
  if (options.backends.includes('chromium')) {
    const { page, version, close } = await openBenchPage('pbr-page', 'pbrBench');
    try {
      renderer = `${await page.evaluate(() => window.pbrBench.info())}; ${version}`;
      for (const environment of [false, true]) {
        const request: PbrRequest = { environment, size: SIZE, ...timing };
        const before = loadavg()[0]!;
        const { samples, frames } = await page.evaluate((r) => window.pbrBench.time(r), request);
        for (const who of ['blinn-phong', 'pbr', 'three'] as const)
          writePng(join(options.dir, `pbr-chromium-${environment ? 'env' : 'lights'}-${who}.png`), image(frames[who]));
        const ours = image(frames.pbr);
        const theirs = image(frames.three);
        const d = measureDifference(ours, theirs);
        const run: PbrRun = {
          backend: 'chromium',
          environment,
          samples,
          rmse: { all: d.rmse, spheres: sphereRmse(ours, theirs), max: d.maxError },
          load: [before, loadavg()[0]!],
        };
        runs.push(run);
        options.log(`pbr: ${row(run).join(' | ')}`);
      }
    } finally {
      await close();
    }
  }
  if (options.backends.includes('node'))
    for (const environment of [false, true]) {
      const run = timeNode(environment, timing, options.dir);
      runs.push(run);
      options.log(`pbr: ${row(run).join(' | ')}`);
    }
  return { date: new Date().toISOString(), renderer, runs, seconds: (Date.now() - started) / 1000 };
}

function ms(samples: readonly number[] | undefined): string {
  if (!samples) return '—';
  const q = quartiles(samples);
  return `${q.median.toFixed(1)} (${q.q1.toFixed(1)}–${q.q3.toFixed(1)})`;
}

function ratio(a: readonly number[] | undefined, b: readonly number[] | undefined): string {
  return a && b ? (quartiles(a).median / quartiles(b).median).toFixed(2) : '—';
}

function row(run: PbrRun): string[] {
  const s = run.samples;
  return [
    run.backend,
    run.environment ? 'sun + point + environment' : 'sun + point',
    ratio(s.pbr, s.three),
    ratio(s.pbr, s['blinn-phong']),
    ms(s['blinn-phong']),
    ms(s.pbr),
    ms(s.three),
    run.rmse ? `${run.rmse.spheres.toFixed(1)} (all ${run.rmse.all.toFixed(1)}, max ${run.rmse.max})` : '—',
    `${run.load[0].toFixed(1)} → ${run.load[1].toFixed(1)}`,
  ];
}

/** The results as Markdown: ratios first. */
export function pbrMarkdown(results: PbrResults): string {
  const header = [
    'backend',
    'lights',
    'PBR / three.js',
    'PBR / Blinn-Phong',
    'Blinn-Phong ms (q1–q3)',
    'PBR ms (q1–q3)',
    'three.js ms (q1–q3)',
    'RMSE PBR vs three.js, spheres /255',
    'load',
  ];
  return [
    '# PBR benchmark',
    '',
    `${results.date}, ${results.renderer}. 25 spheres (≈ 58k triangles), metallic 0–1 across, roughness 0.1–0.9 up, 512² frames; effectgraph Blinn-Phong and PBRShading against three.js MeshStandardMaterial (PMREM of the same sky with an environment), median frame times of interleaved rounds, a frame ending with a 1-pixel readback. three.js runs in Chromium only.`,
    '',
    `| ${header.join(' | ')} |`,
    `|${header.map(() => '---').join('|')}|`,
    ...results.runs.map((run) => `| ${row(run).join(' | ')} |`),
    '',
  ].join('\n');
}

/** Runs the benchmark and writes bench/results/pbr.{json,md}. */
export async function writePbrBench(
  dir: string,
  options: { quick: boolean; backends: readonly ('node' | 'chromium')[]; log: (line: string) => void },
): Promise<string[]> {
  mkdirSync(dir, { recursive: true });
  const results = await runPbrBench({ ...options, dir });
  const files: [string, string][] = [
    ['pbr.json', `${JSON.stringify(results, null, 2)}\n`],
    ['pbr.md', `${pbrMarkdown(results)}\n`],
  ];
  for (const [file, text] of files) writeFileSync(join(dir, file), text);
  options.log(`pbr: done in ${results.seconds.toFixed(0)} s`);
  return files.map(([file]) => join(dir, file));
}
