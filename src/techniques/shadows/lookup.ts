/**
 * What a shader needs to look a light's shadow up in a shadow map: the map, its kind
 * and the uniforms that take a view-space point into it. Shadow-map techniques make
 * one per light and frame; the standard shading applies it in that light's pass to
 * the shapes that are `Shadowed` by the light.
 */
import type { UniformValue } from '../../gl/program.js';
import type { ShadowChunks } from '../../shaders/chunks/shadowed-lights.js';
import type { PassView } from '../core/pass-view.js';

/** A light's shadow map, ready to be sampled. */
export interface ShadowMapLookup {
  /** A 2D map (directional and spot lights), a cube map (point lights) or a soft shadow's maps. */
  readonly kind: '2d' | 'cube' | 'soft';
  /** The depth texture, with hardware comparison enabled. */
  readonly texture: WebGLTexture;
  /** Soft shadows: the caster-distance and shadow-width textures. */
  readonly soft?: {
    /** Distance from the light to the nearest caster, per texel. */
    readonly casterDistance: WebGLTexture;
    /** The shadow-width map. */
    readonly width: WebGLTexture;
  };
  /** PCF taps per side of the filter grid. */
  readonly tapsPerSide: number;
  /** The GLSL that samples it (given with the lookup, so programs without shadows need none). */
  readonly chunks: ShadowChunks;
  /** The lookup's uniforms for points given in `view`'s view space. */
  uniforms(view: PassView): Record<string, UniformValue>;
}
