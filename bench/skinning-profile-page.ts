/**
 * Profiling page of the skinning benchmark (bench/skinning-profile.ts): the frame's
 * phases (animation update, render() issuing the draws, the readback waiting for the
 * GPU) timed apart for both libraries, and effectgraph's frames alone for a CPU profile.
 */
import { prepareEffectgraph, prepareThree, type Prepared, type SkinningRequest } from './skinning-page.js';
import { webglRenderer } from './page-helpers.js';

/** Per library, median ms of each phase. */
export type PhaseTimes = Record<'effectgraph' | 'three', { update: number; render: number; wait: number }>;

declare global {
  interface Window {
    skinningProfile: {
      info(): string;
      phases(request: SkinningRequest): { times: PhaseTimes; explain: string; draws: [number, number] };
      run(request: SkinningRequest, frames: number): void;
    };
  }
}

function median(values: number[]): number {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)] ?? Number.NaN;
}

function timePhases(p: Prepared, frames: number, into: Record<'update' | 'render' | 'wait', number[]>): void {
  for (let i = 0; i < frames; i++) {
    const t0 = performance.now();
    p.phases.update();
    const t1 = performance.now();
    p.phases.render();
    const t2 = performance.now();
    p.phases.wait();
    const t3 = performance.now();
    into.update.push(t1 - t0);
    into.render.push(t2 - t1);
    into.wait.push(t3 - t2);
  }
}

window.skinningProfile = {
  info: webglRenderer,
  phases(request) {
    const libs = { effectgraph: prepareEffectgraph(request), three: prepareThree(request) };
    try {
      const samples = {
        effectgraph: { update: [] as number[], render: [] as number[], wait: [] as number[] },
        three: { update: [] as number[], render: [] as number[], wait: [] as number[] },
      };
      for (const k of ['effectgraph', 'three'] as const)
        timePhases(libs[k], request.warmup, { update: [], render: [], wait: [] });
      for (let r = 0; r < request.rounds; r++)
        for (const k of r % 2 ? (['three', 'effectgraph'] as const) : (['effectgraph', 'three'] as const))
          timePhases(libs[k], request.framesPerRound, samples[k]);
      const m = (s: Record<'update' | 'render' | 'wait', number[]>) => ({
        update: median(s.update),
        render: median(s.render),
        wait: median(s.wait),
      });
      return {
        times: { effectgraph: m(samples.effectgraph), three: m(samples.three) },
        explain: libs.effectgraph.explain(),
        draws: [libs.effectgraph.drawCalls(), libs.three.drawCalls()],
      };
    } finally {
      libs.effectgraph.dispose();
      libs.three.dispose();
    }
  },
  run(request, frames) {
    const p = prepareEffectgraph(request);
    try {
      for (let i = 0; i < frames; i++) p.frame();
    } finally {
      p.dispose();
    }
  },
};
