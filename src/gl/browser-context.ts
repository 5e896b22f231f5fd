import { GLDevice, assertWebGL2, type ContextHost } from './device.js';
import { WebGL2UnavailableError } from './errors.js';

/** Options for a canvas context. */
export interface BrowserDeviceOptions {
  /**
   * A multisampled canvas; default false. Frames that need no frame target (nothing
   * blends, no light passes, no global effects, no depth copies) are drawn into it
   * directly and antialiased; other frames are drawn single-sampled and copied into it,
   * as `renderer.explain()` says.
   */
  antialias?: boolean;
  /** Keep the drawing buffer after compositing, needed to read pixels back later. */
  preserveDrawingBuffer?: boolean;
  /** A canvas with alpha, composited over the page; default true. */
  alpha?: boolean;
}

/**
 * Creates a device on a canvas. The context always has depth and an 8-bit stencil
 * buffer, which the multipass techniques rely on. Context loss is handled: the
 * device forgets its resources and the renderer recreates them on restore.
 */
export function createBrowserDevice(
  canvas: HTMLCanvasElement | OffscreenCanvas,
  options: BrowserDeviceOptions = {},
): GLDevice {
  const gl = canvas.getContext('webgl2', {
    antialias: options.antialias ?? false,
    preserveDrawingBuffer: options.preserveDrawingBuffer ?? false,
    alpha: options.alpha ?? true,
    depth: true,
    stencil: true,
    premultipliedAlpha: true,
  }) as WebGL2RenderingContext | null;
  if (!gl) throw new WebGL2UnavailableError('this browser or canvas offers no WebGL2 context');
  assertWebGL2(gl);
  const loseExt = gl.getExtension('WEBGL_lose_context');
  const host: ContextHost = {
    size: () => [gl.drawingBufferWidth, gl.drawingBufferHeight],
    resize: (w, h) => {
      canvas.width = w;
      canvas.height = h;
    },
    loseContext: () => loseExt?.loseContext(),
    restoreContext: () => loseExt?.restoreContext(),
    destroy: () => loseExt?.loseContext(),
  };
  const device = new GLDevice(gl, host);
  const target = canvas as EventTarget;
  // Without preventDefault the browser never restores the context.
  target.addEventListener('webglcontextlost', (e) => {
    e.preventDefault();
    device.handleContextLost();
  });
  target.addEventListener('webglcontextrestored', () => device.handleContextRestored(gl));
  return device;
}
