/**
 * The A/B profile of the PBR program (`node bench/run.mjs --pbr --profile`, `--variant
 * NAME` to pick variants besides the shipped program and three.js): the variants of
 * bench/pbr-profile-variants.ts timed interleaved in one Chromium session, without and
 * with the environment light, then effectgraph's variants on headless-gl (`--backend`
 * picks one). Writes bench/results/pbr-profile.{json,md} and the two
 * libraries' fragment shaders as pbr-effectgraph.frag and pbr-three.frag.
 */
import { mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join } from 'node:path';
import { createHeadlessDevice } from '../src/node.js';
import { Renderer } from '../src/index.js';
import { openBenchPage } from './bench-page.js';
import { quartiles, timeInterleaved } from './frame-timer.js';
import type { Page } from 'puppeteer-core';
import type { PbrProfileRequest } from './pbr-page.js';
import { checkStorageSwapped, instrumentShaderSource, pbrProfileVariants } from './pbr-profile-variants.js';
import { effectgraphPbrScene } from './pbr-scenes.js';

const SIZE = 512;

/** One variant's figures in one run. */
interface PbrProfileRow {
  readonly backend: 'chromium' | 'node';
  readonly environment: boolean;
  readonly variant: string;
  readonly changes: string;
  readonly median: number;
  readonly q1: number;
  readonly q3: number;
  /** Median over the shipped PBR program's. */
  readonly ofPbr: number;
  /** Median over three.js's. */
  readonly ofThree: number;
  /** Chromium only: the median CPU time per frame of its processes (SwiftShader draws in them), ms; and its ratios. */
  readonly cpu?: number;
  readonly cpuOfPbr?: number;
  readonly cpuOfThree?: number;
  /** RMSE (0..255) of its last frame against the shipped program's, over all pixels; and the largest channel error. */
  readonly rmse: number;
  readonly max: number;
}

function difference(a: Uint8Array, b: Uint8Array): { rmse: number; max: number } {
  let sum = 0;
  let max = 0;
  let count = 0;
  for (let i = 0; i < a.length; i++) {
    if (i % 4 === 3) continue;
    const d = a[i]! - b[i]!;
    sum += d * d;
    max = Math.max(max, Math.abs(d));
    count++;
  }
  return { rmse: Math.sqrt(sum / count), max };
}

/** The ticks of /proc/PID/stat (USER_HZ, 100 on Linux), ms. */
const TICK_MS = 10;

/**
 * utime + stime of `root` and every process below it, ms: at load, the work a frame
 * costs does not depend on how long the page waited for a core, as its wall time does.
 */
