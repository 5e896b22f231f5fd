/**
 * TextureEdges on CSG solids. A solid's shapes are its primitives, whose meshes hold
 * only some of the solid's edges, and some edges that are not the solid's (where a
 * primitive runs through empty space or inside the material). So the solid is
 * evaluated alone into an image of the view — its depth by the CSG module (through
 * `CasterSolids`), each texel's primitive number with depth EQUAL — and two kinds of
 * edge are stroked from it: the primitives' own mesh edges where the solid's surface
 * passes through them (the texture-edges program with `SOLID_SURFACE`), and the curves
 * where one primitive cuts another, which no mesh holds (see solid-edges-program.ts).
 */
import { mat4, type ReadonlyMat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import { srgbColorToLinear } from '../../scene/color.js';
import type { Shape } from '../../scene/shape.js';
import type { TextureEdges } from '../../scene/texture-edges.js';
import {
  composeSolidCurvesProgram,
  composeSolidIdProgram,
  solidCurvesProgramKey,
  solidIdProgramKey,
} from '../../shaders/solid-edges-program.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import type { PassView } from '../core/pass-view.js';
import type { CasterSolids } from '../shadows/caster-solids.js';

/**
 * How far the solid's surface may lie from a primitive's edge, along the view axis, for
 * the edge to count as on it, in pixels' worth of distance at the edge's depth: the
 * texel sampled lies up to a pixel and a half beside the edge point, on a face
 * inclined up to about 70 degrees.
 */
export const SOLID_SURFACE_TOLERANCE = 4;

/**
 * Window-depth slack of the intersection-curve test: a few steps of the 24-bit depth
 * image, whose quantisation the linear extension of each side doubles.
 */
export const CURVE_DEPTH_EPSILON = 2 ** -22;

/** The shapes and solids under one TextureEdges in one view. */
interface Collected {
  readonly solids: CasterSolids;
  readonly shapes: { shape: Shape; worldMatrix: ReadonlyMat4 }[];
}

/** The solid's image in one view: primitive numbers in colour, window depth. */
export interface SolidImage {
  readonly ids: WebGLTexture;
  readonly depth: WebGLTexture;
}

/** Draws one primitive shape's edge quads, kept where they lie on the solid of `image`. */
export type DrawSolidEdges = (shape: Shape, worldMatrix: ReadonlyMat4, edges: TextureEdges, image: SolidImage) => void;

/** The CSG solids under TextureEdges, per view and attribute. */
export class SolidEdges {
  private readonly collected = new Map<string, Map<TextureEdges, Collected>>();

  constructor(private readonly services: FrameServices) {}

  /**
   * Collects `shape` for view `key` when it is part of a CSG solid, and says whether it
   * was (then its edges are stroked with its solid's, not as a plain shape's).
   */
  add(key: string, edges: TextureEdges, shape: Shape, engine: Engine): boolean {
    const { resources } = this.services;
    // Without the CSG module no shape is part of a solid.
    if (!resources.drawsCasterSolids) return false;
    let byAttribute = this.collected.get(key);
    if (!byAttribute) this.collected.set(key, (byAttribute = new Map()));
    let entry = byAttribute.get(edges);
    if (!entry) byAttribute.set(edges, (entry = { solids: resources.makeCasterSolids(), shapes: [] }));
    if (!entry.solids.add(shape, engine)) return false;
    entry.shapes.push({ shape, worldMatrix: Float64Array.from(engine.worldMatrix) as unknown as ReadonlyMat4 });
    return true;
  }

  /** Whether `shape` was collected for view `key` (as part of a solid). */
  holds(key: string, shape: Shape): boolean {
    for (const entry of this.collected.get(key)?.values() ?? [])
      if (entry.shapes.some((s) => s.shape === shape)) return true;
    return false;
  }

  /**
   * Strokes the solids collected for `key` into the bound framebuffer under the bound
   * state (depth-tested, blended): per attribute the solids' image, then their
   * primitives' edges on it (by `drawEdges`) and the curves where primitives cut each other.
   */
  stroke(key: string, view: PassView, drawEdges: DrawSolidEdges): void {
    const byAttribute = this.collected.get(key);
    if (!byAttribute) return;
    this.collected.delete(key);
    for (const [edges, entry] of byAttribute) {
      if (entry.solids.empty) continue;
      const target = this.evaluate(entry.solids, view);
      try {
        const image = { ids: target.colorTextures[0]!.handle, depth: target.depthTexture!.handle };
        for (const { shape, worldMatrix } of entry.shapes) drawEdges(shape, worldMatrix, edges, image);
        this.drawCurves(view, edges, image);
      } finally {
        this.services.targets.release(target);
      }
    }
  }

  /** Forgets what was collected (a pass that ended without stroking). */
  release(): void {
    this.collected.clear();
  }

  /** The solids' depth and primitive numbers in `view`, in a target of their own; the bound framebuffer is restored. */
  private evaluate(solids: CasterSolids, view: PassView): RenderTarget {
    const { resources, targets } = this.services;
    const { device } = resources;
    const { gl } = device;
    const { convention } = view;
    const restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const clipFromWorld = mat4.multiply(
      new Float64Array(16) as unknown as mat4,
      Float64Array.from(view.projection) as unknown as mat4,
      view.view as mat4,
    );
    const clip = (worldMatrix: ReadonlyMat4) =>
      Float32Array.from(mat4.multiply(new Float64Array(16) as unknown as mat4, clipFromWorld, worldMatrix));
    const target = targets.acquire(view.width, view.height, convention.depthFormat, { sampledDepth: true });
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
    device.state.push({
      viewport: [0, 0, view.width, view.height],
      scissor: { enabled: false },
      stencil: { test: false },
      depth: { test: true, write: true, func: convention.depthFunc },
      blend: { enabled: false },
      colorMask: [true, true, true, true],
    });
    try {
      // Typed arrays: headless-gl crashes on plain ones.
      gl.clearBufferfv(gl.COLOR, 0, new Float32Array([0, 0, 0, 0]));
      gl.clearBufferfi(gl.DEPTH_STENCIL, 0, convention.clearDepth, 0);
      // One number per primitive (a shape at a placement): a primitive met in several products is one surface.
      const numbers = new Map<string, number>();
      const program = resources.programs.get(solidIdProgramKey, composeSolidIdProgram);
      solids.draw(clip, (worldMatrix, shapes) => {
        const name = `${shapes.map((s) => s.id).join(',')}@${Array.from(worldMatrix).join(',')}`;
        let id = numbers.get(name);
        if (id === undefined) numbers.set(name, (id = numbers.size + 1));
        program.use();
        program.set({ uClipFromObject: clip(worldMatrix), uId: id });
        for (const shape of shapes) {
          resources.meshes.draw(shape.geometry);
          resources.countDraw(shape.geometry.triangleCount);
        }
      });
    } finally {
      device.state.pop();
      gl.bindFramebuffer(gl.FRAMEBUFFER, restore);
    }
    return target;
  }

  private drawCurves(view: PassView, edges: TextureEdges, image: SolidImage): void {
    const { resources } = this.services;
    const program = resources.programs.get(solidCurvesProgramKey(view.output), () =>
      composeSolidCurvesProgram(view.output),
    );
    program.use();
    program.setTexture('uSolidIds', image.ids);
    program.setTexture('uSolidDepth', image.depth);
    program.set({
      uColor: srgbColorToLinear(edges.color),
      uHalfWidth: edges.width / 2,
      uEpsilon: CURVE_DEPTH_EPSILON,
    });
    resources.device.state.flush();
    resources.device.gl.bindVertexArray(null);
    resources.device.gl.drawArrays(resources.device.gl.TRIANGLES, 0, 3);
    resources.countDraw(1);
  }
}
