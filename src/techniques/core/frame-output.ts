/**
 * Where a frame is drawn: straight into the bound target or canvas when that gives the
 * same image — an effect-free frame goes into the canvas, the fragment shader encoding
 * sRGB — otherwise into an sRGB frame target that the global-effect chain then
 * writes out. Colour must be blended in linear light, which only an sRGB or float
 * target stores — or a canvas whose drawing buffer WebGL's drawingBufferStorage made
 * sRGB-encoded, which then takes the frame target's place. A multisampled canvas is drawn into directly only when nothing needs the
 * frame target; otherwise the frame is single-sampled, because blending in the canvas's
 * sRGB values would give another image (a mirror floor 12 levels darker).
 * Techniques of an application's own (the `techniques` option) may add light passes,
 * so they keep the frame target; shaders of its own do not.
 */
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { ChainOutput } from '../global/multi-scene-renderer.js';
import type { ColorOutput } from './pass-view.js';

/** What the frame's effects need of its target. */
export interface FrameNeeds {
  /** The target of the `render` call, or null for the canvas. */
  readonly target: RenderTarget | null;
  /** Whether the scene declares global effects. */
  readonly globalEffects: boolean;
  /** Whether light passes add radiance (only right in linear light). */
  readonly lightPasses: boolean;
  /** Whether passes blend colour over colour. */
  readonly blends: boolean;
  /** Whether passes copy the frame's depth into textures. */
  readonly copiesDepth: boolean;
  /** Whether passes copy colour from the frame into textures (only a single-sampled canvas allows it). */
  readonly copiesColor: boolean;
  /** Whether the canvas is multisampled. */
  readonly canvasMultisampled: boolean;
  /** Whether the canvas has an alpha channel (true when drawing into a target of the application's). */
  readonly canvasAlpha: boolean;
  /** Whether the canvas's drawing buffer can be made sRGB-encoded (WebGL's `drawingBufferStorage`). */
  readonly canvasCanStoreSrgb: boolean;
  /** Whether the scene's background is opaque. */
  readonly opaqueBackground: boolean;
  /** Whether float targets blend (EXT_float_blend). */
  readonly floatBlend: boolean;
  /** The frame target's depth format, for the note. */
  readonly depthFormat: string;
  /** Whether a module asks for a depth convention of its own (CSG). */
  readonly ownDepthConvention: boolean;
  /** Whether the renderer has techniques of the user's own, which may add light passes. */
  readonly customTechniques: boolean;
  /** The camera's far/near ratio (0 for an orthographic camera, whose depth is linear). */
  readonly depthRange: number;
}

/**
 * The largest far/near ratio for which a frame is drawn with the canvas's 24-bit depth
 * instead of the frame target's float depth: 24 bits resolve about `ratio × 6e-8` of the
 * distance at the far plane, and in test/extreme-cases.test.ts's z-fighting table
 * (planes 0.001 apart at 100 units) the canvas's depth holds at 1e3 and fails at 1e4.
 */
const CANVAS_DEPTH_RANGE = 1e3;

/**
 * Why a frame drawn for the canvas needs the sRGB frame target (linear-light blending,
 * a depth copy, or global effects reading the image); empty when it can be drawn into
 * the canvas directly.
 */
function frameTargetNeeds(needs: FrameNeeds): string[] {
  return [...otherNeeds(needs), ...linearLightNeeds(needs)];
}

/** The reasons for the frame target that only ask for blending in linear light, which an sRGB canvas gives too. */
function linearLightNeeds(needs: FrameNeeds): string[] {
  const reasons: string[] = [];
  if (needs.lightPasses) reasons.push('shadowed lights add light passes, which blend in linear light');
  if (needs.blends)
    reasons.push('passes blend colour over colour (glass, mirror surfaces, halos, strokes) in linear light');
  if (needs.customTechniques) reasons.push('techniques of your own may add light passes, which blend in linear light');
  return reasons;
}

