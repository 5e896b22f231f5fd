/**
 * Keeps a canvas's drawing buffer at the size its CSS box shows, in device pixels, so
 * the image is sharp on high-density screens and never stretched from the default
 * 300×150. A ResizeObserver watches the box; a media query watches the pixel ratio
 * (browser zoom, moving the window to another screen).
 */
import type { GLDevice } from '../gl/device.js';

/** Options of {@link autoResize}. */
export interface AutoResizeOptions {
  /**
   * Device pixels per CSS pixel; default `window.devicePixelRatio`, followed as it
   * changes. A number or a function of nothing, e.g. `() => Math.min(devicePixelRatio, 2)`
   * to trade sharpness for speed on very dense screens (three.js's `setPixelRatio`).
   */
  pixelRatio?: number | (() => number);
  /** Called after the drawing buffer changed size, with the new size in device pixels. */
  onResize?: (width: number, height: number) => void;
}

/**
 * Sizes `canvas`'s drawing buffer (through `device.resize`) to its CSS content box ×
 * the pixel ratio, now and whenever either changes, until the returned function is
 * called. The CSS decides the box (e.g. `width: 100%; height: 100vh`).
 *
 * There is no camera to update: the renderer gives the camera the aspect ratio of the
 * drawing buffer on every frame, so a resized canvas is never distorted.
 *
 * @example
 * ```ts
 * const device = createBrowserDevice(canvas);
 * const stop = autoResize(canvas, device);
 * // … later, when the canvas goes away:
 * stop();
 * ```
 */
export function autoResize(canvas: HTMLCanvasElement, device: GLDevice, options: AutoResizeOptions = {}): () => void {
  return trackCanvasSize(canvas, device, options).stop;
}

/** A running {@link autoResize}, with what a frame loop adds to it. */
export interface CanvasSizeTracker {
  /** Stops tracking. */
  stop(): void;
  /**
   * Re-sizes if the pixel ratio changed since the last sizing. A frame loop calls it
   * every frame: not every ratio change fires the media query (Chromium's emulation does not).
   */
  checkRatio(): void;
}

/** {@link autoResize}, returning the tracker a frame loop also polls. */
export function trackCanvasSize(
  canvas: HTMLCanvasElement,
  device: GLDevice,
  options: AutoResizeOptions = {},
): CanvasSizeTracker {
  const ratio = (): number => {
    const r = typeof options.pixelRatio === 'function' ? options.pixelRatio() : options.pixelRatio;
    return r !== undefined && Number.isFinite(r) && r > 0 ? r : window.devicePixelRatio || 1;
  };
  const exact = options.pixelRatio === undefined;
  let cssWidth = 0;
  let cssHeight = 0;
  let sizedAt = 0;

  const apply = (width: number, height: number): void => {
    // The renderer's frame targets are textures: no side may exceed the texture limit.
    const max = device.capabilities.maxTextureSize;
    const w = Math.min(max, Math.max(1, Math.round(width)));
    const h = Math.min(max, Math.max(1, Math.round(height)));
    if (w === canvas.width && h === canvas.height) return;
    device.resize(w, h);
    options.onResize?.(w, h);
  };
  const fromCss = (): void => {
    sizedAt = ratio();
    apply(cssWidth * sizedAt, cssHeight * sizedAt);
  };

  // Sized at once, so the first frame is right before the observer reports.
  const rect = canvas.getBoundingClientRect();
  cssWidth = rect.width;
  cssHeight = rect.height;
  fromCss();

  const observer = new ResizeObserver((entries) => {
    const entry = entries[entries.length - 1]!;
    const box = entry.contentBoxSize[0];
    cssWidth = box ? box.inlineSize : entry.contentRect.width;
    cssHeight = box ? box.blockSize : entry.contentRect.height;
    // Where the browser reports the box in device pixels, those are exact (no rounding
    // guess), unless they disagree with the ratio (Chromium's DPR emulation does not scale them).
    const pixels = exact ? entry.devicePixelContentBoxSize?.[0] : undefined;
    const r = ratio();
    if (pixels && Math.abs(pixels.inlineSize - cssWidth * r) <= 1 && Math.abs(pixels.blockSize - cssHeight * r) <= 1) {
      sizedAt = r;
      apply(pixels.inlineSize, pixels.blockSize);
    } else fromCss();
  });
  try {
    observer.observe(canvas, { box: 'device-pixel-content-box' });
  } catch {
    // Browsers without device-pixel boxes (Safari) refuse the option.
    observer.observe(canvas, { box: 'content-box' });
  }

  // A ratio change without a box change (zoom, another screen) is not a resize to every browser.
  let media: MediaQueryList | undefined;
  const watchRatio = (): void => {
    media?.removeEventListener('change', onRatio);
    media = window.matchMedia(`(resolution: ${window.devicePixelRatio || 1}dppx)`);
    media.addEventListener('change', onRatio);
  };
  const onRatio = (): void => {
    watchRatio();
    fromCss();
  };
  watchRatio();

  return {
    stop: () => {
      observer.disconnect();
      media?.removeEventListener('change', onRatio);
    },
    checkRatio: () => {
      if (ratio() !== sizedAt) fromCss();
    },
  };
}
