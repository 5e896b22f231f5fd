/** How one draw of the standard shading shades. */
import type { CSGVisibility } from '../../csg/visibility.js';
import type { Light } from '../../scene/light.js';
import type { ShadowMapLookup } from '../shadows/lookup.js';
import type { ReflectionLookup } from '../mirrors/reflection-lookup.js';

/** Options of one shading draw. */
export interface ShadingOptions {
  /** Single-light pass: only this light's contribution, without ambient and emissive light. */
  readonly singleLight?: Light;
  /** Lights left out (the main pass leaves out lights that techniques add in single-light passes). */
  readonly excludedLights?: ReadonlySet<Light>;
  /** Write alpha 1 (opaque passes) instead of the material's alpha (blended passes). */
  readonly opaque: boolean;
  /**
   * Which faces of a double-sided material to draw (single-sided ones always draw
   * their front); default both. Sorted transparency draws the back, then the front.
   */
  readonly faces?: 'both' | 'front' | 'back';
  /** Single-light passes: the light's shadow map, for a shape that receives its shadow. */
  readonly shadow?: ShadowMapLookup;
  /**
   * Full-shading passes: lights whose shadow lookup is merged into this pass,
   * with their maps — only lights whose shadow the shape receives.
   */
  readonly shadowedLights?: ReadonlyMap<Light, ShadowMapLookup>;
  /**
   * The shape is a mirror whose reflection is a texture: full-shading passes mix its
   * colour with the reflection by the mirror's brightness — looked up in a cube along
   * the reflected ray (environment mirrors) or at the fragment's screen position (a
   * planar mirror's reflected view) — and single-light passes scale its light by
   * 1 − brightness.
   */
  readonly reflection?: ReflectionLookup;
  /**
   * CSG shading: draw with this clip-from-object matrix (the one the CSG
   * library rasterised with), both faces lit two-sided — a subtracted primitive shows
   * its back faces — and no face culling.
   */
  readonly csg?: {
    /** Object → clip, float32, exactly as the CSG library drew the primitive. */
    readonly clipFromObject: Float32Array;
    /**
     * Shading during the CSG library's visibility transfer (renderCSG's `shade`): the
     * program tests visibility itself, and the face culling the library set stands.
     */
    readonly visibility?: CSGVisibility;
  };
  /**
   * Depth peeling: only fragments behind this depth texture (the previous
   * layer, the frame's depth format) are drawn; `farther` is +1 when larger depth is
   * farther, −1 under reversed-Z; `epsilon` absorbs fixed-point rounding.
   */
  readonly peel?: {
    /** The previous layer's depth. */
    readonly depth: WebGLTexture;
    /** +1 when larger depth is farther, −1 under reversed-Z. */
    readonly farther: 1 | -1;
    /** Depth difference still counted as the same layer. */
    readonly epsilon: number;
  };
}
