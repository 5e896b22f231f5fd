import type { CSGFrame } from './csg-frame.js';

/**
 * Runs a draw and answers whether it produced any fragment, or undefined when the
 * answer is not available in time (then the caller runs its full schedule).
 */
export type FragmentProbe = (draw: () => void) => boolean | undefined;

/**
 * A same-frame occlusion query around `draw`: true when any sample passed.
 * Only used where the context answers in the same task (capabilities
 * `synchronousOcclusionQueries`, e.g. headless-gl); the `finish()` per query is the
 * price of a same-frame loop. Undefined if the answer still is not there, and the
 * callers then run their full schedule.
 */
export function occlusionProbe(frame: CSGFrame): FragmentProbe {
  return (draw) => {
    const { gl } = frame;
    const query = gl.createQuery();
    if (!query) {
      draw();
      return undefined;
    }
    gl.beginQuery(gl.ANY_SAMPLES_PASSED, query);
    draw();
    gl.endQuery(gl.ANY_SAMPLES_PASSED);
    frame.queries++;
    if (!gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE)) gl.finish();
    const ready = Boolean(gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE));
    const passed = ready ? Boolean(gl.getQueryParameter(query, gl.QUERY_RESULT)) : undefined;
    gl.deleteQuery(query);
    return passed;
  };
}

/**
 * Same-frame occlusion queries answered in order without a `finish()` each: every
 * draw runs inside a query and is flushed, so the rasteriser works on it while the
 * next is issued, and answers are taken as they become available. Only where the
 * context answers queries in the same task (headless-gl).
 */
export interface QueryPipeline {
  /** Runs `draw` inside a query and flushes it. */
  run(draw: () => void): void;
  /**
   * Whether each of the earliest pending draws produced a fragment, in issue order:
   * those answered now, waiting only while more than `lag` are pending.
   */
  answers(lag: number): boolean[];
  /** Deletes the queries whose answers are no longer wanted. */
  dispose(): void;
}

/** A {@link QueryPipeline} on `frame`; counts its queries in `frame.queries`. */
export function queryPipeline(frame: CSGFrame): QueryPipeline {
  const { gl } = frame;
  const pending: WebGLQuery[] = [];
  return {
    run(draw) {
      const query = gl.createQuery();
      if (!query) {
        draw();
        return;
      }
      gl.beginQuery(gl.ANY_SAMPLES_PASSED, query);
      draw();
      gl.endQuery(gl.ANY_SAMPLES_PASSED);
      gl.flush();
      frame.queries++;
      pending.push(query);
    },
    answers(lag) {
      const out: boolean[] = [];
      while (pending.length > 0) {
        const query = pending[0]!;
        if (!gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE)) {
          if (pending.length <= lag) break;
          gl.finish();
          // Not answered even after finish: the caller keeps its full schedule.
          if (!gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE)) break;
        }
        out.push(Boolean(gl.getQueryParameter(query, gl.QUERY_RESULT)));
        gl.deleteQuery(query);
        pending.shift();
      }
      return out;
    },
    dispose() {
      for (const query of pending) gl.deleteQuery(query);
      pending.length = 0;
    },
  };
}
