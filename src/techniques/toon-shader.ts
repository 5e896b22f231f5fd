/**
 * The ToonShader: the local technique of `ToonShading` (an NPR shader, §5.2). It
 * draws with the standard program's toon variant in full-shading passes, with every
 * light in effect — NPR shading ignores shadows (§3.8.1), so it takes no part in the
 * single-light passes that add shadowed light, and lights claimed by them still shine.
 */
import type { ToonShading } from '../scene/surface-shading.js';
import type { DrawItem } from './draw-item.js';
import type { PassType } from './pass-declaration.js';
import type { PassView } from './pass-view.js';
import type { RenderResources } from './render-resources.js';
import type { ShadingOptions } from './shading-options.js';
import { StandardShader } from './standard-shader.js';

/** Evaluates `ToonShading`. */
export class ToonShader extends StandardShader {
  constructor(resources: RenderResources, private readonly attribute: ToonShading) {
    super(resources, 'toon');
  }

  /** @inheritdoc */
  override get label(): string {
    return `ToonShader for ${this.attribute.label()}`;
  }

  /** Applies in full-shading passes and, drawing nothing, in single-light ones (shadows are ignored). */
  override isApplicable(passType: PassType): boolean {
    return passType === 'full-shading' || passType === 'single-light';
  }

  /** @inheritdoc */
  override eval(item: DrawItem, view: PassView, options: ShadingOptions): void {
    if (options.singleLight) return;
    this.draw(item, view, { opaque: options.opaque }, { uToonBands: this.attribute.bands });
  }
}
