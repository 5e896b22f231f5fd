import { createRequire } from 'node:module';
import { GLDevice, type ContextHost } from './device.js';
import { WebGL2UnavailableError } from './errors.js';

type CreateGL = (w: number, h: number, options: Record<string, unknown>) => WebGL2RenderingContext | null;

interface StackGLResize {
  resize(w: number, h: number): void;
}
interface StackGLDestroy {
  destroy(): void;
}

let createGL: CreateGL | undefined;

function loadHeadlessGL(): CreateGL {
  if (createGL) return createGL;
  try {
    createGL = createRequire(import.meta.url)('gl') as CreateGL;
  } catch (error) {
    throw new WebGL2UnavailableError(
      `headless rendering needs the "gl" package at 9.0.0-rc.10 (npm install gl@9.0.0-rc.10): ${(error as Error).message}`,
    );
  }
  return createGL;
}

/** Options for a headless context. */
export interface HeadlessDeviceOptions {
  /** A multisampled default framebuffer; default false. */
  antialias?: boolean;
}

/**
 * Creates a device on headless-gl (Node, ANGLE on Mesa). It needs an X display
 * (run under `xvfb-run`). headless-gl cannot lose a context by itself, so simulated
 * loss destroys the context and restore creates a new one, as a driver reset would.
 */
export function createHeadlessDevice(width: number, height: number, options: HeadlessDeviceOptions = {}): GLDevice {
  const create = loadHeadlessGL();
  let size: [number, number] = [width, height];
  const make = () => {
    const gl = create(size[0], size[1], {
      createWebGL2Context: true,
      stencil: true,
      depth: true,
      alpha: true,
      antialias: options.antialias ?? false,
      preserveDrawingBuffer: true,
    });
    if (!gl) {
      throw new WebGL2UnavailableError(
        process.env.DISPLAY
          ? 'headless-gl could not create a WebGL2 context'
          : 'headless-gl needs an X display: run under xvfb-run -a -s "-ac -screen 0 1280x1024x24"',
      );
    }
    return gl;
  };
  let gl = make();
  // A destroyed headless context throws on every call, so the host remembers it.
  let alive = true;
  const destroy = () => {
    if (alive) (gl.getExtension('STACKGL_destroy_context') as StackGLDestroy | null)?.destroy();
    alive = false;
  };
  const host: ContextHost = {
    size: () => size,
    resize: (w, h) => {
      size = [w, h];
      if (alive) (gl.getExtension('STACKGL_resize_drawingbuffer') as StackGLResize | null)?.resize(w, h);
    },
    loseContext: () => {
      destroy();
      device.handleContextLost();
    },
    restoreContext: () => {
      if (alive) return;
      gl = make();
      alive = true;
      device.handleContextRestored(gl);
    },
    destroy,
  };
  const device = new GLDevice(gl, host);
  return device;
}
