/**
 * The post filters of the chain that look at more than one pixel or at depth:
 * Gaussian blur, sharpening, depth-discontinuity edges, tone mapping and depth of
 * field from the depth buffer. Each draws `source` (and maybe the scene's depth) into
 * `into` and says in a sentence what it did, for `explain()`.
 */
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { GpuTexture } from '../../gl/texture.js';
import type { UniformValue } from '../../gl/program.js';
import { DepthOfField } from '../../scene/accumulation-effects.js';
import type { Camera } from '../../scene/camera.js';
import type { GlobalEffect } from '../../scene/global-effects.js';
import {
  BlurFilter,
  DepthEdgesFilter,
  SharpenFilter,
  ToneMapping,
  type ToneMappingOperator,
} from '../../scene/image-filters.js';

const toneCurveNames: Record<ToneMappingOperator, string> = {
  aces: 'ACES (Narkowicz fit)',
  reinhard: 'Reinhard',
  agx: 'AgX (Wrensch fit)',
  neutral: 'Khronos PBR Neutral',
};
import { DOF_TAPS } from '../../shaders/global-effect-programs.js';
import type { DepthConvention } from '../core/depth-convention.js';
import { drawEffectPass } from './pass.js';
import { premultipliedColor } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';
import { lensSample } from './sample-patterns.js';

/** Largest circle of confusion the image-based depth of field gathers, in pixels. */
export const MAX_COC_RADIUS = 16;

/** What a filter needs besides its images. */
export interface FilterContext {
  readonly resources: RenderResources;
  readonly camera: Camera;
  readonly convention: DepthConvention;
  /** A scratch image of the source's size (the blur's intermediate pass). */
  readonly scratch: () => { target: RenderTarget; release: () => void };
}

/** Whether `effect` is a filter of this file. */
export function isImageFilter(effect: GlobalEffect): boolean {
  return (
    effect instanceof BlurFilter ||
    effect instanceof SharpenFilter ||
    effect instanceof DepthEdgesFilter ||
    effect instanceof ToneMapping ||
    (effect instanceof DepthOfField && effect.mode === 'image')
  );
}

/** Whether `effect` reads the scene's depth. */
export function readsDepth(effect: GlobalEffect): boolean {
  return effect instanceof DepthEdgesFilter || (effect instanceof DepthOfField && effect.mode === 'image');
}

let dofTaps: Float32Array | undefined;

function depthUniforms(context: FilterContext): Record<string, UniformValue> {
  const { camera, convention } = context;
  return {
    uClip: [camera.near, camera.far],
    uOrthographic: camera.orthographic,
    uReversed: convention.clearDepth === 0,
  };
}

/** Draws `effect` over `source` into `into`; `depth` is the scene's depth when the filter reads it. */
export function applyImageFilter(
  effect: GlobalEffect,
  source: RenderTarget,
  depth: GpuTexture | null,
  into: RenderTarget,
  context: FilterContext,
): string {
  const { resources } = context;
  const image = source.colorTextures[0]!;
  if (effect instanceof BlurFilter) {
    const radius = Math.ceil(effect.radius),
      sigma = effect.radius / 2;
    const scratch = context.scratch();
    try {
      drawEffectPass(
        resources,
        'blur',
        scratch.target,
        { uDirection: [1, 0], uRadius: radius, uSigma: sigma },
        { uSource: image },
      );
      drawEffectPass(
        resources,
        'blur',
        into,
        { uDirection: [0, 1], uRadius: radius, uSigma: sigma },
        { uSource: scratch.target.colorTextures[0]! },
      );
    } finally {
      scratch.release();
    }
    return `a separable Gaussian, sigma ${sigma} px, ${2 * radius + 1} taps per direction in two passes`;
  }
  if (effect instanceof SharpenFilter) {
    drawEffectPass(resources, 'sharpen', into, { uAmount: effect.amount }, { uSource: image });
    return `unsharp mask, amount ${effect.amount}, 3x3 binomial blur`;
  }
  if (effect instanceof ToneMapping) {
    drawEffectPass(resources, `tone-map-${effect.operator}`, into, { uExposure: effect.exposure }, { uSource: image });
    return `${toneCurveNames[effect.operator]} curve after exposure x${effect.exposure}`;
  }
  if (!depth) throw new Error(`${effect.label()}: no depth texture reached the filter`);
  if (effect instanceof DepthEdgesFilter) {
    drawEffectPass(
      resources,
      'depth-edges',
      into,
      {
        ...depthUniforms(context),
        uEdgeColor: premultipliedColor(effect.color, 'linear'),
        uThreshold: effect.threshold,
      },
      { uSource: image, uDepth: depth },
    );
    return `edges where the distance jumps by more than ${effect.threshold} of the nearer one, from the depth buffer`;
  }
  if (effect instanceof DepthOfField) {
    if (!dofTaps) {
      dofTaps = new Float32Array(2 * DOF_TAPS);
      for (let i = 0; i < DOF_TAPS; i++) dofTaps.set(lensSample(i), 2 * i);
    }
    const projection = context.convention.projection(context.camera, source.width / source.height);
    drawEffectPass(
      resources,
      'depth-of-field',
      into,
      {
        ...depthUniforms(context),
        uFocus: effect.focusDistance,
        uLensRadius: effect.aperture / 2,
        uPixelScale: (projection[0]! * source.width) / 2,
        uMaxRadius: MAX_COC_RADIUS,
        uTaps: dofTaps,
      },
      { uSource: image, uDepth: depth },
    );
    return `one view blurred by each pixel's circle of confusion from the depth buffer (${DOF_TAPS} taps, radius at most ${MAX_COC_RADIUS} px)`;
  }
  throw new TypeError(`${effect.label()}: no technique evaluates this filter`);
}
