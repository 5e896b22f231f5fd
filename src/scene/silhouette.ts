/**
 * Silhouette (abstract): outlines the shapes that follow in a signal colour.
 * Highlighting is drawn as if its shape were opaque, is not shadowed, and several
 * highlight types may apply to one shape at once; each type is its own mono
 * attribute, so an inner Silhouette restyles the outline of an outer one.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import { color3, type Color3 } from './color.js';
import type { NodeOptions } from './node.js';
import { knownOptions, numberInRange } from './validation.js';

/** Options of a silhouette. */
export interface SilhouetteOptions extends NodeOptions {
  /** sRGB outline colour; default signal orange. */
  color?: Color3;
  /** Outline width in pixels, 0.5–32; default 3. */
  width?: number;
}

/** An outline around the silhouette of the shapes that follow. */
export class Silhouette extends Attribute {
  /** Silhouettes are drawn by the highlighting module. */
  override get requiredModule(): RequiredModule {
    return { module: 'highlightEffects', what: 'a silhouette' };
  }

  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'silhouette';
  #color: Color3;
  #width: number;

  constructor(options: SilhouetteOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'color', 'width'], { thickness: 'use "width" (pixels)' });
    this.#color = color3(this, 'color', options.color ?? [1, 0.55, 0]);
    this.#width = numberInRange(this, 'width', options.width ?? 3, 0.5, 32);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Silhouette';
  }

  /** sRGB outline colour. */
  get color(): Color3 {
    return this.#color;
  }

  set color(value: Color3) {
    this.#color = color3(this, 'color', value);
    this.touch();
  }

  /** Outline width in pixels. */
  get width(): number {
    return this.#width;
  }

  set width(value: number) {
    this.#width = numberInRange(this, 'width', value, 0.5, 32);
    this.touch();
  }
}
