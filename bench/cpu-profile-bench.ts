/**
 * `bench --cpu-profile`: where effectgraph's `render()` spends its CPU time in
 * Chromium. Times render() against three.js's in one page (medians of the calls), then
 * takes a V8 CPU profile (CDP `Profiler`) of effectgraph's frames alone and lists the
 * functions by self time, as shares of the samples outside the 1-pixel readback. Writes bench/results/cpu-profile.md and the raw
 * `.cpuprofile` (Chrome DevTools opens it).
 */
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { openBenchPage } from './bench-page.js';

interface ProfileNode {
  id: number;
  callFrame: { functionName: string; url: string; lineNumber: number };
  hitCount?: number;
  children?: number[];
}

interface CpuProfile {
  nodes: ProfileNode[];
  startTime: number;
  endTime: number;
}

function median(values: readonly number[]): number {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)] ?? Number.NaN;
}

/** Samples that are not render(): the readback waiting for the GPU, idle time, the engine itself. */
const outsideRender = new Set(['readPixels', '(idle)', '(program)']);

/** The functions with the most self time: name, file:line, share of the samples spent issuing frames. */
function selfTimes(profile: CpuProfile, top: number): { name: string; where: string; share: number }[] {
  const byFunction = new Map<string, { name: string; where: string; hits: number }>();
  let total = 0;
  for (const node of profile.nodes) {
    if (outsideRender.has(node.callFrame.functionName)) continue;
    const hits = node.hitCount ?? 0;
    total += hits;
    const { functionName, url, lineNumber } = node.callFrame;
    const where = `${url.split('/').pop() ?? url}:${lineNumber + 1}`;
    const key = `${functionName}@${where}`;
    const entry = byFunction.get(key) ?? { name: functionName || '(anonymous)', where, hits: 0 };
    entry.hits += hits;
    byFunction.set(key, entry);
  }
  return [...byFunction.values()]
    .sort((a, b) => b.hits - a.hits)
    .slice(0, top)
    .map((e) => ({ name: e.name, where: e.where, share: e.hits / Math.max(1, total) }));
}

/** Runs the CPU profile of `scenes` and writes its report into `resultsDir`. */
export async function writeCpuProfileBench(
  resultsDir: string,
  options: { scenes: readonly string[]; quick: boolean; log: (line: string) => void },
): Promise<string[]> {
  const { page, version, close } = await openBenchPage('cpu-profile-page', 'cpuProfile');
  const lines = [`# render() CPU in Chromium (${version})`, ''];
  const files: string[] = [];
  const frames = options.quick ? 20 : 100;
  try {
    const session = await page.createCDPSession();
    await session.send('Profiler.enable');
    await session.send('Profiler.setSamplingInterval', { interval: 100 });
    lines.push(
      '| scene | effectgraph render() median ms | three.js render() median ms | ratio |',
      '|---|---:|---:|---:|',
    );
    const tables: string[] = [];
    for (const scene of options.scenes) {
      const timings: Record<string, number> = {};
      // Interleaved rounds so that a slow phase of the shared machine hits both alike.
      const samples: Record<string, number[]> = { effectgraph: [], three: [] };
      for (let round = 0; round < 3; round++)
        for (const renderer of ['effectgraph', 'three'] as const) {
          const timing = await page.evaluate(
            (s, r, f) => window.cpuProfile.time(s, r, 5, f),
            scene,
            renderer,
            Math.ceil(frames / 3),
          );
          samples[renderer]!.push(...timing.samples);
        }
      for (const r of ['effectgraph', 'three']) timings[r] = median(samples[r]!);
      lines.push(
        `| ${scene} | ${timings.effectgraph!.toFixed(2)} | ${timings.three!.toFixed(2)} | ${(timings.effectgraph! / timings.three!).toFixed(2)}× |`,
      );
      options.log(
        `cpu-profile ${scene}: effectgraph ${timings.effectgraph!.toFixed(2)} ms, three.js ${timings.three!.toFixed(2)} ms`,
      );
      await session.send('Profiler.start');
      await page.evaluate((s, f) => window.cpuProfile.time(s, 'effectgraph', 5, f), scene, frames);
      const { profile } = (await session.send('Profiler.stop')) as unknown as { profile: CpuProfile };
      const file = join(resultsDir, `cpu-profile-${scene}.cpuprofile`);
      writeFileSync(file, JSON.stringify(profile));
      files.push(file);
      tables.push(`## effectgraph, ${scene}: self time`, '', '| function | where | share |', '|---|---|---:|');
      for (const row of selfTimes(profile, 25))
        tables.push(`| ${row.name} | ${row.where} | ${(row.share * 100).toFixed(1)} % |`);
      tables.push('');
    }
    lines.push('', ...tables);
  } finally {
    await close();
  }
  const report = join(resultsDir, 'cpu-profile.md');
  writeFileSync(report, `${lines.join('\n')}\n`);
  return [report, ...files];
}