/** The reasons for the frame target that an sRGB canvas does not answer. */
function otherNeeds(needs: FrameNeeds): string[] {
  const reasons: string[] = [];
  if (needs.globalEffects) reasons.push('global effects read the frame');
  if (needs.copiesDepth) reasons.push("depth peeling or alternatives copy the frame's depth");
  if (needs.copiesColor && needs.canvasMultisampled)
    reasons.push('stencil mirrors copy their reflection from the canvas, which a multisampled canvas does not allow');
  // WebGL copies a buffer without alpha into no RGBA texture (INVALID_OPERATION, a black copy).
  if (needs.copiesColor && !needs.canvasAlpha)
    reasons.push('stencil mirrors copy their reflection from the canvas, which a canvas without alpha does not allow');
  if (needs.ownDepthConvention) reasons.push('CSG needs its own depth convention in a target of its format');
  if (needs.depthFormat !== 'depth24-stencil8' && needs.depthRange > CANVAS_DEPTH_RANGE)
    reasons.push(
      `the camera's far/near ratio ${needs.depthRange.toExponential(0)} needs the ${needs.depthFormat} depth beyond the canvas's 24 bits`,
    );
  return reasons;
}

/** The frame's route: the scene drawn straight into `into`, or through the global-effect chain into `output`. */
export type FrameRoute =
  | {
      readonly kind: 'scene';
      readonly into: RenderTarget | null;
      readonly output: ColorOutput;
      /** Drawn into the canvas made sRGB-encoded (into is null). */
      readonly srgbCanvas?: true;
      readonly note: string;
    }
  | { readonly kind: 'chain'; readonly output: ChainOutput; readonly note: string };

/** Chooses the route of a frame with these needs; `note` says it for `explain()`. */
export function routeFrame(needs: FrameNeeds): FrameRoute {
  const { target, globalEffects, lightPasses, canvasMultisampled } = needs;
  if (target) {
    const format = target.colorTextures[0]?.format;
    // rgba32f blends only with EXT_float_blend; without it blended passes go through the frame target.
    const blends = lightPasses || needs.blends;
    const blendable = !(format === 'rgba8' && lightPasses) && !(format === 'rgba32f' && blends && !needs.floatBlend);
    if ((!globalEffects && blendable) || format === 'srgba8') {
      // A target that stores linear light gets it directly; a plain rgba8 one gets sRGB.
      const output: ColorOutput = format === 'rgba8' ? 'srgb' : 'linear';
      const note = `draws into the target "${target.label}" (${format}, ${output === 'linear' ? 'linear light' : 'sRGB values'})`;
      return globalEffects
        ? { kind: 'chain', output: { kind: 'target', target }, note }
        : { kind: 'scene', into: target, output, note };
    }
    return {
      kind: 'chain',
      output: { kind: 'target', target },
      note: `draws into an sRGB frame target, then into "${target.label}"`,
    };
  }
  const reasons = frameTargetNeeds(needs);
  if (reasons.length === 0) {
    // Nothing blends or reads the frame: the frame target and its copy would be pure
    // cost, and a multisampled canvas keeps its samples.
    return {
      kind: 'scene',
      into: null,
      output: 'srgb',
      note: `draws into the ${canvasMultisampled ? 'multisampled ' : ''}canvas directly (its 24-bit depth; sRGB encoded by the fragment shader): no declared effect needs the sRGB frame target`,
    };
  }
  const linear = linearLightNeeds(needs);
  // An sRGB drawing buffer blends in linear light as the frame target does, with the same
  // 8-bit sRGB storage, so the image is the same without the target and its copy. The
  // present pass encodes colour before its product with alpha, the GPU after it: only an
  // opaque background keeps alpha 1, where the two agree.
  if (
    linear.length === reasons.length &&
    needs.canvasCanStoreSrgb &&
    // WebGL copies an sRGB buffer into no RGBA8 texture, which stencil mirrors copy into.
    !needs.copiesColor &&
    !canvasMultisampled &&
    needs.canvasAlpha &&
    needs.opaqueBackground
  ) {
    return {
      kind: 'scene',
      into: null,
      output: 'linear',
      srgbCanvas: true,
      note: `draws into the canvas with an sRGB-encoded drawing buffer (its 24-bit depth), because ${linear.join('; ')}`,
    };
  }
  const note = `draws into an sRGB frame target (${needs.depthFormat} depth), then copies it to the canvas, because ${reasons.join('; ')}${canvasMultisampled ? ' (single-sampled)' : ''}`;
  return { kind: 'chain', output: { kind: 'canvas' }, note };
}
