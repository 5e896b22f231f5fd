/**
 * Browser side of the backend-ratio benchmark (bench/csg-backend-ratio.ts): OpenCSG's
 * exact scenes × settings and the standard grid-25 scene, each prepared once and then
 * timed in short blocks on the Node side's call, so that Node can interleave them with
 * the same blocks on headless-gl. Every frame runs in its own animation frame, where
 * the occlusion-query answers of earlier identical frames have arrived (in one task
 * they never do); the CSG cases share one canvas, grid-25 has its own.
 */
import type { CSGOptions } from '../src/csg/index.js';
import { createBrowserDevice } from '../src/gl/browser-context.js';
import type { GLDevice } from '../src/gl/device.js';
import { dataScenePrimitives, gpuPrimitives, releasePrimitives, type DataScene } from '../test/csg-fixtures.js';
import { toBase64 } from '../test/csg-harness.js';
import { csgFrame, type CsgFrameFigures, type CsgShading } from './csg-scenes.js';
import { effectgraphFrame } from './effectgraph-frame.js';
import { timeFrames, type TimedFrame } from './frame-timer.js';
import { type CallFigure, profileCalls } from './gl-call-profile.js';
import { benchScene } from './scenes.js';

/** One block's frame times, the draws of each frame and how many were counted by a saturated stencil. */
export interface RatioBlock {
  samples: number[];
  draws: number[];
  saturated: number;
}

/** A case's last image (RGBA, rows bottom up, base64) and, for CSG, its figures. */
export interface RatioImage {
  image: string;
  figures?: CsgFrameFigures;
}

declare global {
  interface Window {
    csgRatio: {
      open(size: number): string;
      /** Prepares a CSG case; returns its id. */
      csg(scene: DataScene, options: CSGOptions, shading: CsgShading): number;
      /** Prepares a standard bench scene (bench/scenes.ts) on its own canvas; returns its id. */
      standard(name: string): number;
      block(id: number, frames: number): Promise<RatioBlock>;
      image(id: number): RatioImage;
      /** `frames` frames, each in its own animation frame, with every WebGL call counted and timed. */
      profile(id: number, frames: number): Promise<{ total: number; calls: Record<string, CallFigure> }>;
      release(id: number): void;
    };
  }
}

interface Case {
  gl: WebGL2RenderingContext;
  frame: TimedFrame;
  figures?: () => CsgFrameFigures;
  image(): Uint8Array;
  dispose(): void;
}

let size = 512;
let device: GLDevice | undefined;
let prepare: ReturnType<typeof csgFrame> | undefined;
const cases = new Map<number, Case>();
let nextId = 1;

const nextFrame = () => new Promise<void>((resolve) => requestAnimationFrame(() => resolve()));

function canvas(): HTMLCanvasElement {
  const c = document.createElement('canvas');
  c.width = c.height = size;
  return c;
}

function get(id: number): Case {
  const c = cases.get(id);
  if (!c) throw new Error(`no case ${id}`);
  return c;
}

window.csgRatio = {
  open(n) {
    size = n;
    device = createBrowserDevice(canvas(), { antialias: false, preserveDrawingBuffer: true });
    prepare = csgFrame(device);
    const { gl } = device;
    const debug = gl.getExtension('WEBGL_debug_renderer_info');
    return String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  },
  csg(scene, options, shading) {
    if (!device || !prepare) throw new Error('csgRatio.open first');
    const d = device;
    const camera = { viewProjection: new Float64Array(scene.viewProjection) };
    const gpu = dataScenePrimitives(scene).map((p) => gpuPrimitives(d, p, camera));
    const { frame, figures } = prepare(gpu, options, shading);
    const id = nextId++;
    cases.set(id, {
      gl: d.gl,
      frame,
      figures,
      image: () => d.readPixels(),
      dispose: () => {
        for (const p of gpu) releasePrimitives(d.gl, p);
      },
    });
    return id;
  },
  standard(name) {
    const d = createBrowserDevice(canvas(), { antialias: false });
    const run = effectgraphFrame(d, benchScene(name));
    const id = nextId++;
    cases.set(id, {
      gl: d.gl,
      frame: run.frame,
      image: run.image,
      dispose: () => {
        run.dispose();
        d.dispose();
      },
    });
    return id;
  },
  async block(id, frames) {
    const c = get(id);
    const out: RatioBlock = { samples: [], draws: [], saturated: 0 };
    for (let i = 0; i < frames; i++) {
      await nextFrame();
      out.samples.push(timeFrames(c.frame, 1)[0]!);
      const f = c.figures?.();
      if (!f) continue;
      out.draws.push(f.draws);
      if (f.depthComplexity === 'stencil' && f.k === 255) out.saturated++;
    }
    return out;
  },
  image(id) {
    const c = get(id);
    const figures = c.figures?.();
    return { image: toBase64(c.image()), ...(figures ? { figures } : {}) };
  },
  async profile(id, frames) {
    const c = get(id);
    let total = 0;
    const calls: Record<string, CallFigure> = {};
    for (let i = 0; i < frames; i++) {
      await nextFrame();
      const p = await profileCalls(c.gl, c.frame);
      total += p.total;
      for (const [name, f] of Object.entries(p.calls)) {
        const sum = (calls[name] ??= { calls: 0, ms: 0 });
        sum.calls += f.calls;
        sum.ms += f.ms;
      }
    }
    return { total, calls };
  },
  release(id) {
    get(id).dispose();
    cases.delete(id);
  },
};
