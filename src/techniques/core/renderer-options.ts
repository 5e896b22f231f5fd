/**
 * The options of renderers and of one `render` call, and the figures a frame reports.
 */
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { Attribute } from '../../scene/attribute.js';
import type { Shader } from '../shading/shader.js';
import type { DepthConventionName } from './depth-convention.js';
import type { EffectModule } from './effect-module.js';
import type { FrameServices } from './frame-services.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { Technique } from './technique.js';
import type { FrameReport } from './technique-processor.js';

/** Options of a renderer, whatever its effect modules. */
export interface CoreRendererOptions {
  /**
   * Use this depth convention instead of the best one the context supports (for
   * measurements and comparisons; see `chooseDepthConvention`).
   */
  depthConvention?: DepthConventionName;
  /**
   * Techniques of your own, made for each frame from the frame's services (return
   * null to take no part). They join the frame's plan like the built-in ones.
   */
  techniques?: readonly TechniqueFactory[];
  /**
   * Local techniques of your own: given a surface-shading attribute, return the
   * shader that evaluates it, or null to leave it to the built-in ones.
   */
  shaders?: readonly ShaderFactory[];
  /**
   * View-frustum culling per pass (docs/culling.md); default true: a bounding
   * volume hierarchy over the shapes' world bounds answers each pass's view.
   * `'brute-force'` tests every shape's box instead, false culls nothing; both only to
   * measure the difference (the images are the same).
   */
  culling?: boolean | 'brute-force';
  /**
   * Draw the main pass's opaque standard-shaded shapes grouped by lights, texture,
   * material and mesh instead of in traversal order (src/techniques/core/state-sorting.ts);
   * default false. Exactly coplanar faces may then resolve the other way.
   */
  stateSorting?: boolean;
  /**
   * With state sorting, draw each run of sorted shapes that share mesh, material,
   * texture, lights and shading options as one instanced draw, each instance with its
   * own model-view matrix; default false. Implies `stateSorting`.
   */
  instancing?: boolean;
  /**
   * The effect modules the renderer evaluates besides the core's standard shading and
   * global effects (none by default), e.g. `[shadowEffects, mirrorEffects]`. Modules
   * that draw in the same phase of the frame draw in this order.
   */
  effects?: readonly EffectModule[];
  /**
   * Bytes of GPU memory (counted as in `stats.gpuBytes`) above which the renderer
   * frees cached GPU copies that the last frame did not use — meshes, textures, shadow
   * maps, shadow volumes, edge buffers, environment cubes — those unused longest
   * first, at the end of a `render()`. Default 512 MiB; `Infinity` for none. Without a
   * budget a copy is kept for 120 frames after its last use, so an application that
   * shows many different scenes in turn holds every one of them for two seconds; with
   * it, memory stays near the budget. What the last four `render()` calls used is never
   * freed, however large, so several views per animation frame do not upload each
   * other's copies again.
   */
  gpuMemoryBudget?: number;
}

/** Makes the local technique for a surface-shading attribute, or null if it is not this factory's. */
export type ShaderFactory = (attribute: Attribute, resources: RenderResources) => Shader | null;

/** Makes a technique for one frame, or null when the frame does not need it. */
export type TechniqueFactory = (services: FrameServices) => Technique | null;

/** Options of one `render` call. */
export interface RenderOptions {
  /**
   * Draw into this target instead of the canvas. An `srgba8` or float colour target
   * receives linear light and blends correctly; an `rgba8` one receives sRGB values.
   * Colour is premultiplied by alpha, as the canvas expects it.
   */
  target?: RenderTarget | null;
}

/** What the last frame did. */
export interface RenderStats {
  /** Passes of the scene the TechniqueProcessor ran. */
  passes: number;
  /** Full-screen passes of the global effects and the copy to the canvas. */
  globalPasses: number;
  /** Draw calls of every pass, full-screen ones included. */
  drawCalls: number;
  /** Triangles those draw calls sent. */
  triangles: number;
  /** Render-state calls sent to GL during the frame (enable, depthFunc, blendFunc, …). */
  stateChanges: number;
  /** Programs this renderer has compiled and alive on the current context. */
  programs: number;
  /** Live textures on the device. */
  textures: number;
  /** Live render targets on the device. */
  renderTargets: number;
  /** GPU bytes held by the device's live buffers, textures and renderbuffers. */
  gpuBytes: number;
  /** Times the scene was evaluated (sub-frames of depth of field, stereo eyes, …; 1 without global effects). */
  sceneEvaluations: number;
  /** Sub-frames in the image of the outermost accumulating effect (progressive ones grow over frames); 0 without one. */
  accumulatedSamples: number;
  /** Shadow maps and environment cubes rendered during the frame (cached ones are not rendered again). */
  dynamicTextureRenders: number;
  /** Shape instances the passes left out because they lay outside the pass's view, summed over the passes counted in `passes` (the last scene evaluation). */
  culledShapes: number;
  /**
   * Passes counted in `passes` that drew the shape instances recorded by an earlier
   * frame's traversal instead of traversing the scene (it stood still; see docs/architecture.md).
   */
  replayedPasses: number;
  /**
   * Replayed passes that ran from the draw list recorded in an earlier frame: the same
   * draws sent again, without resolving each instance's shading, opaque shapes that
   * cannot tie in depth nearest first (see docs/architecture.md).
   */
  drawListPasses: number;
}

/** The figures of a renderer before its first frame. */
export function emptyStats(): RenderStats {
  return {
    passes: 0,
    globalPasses: 0,
    drawCalls: 0,
    triangles: 0,
    stateChanges: 0,
    programs: 0,
    textures: 0,
    renderTargets: 0,
    gpuBytes: 0,
    sceneEvaluations: 0,
    accumulatedSamples: 0,
    dynamicTextureRenders: 0,
    culledShapes: 0,
    replayedPasses: 0,
    drawListPasses: 0,
  };
}

/** Sets the figures that the last frame's report and the renderer's resources give. */
export function collectStats(
  stats: RenderStats,
  report: FrameReport,
  globalPasses: number,
  resources: RenderResources,
): void {
  const { device } = resources;
  stats.passes = report.passes.length;
  stats.globalPasses = globalPasses;
  stats.drawCalls = resources.counters.drawCalls;
  stats.triangles = resources.counters.triangles;
  stats.stateChanges = device.state.changes;
  stats.programs = resources.programs.size;
  stats.textures = device.resources.count('texture');
  stats.renderTargets = device.resources.count('framebuffer');
  stats.gpuBytes = device.resources.byteSize();
  stats.culledShapes = report.passes.reduce((n, p) => n + p.shapesCulled, 0);
  stats.replayedPasses = report.passes.reduce((n, p) => n + (p.replayed ? 1 : 0), 0);
}
