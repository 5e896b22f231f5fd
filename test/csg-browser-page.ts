/**
 * Browser side of the Chromium reference comparison (test/csg-browser.test.ts
 * bundles it): builds an OpenCSG test scene with the same fixtures, so the GPU draws
 * the very triangles and transforms the Node-side ray tracer sees, renders it with
 * renderCSG on a bare WebGL2 context through the same harness as the headless-gl
 * tests, and hands back both images of every frame. Frames are rendered one per
 * animation frame, so occlusion-query results of earlier frames can arrive.
 */
import type { CSGOptions, CSGReport } from '../src/csg/index.js';
import {
  dataScenePrimitives,
  gpuPrimitives,
  opencsgCases,
  releasePrimitives,
  turned,
  type DataScene,
  type OpenCSGCaseName,
} from './csg-fixtures.js';
import { CSGHarness, csgCanvasContext, toBase64 } from './csg-harness.js';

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
  /** Also shade each frame during the transfer (renderCSG's `shade`), for {@link BrowserFrame.inTransfer}. */
  alsoInTransfer?: boolean;
}

/** One frame: the three images (RGBA, rows bottom up, base64) and the reports. */
export interface BrowserFrame {
  shaded: string;
  depth: string;
  ids: string;
  reports: CSGReport[];
  ms: number;
  /** The same frame shaded during the transfer instead of by the EQUAL pass, where asked for. */
  inTransfer?: { shaded: string; ids: string; reports: CSGReport[] };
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
    harnesses.set(size, (h = new CSGHarness(csgCanvasContext(size), size)));
  }
  return h;
}

const nextFrame = () => new Promise<void>((resolve) => requestAnimationFrame(() => resolve()));

window.csgReference = {
  async render(c) {
    const h = harness(c.size ?? 160);
    const data = typeof c.scene === 'string' ? undefined : c.scene;
    const named = typeof c.scene === 'string' ? opencsgCases[c.scene] : undefined;
    const products = data ? dataScenePrimitives(data) : named!.products();
    const frames: BrowserFrame[] = [];
    for (let f = 0; f < (c.frames ?? 1); f++) {
      await nextFrame();
      const cam = data
        ? { viewProjection: new Float64Array(data.viewProjection) }
        : turned(named!.camera(), f * (c.turn ?? 0));
      const gpu = products.map((p) => gpuPrimitives(h, p, cam));
      const images = h.render(gpu, c.options);
      const fused = c.alsoInTransfer ? h.renderShadingInTransfer(gpu, c.options) : undefined;
      for (const p of gpu) releasePrimitives(h.gl, p);
      frames.push({
        shaded: toBase64(images.shaded),
        depth: toBase64(images.depth),
        ids: toBase64(images.ids),
        reports: images.reports,
        ms: images.ms,
        ...(fused
          ? { inTransfer: { shaded: toBase64(fused.shaded), ids: toBase64(fused.ids), reports: fused.reports } }
          : {}),
      });
    }
    return { frames, error: h.gl.getError() };
  },
};
