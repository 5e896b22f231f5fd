/**
 * Browser side of the mirror benchmark: effectgraph (static and dynamic frames) and
 * the three.js twin (Reflector or CubeCamera), each on its own canvas of the same
 * size, timed side by side in one Chromium session (bench/frame-timer.ts), plus
 * effectgraph's id frame for the error. Driven by bench/mirror-bench.ts through
 * `window.mirrorBench`; the Node side compares the ids with the ray tracer.
 */
import * as THREE from 'three';
import { createBrowserDevice } from '../src/gl/browser-context.js';
import type { TimedFrame } from './frame-timer.js';
import { effectgraphMirrorFrame, effectgraphMirrorIds, type MirrorFrameFigures } from './mirror-frame.js';
import { mirrorBenchScene, type MirrorSetting } from './mirror-scenes.js';
import { threeMirrorScene } from './mirror-three-scene.js';
import { canvas, toBase64, webglRenderer } from './page-helpers.js';
import { timeWithinBudget, type ShadowTiming } from './shadow-frame.js';

/** Who draws the timed frames: effectgraph with the scene still or moving, three.js (reflection rendered every frame, the ball moving). */
export type MirrorRenderer = 'static' | 'dynamic' | 'three';

/** One setting to time in the page. */
export interface MirrorTimeRequest extends ShadowTiming {
  readonly setting: MirrorSetting;
  readonly width: number;
  readonly height: number;
  readonly renderers: readonly MirrorRenderer[];
}

/** Frame times and last-frame figures per renderer. */
export interface MirrorTimeResult {
  readonly samples: Partial<Record<MirrorRenderer, number[]>>;
  readonly figures: Partial<Record<MirrorRenderer, MirrorFrameFigures>>;
}

declare global {
  interface Window {
    mirrorBench: {
      info(): string;
      time(request: MirrorTimeRequest): MirrorTimeResult;
      /** The id frame, base64 RGBA8 in GL row order. */
      ids(request: { setting: MirrorSetting; width: number; height: number }): {
        pixels: string;
        techniques: readonly string[];
      };
      /** The three.js twin's id frame, likewise. */
      threeIds(request: { setting: MirrorSetting; width: number; height: number }): {
        pixels: string;
        techniques: readonly string[];
      };
    };
  }
}

interface Prepared {
  frame: TimedFrame;
  figures(): MirrorFrameFigures;
  dispose(): void;
}

function prepareEffectgraph(request: MirrorTimeRequest, motion: 'static' | 'dynamic'): Prepared {
  const device = createBrowserDevice(canvas(request.width, request.height), { antialias: false });
  const run = effectgraphMirrorFrame(device, request.setting, motion);
  return {
    ...run,
    dispose: () => {
      run.dispose();
      device.dispose();
    },
  };
}

function threeRenderer(width: number, height: number): THREE.WebGLRenderer {
  const renderer = new THREE.WebGLRenderer({ canvas: canvas(width, height), antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  return renderer;
}

function prepareThree(request: MirrorTimeRequest): Prepared {
  const renderer = threeRenderer(request.width, request.height);
  // The reflector and cube camera render several times a frame; count them all.
  renderer.info.autoReset = false;
  const twin = threeMirrorScene(mirrorBenchScene(request.setting.kind), request.setting, request.width, request.height);
  const gl = renderer.getContext();
  const pixel = new Uint8Array(4);
  let n = 0,
    calls = 0,
    triangles = 0;
  return {
    frame: () => {
      renderer.info.reset();
      twin.render(renderer, ++n);
      calls = renderer.info.render.calls;
      triangles = renderer.info.render.triangles;
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    },
    figures: () => ({
      passes: request.setting.kind === 'wall' ? 2 : 7,
      drawCalls: calls,
      triangles,
      techniques: [request.setting.kind === 'wall' ? 'three.js Reflector' : 'three.js CubeCamera'],
    }),
    dispose: () => {
      twin.dispose();
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

window.mirrorBench = {
  info: webglRenderer,

  time(request) {
    const prepared = request.renderers.map(
      (r) => [r, r === 'three' ? prepareThree(request) : prepareEffectgraph(request, r)] as const,
    );
    try {
      const frames = Object.fromEntries(prepared.map(([r, p]) => [r, p.frame])) as Record<MirrorRenderer, TimedFrame>;
      const samples = timeWithinBudget(frames, request);
      return { samples, figures: Object.fromEntries(prepared.map(([r, p]) => [r, p.figures()])) };
    } finally {
      for (const [, p] of prepared) p.dispose();
    }
  },

  ids(request) {
    const device = createBrowserDevice(canvas(request.width, request.height), { antialias: false });
    try {
      const frame = effectgraphMirrorIds(device, request.setting);
      return { pixels: toBase64(frame.pixels), techniques: frame.techniques };
    } finally {
      device.dispose();
    }
  },

  threeIds(request) {
    const renderer = threeRenderer(request.width, request.height);
    const twin = threeMirrorScene(
      mirrorBenchScene(request.setting.kind),
      request.setting,
      request.width,
      request.height,
      true,
    );
    try {
      twin.render(renderer, 0);
      const gl = renderer.getContext();
      const pixels = new Uint8Array(request.width * request.height * 4);
      gl.readPixels(0, 0, request.width, request.height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      return {
        pixels: toBase64(pixels),
        techniques: [request.setting.kind === 'wall' ? 'three.js Reflector' : 'three.js CubeCamera'],
      };
    } finally {
      twin.dispose();
      renderer.dispose();
      renderer.forceContextLoss();
    }
  },
};
