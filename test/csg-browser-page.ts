/**
 * Browser side of the Chromium reference comparison (test/csg-browser.test.ts
 * bundles it): builds an OpenCSG test scene with the same fixtures, so the GPU draws
 * the very triangles and transforms the Node-side ray tracer sees, renders it with
 * renderCSG on a bare WebGL2 context through the same harness as the headless-gl
 * tests, and hands back both images of every frame. Frames are rendered one per
 * animation frame, so occlusion-query results of earlier frames can arrive.
 */
import type { CSGOperation, CSGOptions, CSGReport } from '../src/csg/index.js';
import {
  gpuPrimitives,
  opencsgCases,
  releasePrimitives,
  turned,
  type OpenCSGCaseName,
  type ScenePrimitive,
} from './csg-fixtures.js';
import { CSGHarness, toBase64 } from './csg-harness.js';

/** A scene sent as data (OpenCSG's exact scenes, read from files in Node), seen by one fixed camera. */
export interface DataScene {
  /** Names the scene and its view in logs and the reference cache. */
  readonly name: string;
  readonly products: readonly (readonly {
    readonly name: string;
    /** The mesh's float32 positions, base64. */
    readonly positions: string;
    readonly model: readonly number[];
    readonly operation: CSGOperation;
    readonly convexity: number;
  }[])[];
  readonly viewProjection: readonly number[];
  /** The camera's near plane cuts primitives (the Node side checks for native clamping). */
  readonly nearCut?: boolean;
}

/** A scene of the comparison by name (or as data), a setting, and how many frames with what motion. */
export interface BrowserCase {
  scene: OpenCSGCaseName | DataScene;
  options: CSGOptions;
  /** Frames, each in its own animation frame; default 1. */
  frames?: number;
  /** Radians the view turns about the vertical per frame; default 0 (a still view; the only one for a data scene). */
  turn?: number;
  /** Viewport side; default 160. */
  size?: number;
}

/** One frame: the three images (RGBA, rows bottom up, base64) and the reports. */
export interface BrowserFrame {
  shaded: string;
  depth: string;
  ids: string;
  reports: CSGReport[];
  ms: number;
}

/** What the page returns for a case. */
export interface BrowserResult {
  frames: BrowserFrame[];
  error: number;
}

declare global {
  interface Window {
    csgReference: { render(c: BrowserCase): Promise<BrowserResult> };
  }
}

const harnesses = new Map<number, CSGHarness>();
function harness(size: number): CSGHarness {
  let h = harnesses.get(size);
  if (!h) {
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = size;
    const gl = canvas.getContext('webgl2', {
      antialias: false,
      depth: true,
      stencil: true,
      preserveDrawingBuffer: true,
    })!;
    harnesses.set(size, (h = new CSGHarness(gl, size)));
  }
  return h;
}

const nextFrame = () => new Promise<void>((resolve) => requestAnimationFrame(() => resolve()));

window.csgReference = {
  async render(c) {
    const h = harness(c.size ?? 160);
    const data = typeof c.scene === 'string' ? undefined : c.scene;
    const named = typeof c.scene === 'string' ? opencsgCases[c.scene] : undefined;
    const products = data ? fromData(data) : named!.products();
    const frames: BrowserFrame[] = [];
    for (let f = 0; f < (c.frames ?? 1); f++) {
      await nextFrame();
      const cam = data
        ? { viewProjection: new Float64Array(data.viewProjection) }
        : turned(named!.camera(), f * (c.turn ?? 0));
      const gpu = products.map((p) => gpuPrimitives(h, p, cam));
      const images = h.render(gpu, c.options);
      for (const p of gpu) releasePrimitives(h.gl, p);
      frames.push({
        shaded: toBase64(images.shaded),
        depth: toBase64(images.depth),
        ids: toBase64(images.ids),
        reports: images.reports,
        ms: images.ms,
      });
    }
    return { frames, error: h.gl.getError() };
  },
};

/** The scene primitives of a data scene (its meshes decoded once per product list). */
function fromData(data: DataScene): ScenePrimitive[][] {
  const meshes = new Map<string, { positions: Float32Array }>();
  const mesh = (base64: string) => {
    let m = meshes.get(base64);
    if (!m) {
      const bytes = Uint8Array.from(atob(base64), (ch) => ch.charCodeAt(0));
      meshes.set(base64, (m = { positions: new Float32Array(bytes.buffer) }));
    }
    return m;
  };
  return data.products.map((product) =>
    product.map((p) => ({
      name: p.name,
      mesh: mesh(p.positions),
      model: new Float32Array(p.model),
      operation: p.operation,
      convexity: p.convexity,
    })),
  );
}
