/**
 * Browser side of the shadow benchmark: effectgraph (static and dynamic frames) and
 * the three.js PCF twin of the same scene, each on its own canvas of the same size,
 * timed side by side in one Chromium session (bench/frame-timer.ts), plus the mask
 * frames of both for the error. Driven by bench/shadow-bench.ts through
 * `window.shadowBench`; the Node side compares masks with the ray tracer.
 */
import * as THREE from 'three';
import { createBrowserDevice } from '../src/gl/browser-context.js';
import type { GLDevice } from '../src/gl/device.js';
import type { TimedFrame } from './frame-timer.js';
import { canvas, toBase64, webglRenderer } from './page-helpers.js';
import {
  effectgraphShadowFrame,
  effectgraphShadowMasks,
  timeWithinBudget,
  type ShadowFrameFigures,
  type ShadowFrameRequest,
  type ShadowTiming,
} from './shadow-frame.js';
import { shadowBenchScene } from './shadow-scenes.js';
import { enableThreeShadows, threeShadowScene } from './shadow-three-scene.js';

/** Who draws the timed frames: effectgraph with the map reused or re-rendered, three.js (map rendered every frame). */
export type ShadowRenderer = 'static' | 'dynamic' | 'three';

/** One setting to time in the page. */
export interface ShadowTimeRequest extends ShadowFrameRequest, ShadowTiming {
  readonly width: number;
  readonly height: number;
  readonly threeMapSize: number;
  readonly renderers: readonly ShadowRenderer[];
}

/** Frame times and last-frame figures per renderer. */
export interface ShadowTimeResult {
  readonly samples: Partial<Record<ShadowRenderer, number[]>>;
  readonly figures: Partial<Record<ShadowRenderer, ShadowFrameFigures>>;
}

/** Mask frames (base64 RGBA8, GL row order). */
export interface ShadowMasksWire {
  readonly shadowed: string;
  readonly unshadowed: string;
  readonly techniques: readonly string[];
}

declare global {
  interface Window {
    shadowBench: {
      info(): string;
      time(request: ShadowTimeRequest): ShadowTimeResult;
      masks(request: ShadowFrameRequest & { width: number; height: number }): ShadowMasksWire;
      threeMasks(request: { scene: string; width: number; height: number; mapSize: number }): ShadowMasksWire;
    };
  }
}

interface Prepared {
  frame: TimedFrame;
  figures(): ShadowFrameFigures;
  dispose(): void;
}

function prepareEffectgraph(request: ShadowTimeRequest, motion: 'static' | 'dynamic'): Prepared {
  const device: GLDevice = createBrowserDevice(canvas(request.width, request.height), { antialias: false });
  const run = effectgraphShadowFrame(device, shadowBenchScene(request.scene), request, motion);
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
  enableThreeShadows(renderer);
  return renderer;
}

function prepareThree(request: ShadowTimeRequest): Prepared {
  const renderer = threeRenderer(request.width, request.height);
  const twin = threeShadowScene(shadowBenchScene(request.scene), request.width / request.height, {
    mapSize: request.threeMapSize,
    receive: true,
    mask: false,
  });
  const gl = renderer.getContext();
  const pixel = new Uint8Array(4);
  let n = 0;
  return {
    // The same caster moves as in effectgraph's dynamic frames; three.js renders its map every frame either way.
    frame: () => {
      twin.move(++n);
      renderer.render(twin.scene, twin.camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    },
    figures: () => ({
      passes: 2,
      drawCalls: renderer.info.render.calls,
      triangles: renderer.info.render.triangles,
      techniques: ['three.js PCFShadowMap'],
    }),
    dispose: () => {
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

window.shadowBench = {
  info: webglRenderer,

  time(request) {
    const prepared = request.renderers.map(
      (r) => [r, r === 'three' ? prepareThree(request) : prepareEffectgraph(request, r)] as const,
    );
    try {
      const frames = Object.fromEntries(prepared.map(([r, p]) => [r, p.frame])) as Record<ShadowRenderer, TimedFrame>;
      const samples = timeWithinBudget(frames, request);
      return { samples, figures: Object.fromEntries(prepared.map(([r, p]) => [r, p.figures()])) };
    } finally {
      for (const [, p] of prepared) p.dispose();
    }
  },

  masks(request) {
    const device = createBrowserDevice(canvas(request.width, request.height), { antialias: false });
    try {
      const m = effectgraphShadowMasks(device, shadowBenchScene(request.scene), request);
      return { shadowed: toBase64(m.shadowed), unshadowed: toBase64(m.unshadowed), techniques: m.techniques };
    } finally {
      device.dispose();
    }
  },

  threeMasks(request) {
    const renderer = threeRenderer(request.width, request.height);
    const gl = renderer.getContext();
    try {
      const frame = (receive: boolean) => {
        const twin = threeShadowScene(shadowBenchScene(request.scene), request.width / request.height, {
          mapSize: request.mapSize,
          receive,
          mask: true,
        });
        renderer.render(twin.scene, twin.camera);
        const pixels = new Uint8Array(request.width * request.height * 4);
        gl.readPixels(0, 0, request.width, request.height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
        return toBase64(pixels);
      };
      return { unshadowed: frame(false), shadowed: frame(true), techniques: ['three.js PCFShadowMap'] };
    } finally {
      renderer.dispose();
      renderer.forceContextLoss();
    }
  },
};
