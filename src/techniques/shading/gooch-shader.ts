/**
 * The GoochShader: the local technique of `GoochShading` (Gooch et al. 1998), the
 * standard program's `gooch` lighting variant (shaders/chunks/npr-lighting.ts).
 */
import type { UniformValue } from '../../gl/program.js';
import { srgbColorToLinear } from '../../scene/color.js';
import type { GoochShading } from '../../scene/npr-shading.js';
import { NprShader } from './npr-shader.js';
import type { RenderResources } from '../resources/render-resources.js';

/** Evaluates `GoochShading`. */
export class GoochShader extends NprShader {
  constructor(
    resources: RenderResources,
    private readonly attribute: GoochShading,
  ) {
    super(resources, 'gooch');
  }

  /** @inheritdoc */
  override get label(): string {
    return `GoochShader for ${this.attribute.label()}`;
  }

  /** @inheritdoc */
  protected uniforms(): Record<string, UniformValue> {
    const a = this.attribute;
    return {
      uGoochWarm: srgbColorToLinear(a.warm),
      uGoochCool: srgbColorToLinear(a.cool),
      uGoochAlpha: a.alpha,
      uGoochBeta: a.beta,
    };
  }
}
