/**
 * The gallery's frame counter: frames drawn so far (the tests wait on it) and, about
 * twice a second, the measured rate for the page's status line.
 */
export class FrameMeter {
  /** Frames counted so far. */
  frames = 0;
  #windowStart: number | undefined;
  #windowFrames = 0;

  constructor(private readonly report: (fps: number, frameMs: number) => void) {}

  /** Counts one frame drawn at `time` (milliseconds, the animation-frame clock). */
  tick(time: number): void {
    this.frames++;
    this.#windowStart ??= time;
    this.#windowFrames++;
    const elapsed = time - this.#windowStart;
    if (elapsed >= 500) {
      this.report((this.#windowFrames * 1000) / elapsed, elapsed / this.#windowFrames);
      this.#windowStart = time;
      this.#windowFrames = 0;
    }
  }
}