function treeCpuMs(root: number): number {
  const parent = new Map<number, number>();
  const ticks = new Map<number, number>();
  for (const entry of readdirSync('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    let stat: string;
    try {
      stat = readFileSync(`/proc/${entry}/stat`, 'utf8');
    } catch {
      continue;
    }
    // The command name may hold spaces: fields count from the last ')'.
    const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
    parent.set(Number(entry), Number(fields[1]));
    ticks.set(Number(entry), Number(fields[11]) + Number(fields[12]));
  }
  let sum = 0;
  for (const [pid, t] of ticks) {
    for (let p: number | undefined = pid; p !== undefined && p > 1; p = parent.get(p))
      if (p === root) {
        sum += t;
        break;
      }
  }
  return sum * TICK_MS;
}

/**
 * The variants of `request` in batches driven from here, interleaved and rotated: per
 * frame, the batch's wall time in the page and the CPU time of Chromium's processes.
 */
async function profileChromiumBatches(
  page: Page,
  browserPid: number,
  request: PbrProfileRequest,
): Promise<{
  samples: Record<string, number[]>;
  cpu: Record<string, number[]>;
  frames: Record<string, string>;
  sources: { effectgraph: string; three: string };
}> {
  const names = await page.evaluate((r) => window.pbrBench.openBatches(r), request);
  const samples: Record<string, number[]> = Object.fromEntries(names.map((n) => [n, []]));
  const cpu: Record<string, number[]> = Object.fromEntries(names.map((n) => [n, []]));
  for (const n of names) await page.evaluate((v, f) => window.pbrBench.batch(v, f), n, request.warmup);
  for (let r = 0; r < request.rounds; r++) {
    const start = r % names.length;
    for (const n of [...names.slice(start), ...names.slice(0, start)]) {
      const before = treeCpuMs(browserPid);
      const wall = await page.evaluate((v, f) => window.pbrBench.batch(v, f), n, request.framesPerRound);
      cpu[n]!.push((treeCpuMs(browserPid) - before) / request.framesPerRound);
      samples[n]!.push(wall / request.framesPerRound);
    }
  }
  const rest = await page.evaluate(() => window.pbrBench.closeBatches());
  return { samples, cpu, ...rest };
}

/** effectgraph's variants of `request` interleaved on headless-gl: frame times and last frames (base64). */
function profileNode(request: PbrProfileRequest): {
  samples: Record<string, number[]>;
  frames: Record<string, string>;
} {
  const runs = pbrProfileVariants
    .filter((v) => v.renderer !== 'three' && request.variants.includes(v.name))
    .filter((v) => v.environment === 'both' || (v.environment === 'with') === request.environment)
    .map((v) => {
      const device = createHeadlessDevice(SIZE, SIZE);
      const { storageSwaps } = instrumentShaderSource(device.gl, v.edits, v.name, v.storage);
      const renderer = new Renderer(device);
      const { scene, camera } = effectgraphPbrScene(v.renderer === 'pbr' ? 'pbr' : 'blinn-phong', request.environment);
      return { variant: v, name: v.name, device, renderer, scene, camera, storageSwaps };
    });
  try {
    const samples = timeInterleaved(
      Object.fromEntries(
        runs.map((r) => [
          r.name,
          () => {
            r.renderer.render(r.scene, r.camera);
            r.device.readPixels(0, 0, 1, 1);
          },
        ]),
      ),
      { warmup: request.warmup, rounds: request.rounds, framesPerRound: request.framesPerRound, rotate: true },
    );
    const frames = Object.fromEntries(
      runs.map((r) => {
        r.renderer.render(r.scene, r.camera);
        checkStorageSwapped(r.variant, r.storageSwaps());
        return [r.name, Buffer.from(r.device.readPixels()).toString('base64')];
      }),
    );
    return { samples, frames };
  } finally {
    for (const r of runs) {
      r.renderer.dispose();
      r.device.dispose();
    }
  }
}

/** Runs the profile and writes its files; returns their paths. */
export async function writePbrProfileBench(
  dir: string,
  options: {
    quick: boolean;
    backends: readonly ('node' | 'chromium')[];
    variants?: readonly string[];
    log: (line: string) => void;
  },
): Promise<string[]> {
  mkdirSync(dir, { recursive: true });
  const names = pbrProfileVariants
    .map((v) => v.name)
    .filter((n) => n === 'pbr' || n === 'three' || !options.variants || options.variants.includes(n));
  for (const n of options.variants ?? [])
    if (!names.includes(n))
      throw new Error(`unknown --variant "${n}"; known: ${pbrProfileVariants.map((v) => v.name).join(', ')}`);
  const rows: PbrProfileRow[] = [];
  const loads: number[] = [loadavg()[0]!];
  const started = Date.now();
  const files: string[] = [];
  let renderer = 'headless-gl only';
  const request = (environment: boolean): PbrProfileRequest => ({
    environment,
    size: SIZE,
    warmup: options.quick ? 2 : 4,
    rounds: options.quick ? 3 : 8,
    // Six frames a batch: CPU time comes in 10 ms ticks.
    framesPerRound: options.quick ? 2 : 6,
    variants: names,
  });
  const record = (
    backend: 'chromium' | 'node',
    environment: boolean,
    result: { samples: Record<string, number[]>; frames: Record<string, string>; cpu?: Record<string, number[]> },
  ) => {
    loads.push(loadavg()[0]!);
    const median = (name: string) => quartiles(result.samples[name]!).median;
    const cpuMedian = (name: string) => (result.cpu ? quartiles(result.cpu[name]!).median : Number.NaN);
    const pixels = (name: string) => new Uint8Array(Buffer.from(result.frames[name]!, 'base64'));
    for (const name of Object.keys(result.samples)) {
      const q = quartiles(result.samples[name]!);
      const d = difference(pixels(name), pixels('pbr'));
      const row: PbrProfileRow = {
        backend,
        environment,
        variant: name,
        changes: pbrProfileVariants.find((v) => v.name === name)!.changes,
        median: q.median,
        q1: q.q1,
        q3: q.q3,
        ofPbr: q.median / median('pbr'),
        ofThree: result.samples.three ? q.median / median('three') : Number.NaN,
        rmse: d.rmse,
        max: d.max,
        ...(result.cpu
          ? {
              cpu: cpuMedian(name),
              cpuOfPbr: cpuMedian(name) / cpuMedian('pbr'),
              cpuOfThree: result.cpu.three ? cpuMedian(name) / cpuMedian('three') : Number.NaN,
            }
          : {}),
      };
      rows.push(row);
      const cpuText =
        row.cpu === undefined
          ? ''
          : `; CPU ${row.cpu.toFixed(1)} ms, ×${row.cpuOfPbr!.toFixed(2)} of pbr, ×${row.cpuOfThree!.toFixed(2)} of three`;
      options.log(
        `pbr-profile: ${backend} ${environment ? 'env' : 'lights'} ${name}: ${q.median.toFixed(1)} ms, ×${row.ofPbr.toFixed(2)} of pbr, ${Number.isNaN(row.ofThree) ? 'no three.js' : `×${row.ofThree.toFixed(2)} of three`}${cpuText}, rmse ${d.rmse.toFixed(2)} (max ${d.max})`,
      );
    }
  };
  if (options.backends.includes('chromium')) {
    const { page, version, close } = await openBenchPage('pbr-page', 'pbrBench');
    try {
      renderer = `${await page.evaluate(() => window.pbrBench.info())}; ${version}`;
      for (const environment of [false, true]) {
        const pid = page.browser().process()?.pid;
        if (pid === undefined) throw new Error('PBR profile: Chromium has no process id to count CPU time by');
        const result = await profileChromiumBatches(page, pid, request(environment));
        record('chromium', environment, result);
        const suffix = environment ? '-env' : '';
        for (const [who, source] of Object.entries(result.sources)) {
          const file = join(dir, `pbr-${who}${suffix}.frag`);
          writeFileSync(file, source);
          files.push(file);
        }
      }
    } finally {
      await close();
    }
  }
  if (options.backends.includes('node'))
    for (const environment of [false, true]) record('node', environment, profileNode(request(environment)));
  const header = [
    'backend',
    'lights',
    'variant',
    'changes',
    'median ms (q1–q3)',
    '× shipped PBR',
    '× three.js',
    'CPU ms / frame (Chromium)',
    'CPU × shipped PBR',
    'CPU × three.js',
    'RMSE vs PBR /255 (max)',
  ];
  const md = [
    '# PBR program profile',
    '',
    `${new Date().toISOString()}, ${renderer}; load ${loads.map((l) => l.toFixed(1)).join(' → ')}; ${((Date.now() - started) / 1000).toFixed(0)} s. The PBR benchmark's 25 spheres, 512², variants interleaved in one Chromium session, in batches of frames driven from Node (wall time in the page; CPU time of Chromium's processes from /proc, 10 ms ticks).`,
    '',
    `| ${header.join(' | ')} |`,
    `|${header.map(() => '---').join('|')}|`,
    ...rows.map(
      (r) =>
        `| ${r.backend} | ${r.environment ? 'sun + point + environment' : 'sun + point'} | ${r.variant} | ${r.changes} | ${r.median.toFixed(1)} (${r.q1.toFixed(1)}–${r.q3.toFixed(1)}) | ${r.ofPbr.toFixed(2)} | ${Number.isNaN(r.ofThree) ? '—' : r.ofThree.toFixed(2)} | ${r.cpu?.toFixed(1) ?? '—'} | ${r.cpuOfPbr?.toFixed(2) ?? '—'} | ${r.cpuOfThree === undefined || Number.isNaN(r.cpuOfThree) ? '—' : r.cpuOfThree.toFixed(2)} | ${r.rmse.toFixed(2)} (${r.max}) |`,
    ),
    '',
  ].join('\n');
  const json = join(dir, 'pbr-profile.json');
  const markdown = join(dir, 'pbr-profile.md');
  writeFileSync(json, `${JSON.stringify({ renderer, loads, rows }, null, 2)}\n`);
  writeFileSync(markdown, `${md}\n`);
  return [json, markdown, ...files];
}
