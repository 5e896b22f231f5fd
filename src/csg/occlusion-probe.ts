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
