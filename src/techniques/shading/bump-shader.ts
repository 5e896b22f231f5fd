/**
 * The BumpShader: the local technique of `Bumpmap`. Bump mapping is
 * photorealistic shading, so it takes part wherever the standard shading does: the
 * full-shading pass with every light (merged shadow lookups included) and each
 * single-light pass that adds a shadowed light — so shadows fall on the bumps — and,
 * through the mirror techniques, reflections along the bumped normal.
 */
import type { Bumpmap } from '../../scene/surface-shading.js';
import type { DrawItem } from '../core/draw-item.js';
import type { PassView } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { ShadingOptions } from './options.js';
import { StandardShader } from './standard-shader.js';

/** Evaluates `Bumpmap`. */
export class BumpShader extends StandardShader {
  constructor(
    resources: RenderResources,
    private readonly attribute: Bumpmap,
  ) {
    super(resources);
  }

  /** @inheritdoc */
  override get label(): string {
    return `BumpShader for ${this.attribute.label()}`;
  }

  /** @inheritdoc */
  override eval(item: DrawItem, view: PassView, options: ShadingOptions): void {
    this.draw(item, view, options, {}, { texture: this.attribute.normalMap, strength: this.attribute.strength });
  }
}
