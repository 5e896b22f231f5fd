/**
 * The frame loop of a browser page: one frame per animation frame, the canvas kept at
 * its CSS size × devicePixelRatio, and nothing drawn while the WebGL context is lost
 * (the loop sleeps on loss and wakes on restore).
 */
import type { GLDevice } from '../gl/device.js';
import { type AutoResizeOptions, type CanvasSizeTracker, trackCanvasSize } from './auto-resize.js';

/** What the frame callback of {@link startRenderLoop} is told. */
export interface FrameInfo {
  /** The animation frame's timestamp in milliseconds (`performance.now()` clock). */
  readonly time: number;
  /** Milliseconds since the previous frame; 0 on the first frame and after a context restore. */
  readonly delta: number;
  /** Frames drawn before this one. */
  readonly frame: number;
}

/** Options of {@link startRenderLoop}. */
export interface RenderLoopOptions {
  /** Keep the drawing buffer at the canvas's CSS box × pixel ratio (see {@link autoResize}); default true. */
  resize?: boolean;
  /** Device pixels per CSS pixel; default `window.devicePixelRatio`. */
  pixelRatio?: AutoResizeOptions['pixelRatio'];
  /** Called after the drawing buffer changed size, before the frame that shows it. */
  onResize?: (width: number, height: number) => void;
  /**
   * Called with what a frame threw; the loop goes on. Without it the loop stops and
   * the error is thrown, so a broken frame reports once instead of sixty times a second.
   */
  onError?: (error: unknown) => void;
}

/**
 * Calls `frame` on every animation frame until the returned function is called.
 * While the context is lost no frame is drawn; after the restore the loop resumes
 * (the renderer recreates its GPU resources by itself). A resize draws a frame at
 * once, so the cleared canvas is never shown.
 *
 * @example
 * ```ts
 * const stop = startRenderLoop(canvas, device, ({ time }) => {
 *   spin.matrix = Transform.rotate(time / 1000, [0, 1, 0]).matrix;
 *   controls.update();
 *   renderer.render(scene, camera);
 * });
 * ```
 */
export function startRenderLoop(
  canvas: HTMLCanvasElement,
  device: GLDevice,
  frame: (info: FrameInfo) => void,
  options: RenderLoopOptions = {},
): () => void {
  let running = true;
  let starting = true;
  let handle = 0;
  let previous: number | undefined;
  let frames = 0;

  const stop = (): void => {
    running = false;
    cancelAnimationFrame(handle);
    offLost();
    offRestored();
    sizes?.stop();
  };
  const draw = (time: number): void => {
    if (!running || device.lost) return;
    const delta = previous === undefined ? 0 : Math.max(0, time - previous);
    previous = time;
    try {
      frame({ time, delta, frame: frames++ });
    } catch (error) {
      if (!options.onError) {
        stop();
        throw error;
      }
      options.onError(error);
    }
  };
  const schedule = (): void => {
    if (running && handle === 0 && !device.lost) handle = requestAnimationFrame(tick);
  };
  const tick = (time: number): void => {
    handle = 0;
    schedule();
    sizes?.checkRatio();
    draw(time);
  };

  const offLost = device.onLost(() => {
    cancelAnimationFrame(handle);
    handle = 0;
  });
  const offRestored = device.onRestored(() => {
    previous = undefined;
    schedule();
  });
  const sizes: CanvasSizeTracker | undefined =
    options.resize === false
      ? undefined
      : trackCanvasSize(canvas, device, {
          ...(options.pixelRatio !== undefined && { pixelRatio: options.pixelRatio }),
          onResize: (width, height) => {
            options.onResize?.(width, height);
            // Resizing clears the canvas; drawing now keeps the page from showing it blank.
            if (!starting) draw(performance.now());
          },
        });
  starting = false;
  schedule();
  return stop;
}
