/**
 * The skinning benchmark (`npm run bench -- --skinning`): N skinned, animated bars
 * with a shadow map re-rendered every frame, effectgraph against three.js
 * (SkinnedMesh + AnimationMixer) in one Chromium session (bench/skinning-page.ts),
 * interleaved so that the shared machine's slow phases hit both. Reports medians and
 * effectgraph / three.js per N, with the load average; writes bench/results/skinning.{json,md} and
 * the last frame of each library per N as skinning-N-{effectgraph,three}.png, to compare by eye.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join } from 'node:path';
import { openBenchPage } from './bench-page.js';
import { writePng } from '../test/helpers/image-compare.js';
import { quartiles } from './frame-timer.js';
import type { SkinningRequest, SkinningResult } from './skinning-page.js';

/** One N: the request and what the page measured. */
interface SkinningRun {
  readonly request: SkinningRequest;
  readonly result: Omit<SkinningResult, 'frames'>;
  readonly load: readonly [number, number];
}

/** Everything one run measured. */
export interface SkinningResults {
  readonly date: string;
  readonly renderer: string;
  readonly runs: readonly SkinningRun[];
  readonly seconds: number;
}

/** Runs the benchmark: 4, 16 and 64 bars (--quick: 4 and 16). */
export async function runSkinningBench(options: {
  quick: boolean;
  /** Where the frames are written. */
  dir: string;
  log: (line: string) => void;
}): Promise<SkinningResults> {
  const started = Date.now();
  const { page, version, close } = await openBenchPage('skinning-page', 'skinningBench');
  try {
    const renderer = `${await page.evaluate(() => window.skinningBench.info())}; ${version}`;
    const runs: SkinningRun[] = [];
    for (const count of options.quick ? [4, 16] : [4, 16, 64]) {
      const request: SkinningRequest = {
        count,
        size: 512,
        mapSize: 1024,
        warmup: 10,
        rounds: options.quick ? 4 : 8,
        framesPerRound: 8,
      };
      const before = loadavg()[0]!;
      const result = await page.evaluate((r) => window.skinningBench.time(r), request);
      const { frames, ...figures } = result;
      for (const who of ['effectgraph', 'three'] as const)
        writePng(join(options.dir, `skinning-${count}-${who}.png`), {
          width: request.size,
          height: request.size,
          data: new Uint8Array(Buffer.from(frames[who], 'base64')),
        });
      const run: SkinningRun = { request, result: figures, load: [before, loadavg()[0]!] };
      runs.push(run);
      options.log(`skinning: ${count} bars: ${row(run).join(' | ')}`);
    }
    return { date: new Date().toISOString(), renderer, runs, seconds: (Date.now() - started) / 1000 };
  } finally {
    await close();
  }
}

function row(run: SkinningRun): string[] {
  const e = quartiles(run.result.samples.effectgraph),
    t = quartiles(run.result.samples.three);
  return [
    String(run.request.count),
    (e.median / t.median).toFixed(2),
    `${e.median.toFixed(1)} (${e.q1.toFixed(1)}–${e.q3.toFixed(1)})`,
    `${t.median.toFixed(1)} (${t.q1.toFixed(1)}–${t.q3.toFixed(1)})`,
    `${run.result.drawCalls.effectgraph} / ${run.result.drawCalls.three}`,
    `${run.load[0].toFixed(1)} → ${run.load[1].toFixed(1)}`,
  ];
}

/** The results as Markdown: ratios first. */
export function skinningMarkdown(results: SkinningResults): string {
  const header = ['bars', 'effectgraph / three.js', 'effectgraph ms (q1–q3)', 'three.js ms (q1–q3)', 'draws', 'load'];
  return [
    '# Skinning benchmark',
    '',
    `${results.date}, ${results.renderer}. Each bar: 272 vertices, 8 joints, 4 influences per vertex, its joints swinging on a LINEAR clip; a 1024² shadow map re-rendered every frame (the bars move), 512² frames; median frame times of interleaved rounds in one Chromium session, a frame ending with a 1-pixel readback.`,
    '',
    `| ${header.join(' | ')} |`,
    `|${header.map(() => '---').join('|')}|`,
    ...results.runs.map((run) => `| ${row(run).join(' | ')} |`),
    '',
  ].join('\n');
}

/** Runs the benchmark and writes bench/results/skinning.{json,md}. */
export async function writeSkinningBench(
  dir: string,
  options: { quick: boolean; log: (line: string) => void },
): Promise<string[]> {
  mkdirSync(dir, { recursive: true });
  const results = await runSkinningBench({ ...options, dir });
  mkdirSync(dir, { recursive: true });
  const files: [string, string][] = [
    ['skinning.json', `${JSON.stringify(results, null, 2)}\n`],
    ['skinning.md', `${skinningMarkdown(results)}\n`],
  ];
  for (const [file, text] of files) writeFileSync(join(dir, file), text);
  options.log(`skinning: done in ${results.seconds.toFixed(0)} s`);
  return files.map(([file]) => join(dir, file));
}
