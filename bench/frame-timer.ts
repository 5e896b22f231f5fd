/**
 * Frame timing shared by the Node and the browser side. A frame counts as done when a
 * 1-pixel readPixels returns: `gl.finish()` does not block in Chrome, a readback does,
 * on every backend (platform.md).
 */

/** Median, 90th percentile and minimum of a set of frame times, ms. */
export interface TimeSummary {
  readonly frames: number;
  readonly median: number;
  readonly p90: number;
  readonly min: number;
}

/** Nearest-rank quantile `q` (0..1) of ascending `sorted`. */
function quantile(sorted: readonly number[], q: number): number {
  if (sorted.length === 0) return Number.NaN;
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1))]!;
}

/** Summarises frame times (any order). */
export function summarize(samples: readonly number[]): TimeSummary {
  const sorted = [...samples].sort((a, b) => a - b);
  return {
    frames: sorted.length,
    median: quantile(sorted, 0.5),
    p90: quantile(sorted, 0.9),
    min: sorted[0] ?? Number.NaN,
  };
}

/** First quartile, median and third quartile of a set of frame times (any order), ms: the interquartile range is q3 - q1. */
export function quartiles(samples: readonly number[]): { q1: number; median: number; q3: number } {
  const sorted = [...samples].sort((a, b) => a - b);
  return { q1: quantile(sorted, 0.25), median: quantile(sorted, 0.5), q3: quantile(sorted, 0.75) };
}

/** Something that draws one frame and then waits for it with a 1-pixel readback. */
export type TimedFrame = () => void;

/** Draws `count` frames and returns how long each took, ms. */
export function timeFrames(frame: TimedFrame, count: number): number[] {
  const samples: number[] = [];
  for (let i = 0; i < count; i++) {
    const start = performance.now();
    frame();
    samples.push(performance.now() - start);
  }
  return samples;
}

/**
 * Times several renderers side by side: after `warmup` untimed frames each, `rounds`
 * rounds in which every renderer draws `framesPerRound` timed frames in turn, so that
 * a slow phase of a shared machine hits all of them alike and their ratio holds.
 * With `rotate`, each round starts one renderer later, so that no renderer always
 * runs at the same place in the round (say, always last).
 */
export function timeInterleaved<K extends string>(
  frames: Readonly<Record<K, TimedFrame>>,
  options: InterleaveOptions,
): Record<K, number[]> {
  const times = timeInterleavedOn(frames, options, () => 0);
  return Object.fromEntries(Object.entries<FrameTimes>(times).map(([k, t]) => [k, t.wall])) as Record<K, number[]>;
}

/** How `timeInterleaved` runs its rounds. */
export interface InterleaveOptions {
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
  readonly rotate?: boolean;
}

/** Each timed frame's wall time and its time on a second clock, ms. */
export interface FrameTimes {
  readonly wall: number[];
  readonly clock: number[];
}

/**
 * `timeInterleaved` that also reads `clock` (ms) around each frame: on headless-gl the
 * process's CPU time, which llvmpipe's rasteriser threads add to and which other jobs of
 * a shared machine do not, where they stretch the wall time.
 */
export function timeInterleavedOn<K extends string>(
  frames: Readonly<Record<K, TimedFrame>>,
  options: InterleaveOptions,
  clock: () => number,
): Record<K, FrameTimes> {
  const keys = Object.keys(frames) as K[];
  const times = Object.fromEntries(keys.map((k) => [k, { wall: [], clock: [] }])) as unknown as Record<K, FrameTimes>;
  for (const k of keys) timeFrames(frames[k], options.warmup);
  for (let r = 0; r < options.rounds; r++) {
    const start = options.rotate ? r % keys.length : 0;
    for (const k of [...keys.slice(start), ...keys.slice(0, start)])
      for (let i = 0; i < options.framesPerRound; i++) {
        const wall = performance.now();
        const on = clock();
        frames[k]();
        times[k].clock.push(clock() - on);
        times[k].wall.push(performance.now() - wall);
      }
  }
  return times;
}
