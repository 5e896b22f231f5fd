/**
 * Browser side of the CSG benchmark: the scenes and the frame of bench/csg-scenes.ts
 * on a Chromium WebGL2 canvas, driven by bench/csg-bench.ts through `window.csgBench`.
 * Returns frame times and the last frame's full image; the Node side compares it
 * with the ray tracer, so the reference is computed once for both backends.
 * Occlusion-query settings are timed one frame per animation frame, where the
 * answers of earlier identical frames have arrived (in one task they never do).
 */
import type { CSGOptions } from '../src/csg/index.js';
import { createBrowserDevice } from '../src/gl/browser-context.js';
import type { GLDevice } from '../src/gl/device.js';
import { dataScenePrimitives, gpuPrimitives, releasePrimitives, type DataScene } from '../test/csg-fixtures.js';
import { toBase64 } from '../test/csg-harness.js';
import { timeFrames } from './frame-timer.js';
import { footprintOptimisations } from '../src/csg/primitive-batches.js';
import { csgFrame, csgGainCases, csgScenes, csgSettings, type CsgFrameFigures, type CsgShading } from './csg-scenes.js';

/** One scene (index into csgScenes) × setting (label) to time. */
export interface CsgPageRequest {
  scene: number;
  setting: string;
  warmup: number;
  frames: number;
}

/** Frame times, the last frame's RGBA image (base64, rows bottom up) and its figures. */
export interface CsgPageResult {
  samples: number[];
  image: string;
  figures: CsgFrameFigures;
  acrossFrames: boolean;
}

/** One footprint-gain case (index into csgGainCases) × setting, timed off and on in alternating blocks. */
export interface CsgGainRequest {
  gainCase: number;
  setting: string;
  warmup: number;
  frames: number;
  blocks: number;
}

/** A scene sent as data (OpenCSG's exact scenes) × options, every frame in its own animation frame. */
export interface CsgDataRequest {
  scene: DataScene;
  options: CSGOptions;
  shading: CsgShading;
  warmup: number;
  frames: number;
}

/** Frame times, the last frame's image and figures, and every frame's draws (warm-up included) and report reasons. */
export interface CsgDataResult {
  samples: number[];
  image: string;
  figures: CsgFrameFigures;
  /** Draws of each frame, the warm-up's first. */
  frameDraws: number[];
  /** Frames counted by stencil that saturated at 255. */
  saturated: number;
}

/** Frame times with the footprint optimisations off and on, and the figures of each. */
export interface CsgGainResult {
  samples: { off: number[]; on: number[] };
  off: CsgFrameFigures;
  on: CsgFrameFigures;
}

declare global {
  interface Window {
    csgBench: {
      open(size: number): string;
      time(request: CsgPageRequest): Promise<CsgPageResult>;
      gain(request: CsgGainRequest): Promise<CsgGainResult>;
      timeData(request: CsgDataRequest): Promise<CsgDataResult>;
    };
  }
}

let device: GLDevice | undefined;
let prepare: ReturnType<typeof csgFrame> | undefined;

const nextFrame = () => new Promise<void>((resolve) => requestAnimationFrame(() => resolve()));

window.csgBench = {
  open(size) {
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = size;
    device = createBrowserDevice(canvas, { antialias: false, preserveDrawingBuffer: true });
    prepare = csgFrame(device);
    const { gl } = device;
    const debug = gl.getExtension('WEBGL_debug_renderer_info');
    return String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  },
  async time(request) {
    if (!device || !prepare) throw new Error('csgBench.open first');
    const scene = csgScenes[request.scene]!;
    const setting = csgSettings.find((s) => s.label === request.setting)!;
    const gpu = scene.products.map((p) => gpuPrimitives(device!, p, scene.camera));
    const { frame, figures } = prepare(gpu, setting.options);
    const acrossFrames = setting.options.depthComplexity === 'occlusion-query';
    let samples: number[];
    if (acrossFrames) {
      // Two extra warm-up frames: the first issues the queries, their answers arrive one or two frames later.
      for (let i = 0; i < request.warmup + 2; i++) {
        await nextFrame();
        frame();
      }
      samples = [];
      for (let i = 0; i < request.frames; i++) {
        await nextFrame();
        samples.push(...timeFrames(frame, 1));
      }
    } else {
      timeFrames(frame, request.warmup);
      samples = timeFrames(frame, request.frames);
    }
    // Same task as the last frame (preserveDrawingBuffer keeps it across frames anyway).
    const image = toBase64(device.readPixels());
    for (const p of gpu) releasePrimitives(device.gl, p);
    return { samples, image, figures: figures(), acrossFrames };
  },
  async timeData(request) {
    if (!device || !prepare) throw new Error('csgBench.open first');
    const camera = { viewProjection: new Float64Array(request.scene.viewProjection) };
    const gpu = dataScenePrimitives(request.scene).map((p) => gpuPrimitives(device!, p, camera));
    const { frame, figures } = prepare(gpu, request.options, request.shading);
    // Every setting one frame per animation frame: occlusion-query answers (asked for, or auto's default in
    // browsers) arrive frames late; two extra warm-up frames let them.
    const samples: number[] = [];
    const frameDraws: number[] = [];
    let saturated = 0;
    const total = request.warmup + 2 + request.frames;
    for (let i = 0; i < total; i++) {
      await nextFrame();
      const ms = timeFrames(frame, 1)[0]!;
      if (i >= total - request.frames) samples.push(ms);
      const f = figures();
      frameDraws.push(f.draws);
      // Counted by stencil in this frame and saturated (a reused schedule repeats the first frame's reason, not its count).
      if (f.depthComplexity === 'stencil' && f.k === 255) saturated++;
    }
    const image = toBase64(device.readPixels());
    for (const p of gpu) releasePrimitives(device.gl, p);
    return { samples, image, figures: figures(), frameDraws, saturated };
  },
  async gain(request) {
    if (!device || !prepare) throw new Error('csgBench.open first');
    const g = csgGainCases[request.gainCase]!;
    const setting = csgSettings.find((s) => s.label === request.setting)!;
    const gpu = g.products.map((p) => gpuPrimitives(device!, p, g.camera));
    const { frame, figures } = prepare(gpu, setting.options);
    const acrossFrames = setting.options.depthComplexity === 'occlusion-query';
    const samples = { off: [] as number[], on: [] as number[] };
    const figs: Partial<Record<'off' | 'on', CsgFrameFigures>> = {};
    try {
      for (let block = 0; block < request.blocks; block++) {
        for (const on of [false, true]) {
          footprintOptimisations.batches = footprintOptimisations.depthBound = on;
          const key = on ? 'on' : 'off';
          if (acrossFrames) {
            // Answers are per input; switching changes the schedule, so each block re-warms across frames.
            for (let i = 0; i < 3; i++) {
              await nextFrame();
              frame();
            }
            for (let i = 0; i < request.frames; i++) {
              await nextFrame();
              samples[key].push(...timeFrames(frame, 1));
            }
          } else {
            timeFrames(frame, block === 0 ? request.warmup : 0);
            samples[key].push(...timeFrames(frame, request.frames));
          }
          figs[key] = figures();
        }
      }
    } finally {
      footprintOptimisations.batches = footprintOptimisations.depthBound = true;
      for (const p of gpu) releasePrimitives(device.gl, p);
    }
    return { samples, off: figs.off!, on: figs.on! };
  },
};
