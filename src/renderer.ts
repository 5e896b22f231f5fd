/**
 * The renderer with every effect: the core renderer given all built-in effect modules,
 * in the order that composes them (CSG, shadows, mirrors, surface shading,
 * physically based shading, transparency and highlighting).
 */
import type { GLDevice } from './gl/device.js';
import { csgEffects } from './techniques/csg/effects.js';
import { CoreRenderer } from './techniques/core/renderer.js';
import type { CoreRendererOptions } from './techniques/core/renderer-options.js';
import { highlightEffects } from './techniques/highlighting/effects.js';
import { mirrorEffects } from './techniques/mirrors/effects.js';
import { pbrEffects } from './techniques/shading/pbr-effects.js';
import { shadingEffects } from './techniques/shading/effects.js';
import { shadowEffectsWith } from './techniques/shadows/effects.js';
import { transparencyEffects } from './techniques/transparency/effects.js';

/** Options of a `Renderer`: a `CoreRenderer`'s without the module list, with the shadow module's option. */
export interface RendererOptions extends Omit<CoreRendererOptions, 'effects'> {
  /**
   * Apply shadow maps in the main pass's shading instead of a light pass per shadowed
   * light; default true. Up to four lights per frame are merged; shadow volumes always
   * need their own light pass. Off only to measure the difference.
   */
  mergeShadowLookups?: boolean;
}

/**
 * Renders scenes on one device with every effect. Bundles that need only some can use
 * `CoreRenderer` with the modules they need and leave the others' code out.
 */
export class Renderer extends CoreRenderer {
  /** A renderer for `device`; it makes its GPU objects on first use and after a context restore. */
  constructor(device: GLDevice, options: RendererOptions = {}) {
    const { mergeShadowLookups, ...core } = options;
    super(device, {
      ...core,
      effects: [
        csgEffects,
        shadowEffectsWith({ mergeShadowLookups: mergeShadowLookups ?? true }),
        mirrorEffects,
        shadingEffects,
        pbrEffects,
        transparencyEffects,
        highlightEffects,
      ],
    });
  }
}
