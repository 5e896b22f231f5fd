/**
 * The ToonShader: the local technique of `ToonShading` (an NPR shader), the
 * standard program's toon variant. Like every NPR shader (npr-shader.ts) it ignores
 * shadows: every light is in effect in full-shading passes, and it takes no
 * part in the single-light passes that add shadowed light.
 */
import type { UniformValue } from '../../gl/program.js';
import type { ToonShading } from '../../scene/surface-shading.js';
import { NprShader } from './npr-shader.js';
import type { RenderResources } from '../resources/render-resources.js';

/** Evaluates `ToonShading`. */
export class ToonShader extends NprShader {
  constructor(
    resources: RenderResources,
    private readonly attribute: ToonShading,
  ) {
    super(resources, 'toon');
  }

  /** @inheritdoc */
  override get label(): string {
    return `ToonShader for ${this.attribute.label()}`;
  }

  /** @inheritdoc */
  protected uniforms(): Record<string, UniformValue> {
    return { uToonBands: this.attribute.bands };
  }
}
