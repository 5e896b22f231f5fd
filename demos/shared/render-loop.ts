/**
 * The demos' frame loop: keeps the canvas's drawing buffer at its CSS size ×
 * devicePixelRatio, renders on every animation frame and reports frames per second.
 */

/** What {@link startRenderLoop} calls. */
export interface RenderLoopCallbacks {
  /** Called when the drawing buffer must change size (also before the first frame). */
  resize(width: number, height: number): void;
  /** Draws one frame. */
  render(): void;
  /** Called about twice a second with the measured rate. */
  stats?(fps: number, frameMs: number): void;
}

/** A running loop. */
export interface RenderLoop {
  /** Frames rendered so far. */
  readonly frames: number;
  stop(): void;
}

/** The drawing-buffer size that shows `canvas` sharply: CSS pixels × devicePixelRatio. */
export function displaySize(canvas: HTMLCanvasElement): [number, number] {
  const dpr = window.devicePixelRatio || 1;
  const rect = canvas.getBoundingClientRect();
  return [Math.max(1, Math.round(rect.width * dpr)), Math.max(1, Math.round(rect.height * dpr))];
}

/** Starts rendering `canvas` on every animation frame until `stop()`. */
export function startRenderLoop(canvas: HTMLCanvasElement, callbacks: RenderLoopCallbacks): RenderLoop {
  let frames = 0;
  let handle = 0;
  let windowStart = performance.now();
  let windowFrames = 0;
  let width = 0;
  let height = 0;
  const frame = (now: number) => {
    handle = requestAnimationFrame(frame);
    // Measured every frame: cheaper than a ResizeObserver round trip and catches DPR changes (zoom, moving screens).
    const [w, h] = displaySize(canvas);
    if (w !== width || h !== height) {
      width = w;
      height = h;
      callbacks.resize(w, h);
    }
    callbacks.render();
    frames++;
    windowFrames++;
    const elapsed = now - windowStart;
    if (elapsed >= 500) {
      callbacks.stats?.((windowFrames * 1000) / elapsed, elapsed / windowFrames);
      windowStart = now;
      windowFrames = 0;
    }
  };
  handle = requestAnimationFrame(frame);
  return {
    get frames() {
      return frames;
    },
    stop: () => cancelAnimationFrame(handle),
  };
}
