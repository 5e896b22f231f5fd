/**
 * The base of the NPR shaders: each draws with a lighting variant of the
 * standard program in full-shading passes, with every light in effect. NPR shading
 * ignores shadows, so it draws nothing in the single-light passes that add
 * shadowed light, lights claimed by them still shine on it, and merged shadow lookups
 * and excluded lights are dropped for the same reason.
 */
import type { UniformValue } from '../../gl/program.js';
import type { StandardFeatures } from '../../shaders/standard-program.js';
import type { DrawItem } from '../core/draw-item.js';
import type { PassType } from '../core/pass-declaration.js';
import type { PassView } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { ShadingOptions } from './options.js';
import { StandardShader } from './standard-shader.js';

/** A local technique that shades with an NPR lighting variant and ignores shadows. */
export abstract class NprShader extends StandardShader {
  constructor(resources: RenderResources, lighting: StandardFeatures['lighting']) {
    super(resources, lighting);
  }

  /** Applies in full-shading passes and, drawing nothing, in single-light ones (shadows are ignored). */
  override isApplicable(passType: PassType): boolean {
    return passType === 'full-shading' || passType === 'single-light';
  }

  /** @inheritdoc */
  override eval(item: DrawItem, view: PassView, options: ShadingOptions): void {
    if (options.singleLight) return;
    // Everything but the shadows: claimed lights shine, merged lookups are not applied;
    // reflections, depth peeling and CSG still hold.
    const { shadow: _shadow, shadowedLights: _merged, excludedLights: _claimed, ...rest } = options;
    this.draw(item, view, rest, this.uniforms(item, view));
  }

  /** The variant's own uniforms for `item` in `view`. */
  protected abstract uniforms(item: DrawItem, view: PassView): Record<string, UniformValue>;
}
