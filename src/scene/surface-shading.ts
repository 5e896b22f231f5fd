/**
 * Surface shading attributes (§5.2): abstract mono attributes of one type, so exactly
 * one surface shading applies to a shape — the innermost. Each is evaluated by a local
 * technique (a Shader, §6.4); without one, the standard Blinn-Phong shading applies.
 */
import { Attribute } from './attribute.js';
import type { NodeOptions } from './node.js';
import { integerInRange, knownOptions } from './validation.js';

/** Base of the surface shading attributes. */
export abstract class SurfaceShading extends Attribute {
  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'surface-shader';
}

/** Options of toon shading. */
export interface ToonShadingOptions extends NodeOptions {
  /** Number of flat diffuse bands, 2–8; default 3. */
  bands?: number;
}

/**
 * Toon (cel) shading, a non-photorealistic shader: diffuse light in a few flat bands
 * and a hard-edged highlight. Like every NPR shader it ignores shadows (§3.8.1): it
 * lights with all its lights in the main pass and draws nothing in light passes.
 */
export class ToonShading extends SurfaceShading {
  #bands: number;

  constructor(options: ToonShadingOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'bands'], { steps: 'use "bands"' });
    this.#bands = integerInRange(this, 'bands', options.bands ?? 3, 2, 8);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'ToonShading';
  }

  /** Number of diffuse bands. */
  get bands(): number {
    return this.#bands;
  }

  set bands(value: number) {
    this.#bands = integerInRange(this, 'bands', value, 2, 8);
    this.touch();
  }
}
