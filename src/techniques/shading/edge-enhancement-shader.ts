/**
 * The EdgeEnhancementShader: the fill of `EdgeEnhancement` shapes, the standard
 * Blinn-Phong shading (a flat fill would hide the creases the
 * lines are meant to stress). It is an NPR shader, so it ignores shadows; the
 * lines themselves are drawn by the EdgeEnhancementTechnique.
 */
import type { UniformValue } from '../../gl/program.js';
import type { EdgeEnhancement } from '../../scene/npr-shading.js';
import { NprShader } from './npr-shader.js';
import type { RenderResources } from '../resources/render-resources.js';

/** Shades `EdgeEnhancement` shapes. */
export class EdgeEnhancementShader extends NprShader {
  constructor(
    resources: RenderResources,
    private readonly attribute: EdgeEnhancement,
  ) {
    super(resources, 'blinn-phong');
  }

  /** @inheritdoc */
  override get label(): string {
    return `EdgeEnhancementShader for ${this.attribute.label()}`;
  }

  /** @inheritdoc */
  protected uniforms(): Record<string, UniformValue> {
    return {};
  }
}
