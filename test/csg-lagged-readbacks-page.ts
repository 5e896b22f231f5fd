/**
 * Browser side of test/csg-lagged-readbacks-browser.test.ts: renders an OpenCSG test
 * scene with renderCSG on a bare WebGL2 context, one frame per animation frame (so
 * fences and occlusion queries of earlier frames can signal), through the same harness
 * as the other CSG tests, and hands back each frame's images and reports with the
 * number of pixel-pack buffers alive, counted by wrapping the context's buffer calls.
 */
import type { CSGOptions, CSGReport, Primitive } from '../src/csg/index.js';
import {
  cubeMesh,
  gpuPrimitives,
  opencsgCases,
  releasePrimitives,
  turned,
  type OpenCSGCaseName,
  type ScenePrimitive,
} from './csg-fixtures.js';
import { CSGHarness, csgCanvasContext, toBase64 } from './csg-harness.js';

/** A run: a scene, a setting, one view angle per frame, and what changes when. */
export interface LaggedCase {
  scene: OpenCSGCaseName;
  options: CSGOptions;
  size: number;
  /** Radians the view is turned about the vertical, per frame (one entry per frame). */
  angles: number[];
  /** From frame `frame` on, primitive `primitive` of product `product` draws a cube, with the bounds it had. */
  swap?: { frame: number; product: number; primitive: number };
  /** Primitives without geometry keys: renderCSG reuses no readback. */
  keyless?: boolean;
  /** PACK_ALIGNMENT set before each frame's renderCSG calls. */
  packAlignment?: number;
  /** From frame `frame` on, polygon offset (`factor`, `units`) is on during renderCSG. */
  polygonOffset?: { frame: number; factor: number; units: number };
  /** From frame `throwFrom` on, a primitive's draw throws once a pixel-pack buffer was made in the frame. */
  throwFrom?: number;
  /** The products rendered each frame, by index, in order (default: each once). */
  order?: number[];
}

/** One frame: the depth attachment and the shaded image (RGBA, rows bottom up, base64), the reports, and buffers. */
export interface LaggedFrame {
  depth: string;
  shaded: string;
  reports: CSGReport[];
  /** Pixel-pack buffers alive after the frame. */
  livePackBuffers: number;
  /** Pixel-pack buffers created during the frame. */
  createdPackBuffers: number;
  /** renderCSG alone, until a 1-pixel readback finished it (ms). */
  ms: number;
  /** What a draw callback threw (the frame has no images then). */
  thrown?: string;
  /** PACK_ALIGNMENT after the frame. */
  packAlignment: number;
}

declare global {
  interface Window {
    csgLagged: { render(c: LaggedCase): Promise<{ frames: LaggedFrame[]; error: number }> };
  }
}

/** A context whose buffers bound to PIXEL_PACK_BUFFER are counted until deleted. */
function countingContext(size: number): { gl: WebGL2RenderingContext; live: Set<WebGLBuffer>; created: () => number } {
  const gl = csgCanvasContext(size);
  const live = new Set<WebGLBuffer>();
  let created = 0;
  const bind = gl.bindBuffer.bind(gl);
  const remove = gl.deleteBuffer.bind(gl);
  gl.bindBuffer = (target: GLenum, buffer: WebGLBuffer | null) => {
    if (target === gl.PIXEL_PACK_BUFFER && buffer && !live.has(buffer)) {
      live.add(buffer);
      created++;
    }
    bind(target, buffer);
  };
  gl.deleteBuffer = (buffer: WebGLBuffer | null) => {
    if (buffer) live.delete(buffer);
    remove(buffer);
  };
  return { gl, live, created: () => created };
}

const nextFrame = () => new Promise<void>((resolve) => requestAnimationFrame(() => resolve()));

window.csgLagged = {
  // Each run gets a context of its own: nothing cached by an earlier run is reused.
  async render(c) {
    const { gl, live, created } = countingContext(c.size);
    const h = new CSGHarness(gl, c.size);
    const named = opencsgCases[c.scene];
    const products = named.products();
    const cube = cubeMesh();
    const frames: LaggedFrame[] = [];
    for (let f = 0; f < c.angles.length; f++) {
      await nextFrame();
      const cam = turned(named.camera(), c.angles[f]!);
      const uploaded: Primitive[][] = [];
      const gpu = products.map((product, p) => {
        const swap = c.swap && f >= c.swap.frame && c.swap.product === p ? c.swap.primitive : -1;
        const scene: ScenePrimitive[] = product.map((s, i) => (i === swap ? { ...s, mesh: cube } : s));
        const drawn = gpuPrimitives(h, scene, cam);
        const original = swap >= 0 ? gpuPrimitives(h, product, cam) : drawn;
        uploaded.push(drawn, ...(swap >= 0 ? [original] : []));
        // The swapped primitive keeps the bounds it had: only the geometry key tells the change.
        return drawn.map((q, i): Primitive => {
          const { geometryKey, ...rest } = q;
          return {
            ...rest,
            ...(i === swap ? { bounds: original[i]!.bounds } : {}),
            ...(c.keyless ? {} : { geometryKey }),
          };
        });
      });
      const before = created();
      const throwing = c.throwFrom !== undefined && f >= c.throwFrom;
      const calls = (c.order ?? gpu.map((_, i) => i)).map((i) =>
        gpu[i]!.map(
          (q): Primitive => ({
            ...q,
            draw: (g) => {
              if (throwing && created() > before) throw new Error('draw failed after a copy');
              q.draw(g);
            },
          }),
        ),
      );
      const offset = c.polygonOffset && f >= c.polygonOffset.frame ? c.polygonOffset : undefined;
      let thrown: string | undefined;
      let images: ReturnType<CSGHarness['render']> | undefined;
      try {
        images = h.render(calls, c.options, () => {
          if (c.packAlignment) gl.pixelStorei(gl.PACK_ALIGNMENT, c.packAlignment);
          if (offset) {
            gl.enable(gl.POLYGON_OFFSET_FILL);
            gl.polygonOffset(offset.factor, offset.units);
          } else gl.disable(gl.POLYGON_OFFSET_FILL);
        });
      } catch (e) {
        thrown = String(e);
      }
      const packAlignment = Number(gl.getParameter(gl.PACK_ALIGNMENT));
      // The harness reads its images with the default alignment.
      gl.pixelStorei(gl.PACK_ALIGNMENT, 4);
      gl.disable(gl.POLYGON_OFFSET_FILL);
      for (const p of uploaded) releasePrimitives(gl, p);
      frames.push({
        depth: images ? toBase64(images.depth) : '',
        shaded: images ? toBase64(images.shaded) : '',
        reports: images?.reports ?? [],
        livePackBuffers: live.size,
        createdPackBuffers: created() - before,
        ms: images?.ms ?? 0,
        ...(thrown ? { thrown } : {}),
        packAlignment,
      });
    }
    const error = gl.getError();
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return { frames, error };
  },
};
