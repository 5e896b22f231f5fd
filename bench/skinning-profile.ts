/**
 * Where the skinning benchmark's frame goes (`xvfb-run -a node --import tsx
 * bench/skinning-profile.ts [N] [--cpu] [--rigid]`): the median of each phase of a
 * frame — the animation update, render() issuing the draws, the 1-pixel readback that
 * waits for the GPU — for effectgraph and three.js interleaved in one Chromium page
 * (bench/skinning-profile-page.ts); `--rigid` draws the bars without their skins (the
 * A/B of skinning itself); `--cpu` adds a V8 CPU profile of effectgraph's frames
 * (bench/results/skinning-N.cpuprofile) and lists functions by inclusive and self time.
 */
import { writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { openBenchPage } from './bench-page.js';

interface ProfileNode {
  id: number;
  callFrame: { functionName: string; url: string; lineNumber: number };
  hitCount?: number;
  children?: number[];
}
interface Profile {
  nodes: ProfileNode[];
}

const count = Number(process.argv[2] ?? 64);
const doProfile = process.argv.includes('--cpu');
const { page, close } = await openBenchPage('skinning-profile-page', 'skinningProfile');
try {
  const request = {
    count,
    size: 512,
    mapSize: 1024,
    warmup: 10,
    rounds: 6,
    framesPerRound: 6,
    rigid: process.argv.includes('--rigid'),
  };
  const l0 = loadavg()[0];
  const r = await page.evaluate((q) => window.skinningProfile.phases(q), request);
  console.log(`load ${l0.toFixed(1)} -> ${loadavg()[0].toFixed(1)}`);
  console.log(JSON.stringify(r.times), r.draws);
  console.log(r.explain);
  if (doProfile) {
    const session = await page.createCDPSession();
    await session.send('Profiler.enable');
    await session.send('Profiler.setSamplingInterval', { interval: 100 });
    await session.send('Profiler.start');
    await page.evaluate((q) => window.skinningProfile.run(q, 60), request);
    const { profile } = (await session.send('Profiler.stop')) as unknown as { profile: Profile };
    writeFileSync(`bench/results/skinning-${count}.cpuprofile`, JSON.stringify(profile));
    const self = new Map<string, number>();
    let total = 0;
    for (const n of profile.nodes) {
      const h = n.hitCount ?? 0;
      total += h;
      const k = `${n.callFrame.functionName || '(anon)'} ${n.callFrame.url.split('/').pop()}:${n.callFrame.lineNumber + 1}`;
      self.set(k, (self.get(k) ?? 0) + h);
    }
    const byId = new Map(profile.nodes.map((n: ProfileNode) => [n.id, n]));
    const incl = new Map<string, number>();
    const key = (n: ProfileNode) =>
      `${n.callFrame.functionName || '(anon)'} ${n.callFrame.url.split('/').pop()}:${n.callFrame.lineNumber + 1}`;
    const walk = (n: ProfileNode, stack: Set<string>): number => {
      let h = n.hitCount ?? 0;
      const k = key(n);
      const fresh = !stack.has(k);
      if (fresh) stack.add(k);
      for (const c of n.children ?? []) h += walk(byId.get(c)!, stack);
      if (fresh) {
        stack.delete(k);
        incl.set(k, (incl.get(k) ?? 0) + h);
      }
      return h;
    };
    walk(profile.nodes[0], new Set());
    const rp = [...self]
      .filter(([k]) => k.startsWith('readPixels') || k.startsWith('(idle)') || k.startsWith('(program)'))
      .reduce((a, [, h]) => a + h, 0);
    console.log('--- inclusive, % of non-readPixels samples');
    for (const [k, h] of [...incl].sort((a, b) => b[1] - a[1]).slice(0, 60))
      console.log(((100 * h) / (total - rp)).toFixed(1).padStart(5), k);
    console.log('--- self');
    total -= rp;
    for (const [k, h] of [...self]
      .filter(([k]) => !k.startsWith('readPixels'))
      .sort((a, b) => b[1] - a[1])
      .slice(0, 40))
      console.log(((100 * h) / total).toFixed(1).padStart(5), k);
  }
} finally {
  await close();
}
