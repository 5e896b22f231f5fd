/**
 * Browser side of the benchmark: effectgraph, three.js and the raw loop draw the same scenes in
 * the same Chromium session, each on its own canvas of the same size, timed side by
 * side (bench/frame-timer.ts). Driven by bench/chromium-backend.ts through `window.bench`.
 */
import * as THREE from 'three';
import { createBrowserDevice } from '../../src/index.js';
import { effectgraphFrame, timeKnobValue } from '../effectgraph-frame.js';
import { timeInterleaved, type TimedFrame } from '../frame-timer.js';
import type {
  BackendInfo,
  FrameFigures,
  KnobRequest,
  KnobTimingWire,
  RendererName,
  RendererTiming,
  SceneRequest,
} from '../records.js';
import { rawFrame } from '../raw-scene.js';
import { benchScene, type BenchScene } from '../scenes.js';
import { threeGeometryBytes, threeScene } from '../three-scene.js';

/** The page's entry points. */
export interface BenchPage {
  info(): BackendInfo;
  timeScene(request: SceneRequest): RendererTiming[];
  timeKnob(request: KnobRequest): KnobTimingWire;
}

declare global {
  interface Window {
    bench: BenchPage;
  }
}

function canvas(width: number, height: number): HTMLCanvasElement {
  const c = document.createElement('canvas');
  c.width = width;
  c.height = height;
  return c;
}

function toBase64(bytes: Uint8Array): string {
  let binary = '';
  // Chunks keep String.fromCharCode's argument list below engine limits.
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary);
}

/** A renderer ready to time, with its figures and cleanup. */
interface PreparedRenderer {
  frame: TimedFrame;
  figures(): FrameFigures;
  image(): Uint8Array;
  dispose(): void;
}

function prepareEffectgraph(spec: BenchScene, width: number, height: number): PreparedRenderer {
  const device = createBrowserDevice(canvas(width, height), { antialias: false });
  const run = effectgraphFrame(device, spec);
  return {
    ...run,
    dispose: () => {
      run.dispose();
      device.dispose();
    },
  };
}

function prepareThree(spec: BenchScene, width: number, height: number): PreparedRenderer {
  const renderer = new THREE.WebGLRenderer({ canvas: canvas(width, height), antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  const { scene, camera } = threeScene(spec, width / height);
  const gl = renderer.getContext();
  const pixel = new Uint8Array(4);
  return {
    frame: () => {
      renderer.render(scene, camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    },
    figures: () => ({
      passes: 1,
      drawCalls: renderer.info.render.calls,
      programs: renderer.info.programs?.length ?? 0,
      triangles: renderer.info.render.triangles,
      gpuBytes: threeGeometryBytes(spec),
      gpuObjects: renderer.info.memory.geometries,
    }),
    image: () => {
      const pixels = new Uint8Array(width * height * 4);
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      return pixels;
    },
    dispose: () => {
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

function prepareRaw(spec: BenchScene, width: number, height: number): PreparedRenderer {
  const c = canvas(width, height);
  // The canvas three.js gets: depth, no stencil, no multisampling.
  const gl = c.getContext('webgl2', { antialias: false, depth: true, stencil: false, premultipliedAlpha: true });
  if (!gl) throw new Error('this Chromium offers no WebGL2 context');
  const run = rawFrame(gl, spec, width, height);
  return {
    ...run,
    dispose: () => {
      run.dispose();
      gl.getExtension('WEBGL_lose_context')?.loseContext();
    },
  };
}

const prepare: Record<RendererName, (spec: BenchScene, width: number, height: number) => PreparedRenderer> = {
  effectgraph: prepareEffectgraph,
  three: prepareThree,
  raw: prepareRaw,
};

window.bench = {
  info() {
    const gl = canvas(1, 1).getContext('webgl2', { antialias: true });
    if (!gl) throw new Error('this Chromium offers no WebGL2 context');
    const debug = gl.getExtension('WEBGL_debug_renderer_info');
    const renderer = String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    const version = String(gl.getParameter(gl.VERSION));
    const multisample = gl.getContextAttributes()?.antialias === true && (gl.getParameter(gl.SAMPLES) as number) > 1;
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return { backend: 'chromium', renderer, version, multisample };
  },

  timeScene(request) {
    const spec = benchScene(request.scene);
    const prepared = request.renderers.map((r) => [r, prepare[r](spec, request.width, request.height)] as const);
    try {
      const frames = Object.fromEntries(prepared.map(([r, p]) => [r, p.frame])) as Record<RendererName, TimedFrame>;
      const samples = timeInterleaved(frames, request);
      return prepared.map(([renderer, p]) => ({
        renderer,
        samples: samples[renderer],
        figures: p.figures(),
        image: toBase64(p.image()),
      }));
    } finally {
      for (const [, p] of prepared) p.dispose();
    }
  },

  timeKnob(request) {
    const { supersample, antialias } = request.setup;
    const device = createBrowserDevice(canvas(request.width * supersample, request.height * supersample), {
      antialias,
    });
    try {
      const { samples, pixels } = timeKnobValue(device, benchScene(request.scene), supersample, request);
      return { samples, pixels: toBase64(pixels) };
    } finally {
      device.dispose();
    }
  },
};
