/**
 * Time limits of tests that wait for a condition (a page to load, frames to arrive),
 * stretched by the machine's load: on a shared 2-core machine at load 20 everything
 * takes ten times as long, and a limit that decides a result then measures the
 * machine, not the library. The limit stays a backstop against hangs, never a
 * measurement.
 */
import { availableParallelism, loadavg } from 'node:os';

/** How much slower than an idle machine this one may be now: 1 to 8. */
function slowdown(): number {
  const [oneMinute] = loadavg();
  return Math.min(8, Math.max(1, oneMinute! / availableParallelism()));
}

/** `ms` on an idle machine, stretched by the current load. */
export function patient(ms: number): number {
  return Math.ceil(ms * slowdown());
}
