/**
 * Browser side of the CSG benchmark: the scenes and the frame of bench/csg-scenes.ts
 * on a Chromium WebGL2 canvas, driven by bench/csg-bench.ts through `window.csgBench`.
 * Returns frame times and the last frame's full image; the Node side compares it
 * with the ray caster, so the reference is computed once for both backends.
 */
import { createBrowserDevice } from '../src/gl/browser-context.js';
import type { GLDevice } from '../src/gl/device.js';
import { gpuPrimitives } from '../test/csg-fixtures.js';
import { timeFrames } from './frame-timer.js';
import { csgFrame, csgScenes, csgSettings, type CsgFrameFigures } from './csg-scenes.js';

/** One scene (index into csgScenes) × setting (label) to time. */
export interface CsgPageRequest { scene: number; setting: string; warmup: number; frames: number }

/** Frame times, the last frame's RGBA image (base64, rows bottom up) and its figures. */
export interface CsgPageResult { samples: number[]; image: string; figures: CsgFrameFigures }

declare global {
  interface Window { csgBench: { open(size: number): string; time(request: CsgPageRequest): CsgPageResult } }
}

let device: GLDevice | undefined;
let prepare: ReturnType<typeof csgFrame> | undefined;

function toBase64(bytes: Uint8Array): string {
  let binary = '';
  // Chunks keep String.fromCharCode's argument list below engine limits.
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary);
}

window.csgBench = {
  open(size) {
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = size;
    device = createBrowserDevice(canvas, { antialias: false });
    prepare = csgFrame(device);
    const { gl } = device;
    const debug = gl.getExtension('WEBGL_debug_renderer_info');
    return String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  },
  time(request) {
    if (!device || !prepare) throw new Error('csgBench.open first');
    const scene = csgScenes[request.scene]!;
    const setting = csgSettings.find((s) => s.label === request.setting)!;
    const gpu = scene.products.map((p) => gpuPrimitives(device!, p, scene.camera));
    const { frame, figures } = prepare(gpu, setting.options);
    timeFrames(frame, request.warmup);
    const samples = timeFrames(frame, request.frames);
    // Same task as the last frame: the drawing buffer is not yet presented and cleared.
    return { samples, image: toBase64(device.readPixels()), figures: figures() };
  },
};
