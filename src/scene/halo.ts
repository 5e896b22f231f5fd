/**
 * Halo (abstract): a transparent glow in a constant colour around the
 * shapes that follow, just outside their visible outline (Kilgard's "magic halo",
 * seed [41]), fading out with the distance from the outline. Like every highlight it
 * is drawn as if its shape were opaque, unlit and unshadowed; it is its own mono
 * attribute type, so it combines with a Silhouette and TextureEdges on one shape.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import { color3, type Color3 } from './color.js';
import type { NodeOptions } from './node.js';
import { knownOptions, numberInRange } from './validation.js';

/** Options of a halo. */
export interface HaloOptions extends NodeOptions {
  /** sRGB glow colour; default a soft yellow. */
  color?: Color3;
  /** How far the glow reaches past the outline, in pixels, 1–64; default 12. */
  width?: number;
  /** Opacity at the outline, 0–1; the glow fades to 0 at `width`. Default 0.6. */
  opacity?: number;
}

/** A glow around the outline of the shapes that follow. */
export class Halo extends Attribute {
  /** Halos are drawn by the highlighting module. */
  override get requiredModule(): RequiredModule {
    return { module: 'highlightEffects', what: 'a halo' };
  }

  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'halo';
  #color: Color3;
  #width: number;
  #opacity: number;

  constructor(options: HaloOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'color', 'width', 'opacity'], {
      radius: 'use "width" (pixels)',
      alpha: 'use "opacity"',
    });
    this.#color = color3(this, 'color', options.color ?? [1, 0.9, 0.4]);
    this.#width = numberInRange(this, 'width', options.width ?? 12, 1, 64);
    this.#opacity = numberInRange(this, 'opacity', options.opacity ?? 0.6, 0, 1);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Halo';
  }

  /** sRGB glow colour. */
  get color(): Color3 {
    return this.#color;
  }

  set color(value: Color3) {
    this.#color = color3(this, 'color', value);
    this.touch();
  }

  /** Reach of the glow past the outline, in pixels. */
  get width(): number {
    return this.#width;
  }

  set width(value: number) {
    this.#width = numberInRange(this, 'width', value, 1, 64);
    this.touch();
  }

  /** Opacity at the outline. */
  get opacity(): number {
    return this.#opacity;
  }

  set opacity(value: number) {
    this.#opacity = numberInRange(this, 'opacity', value, 0, 1);
    this.touch();
  }
}
