/**
 * Post-processing filters over the neighbourhood of each pixel: blur, sharpen,
 * depth-discontinuity edges and tone mapping. Like the colour filters they take the
 * image made by what stands before them in the scene's effect list.
 */
import { color4, type Color4 } from './color.js';
import { GlobalEffect } from './global-effects.js';
import type { NodeOptions } from './node.js';
import { knownOptions, numberInRange, oneOf, positiveNumber } from './validation.js';

/** Options of `BlurFilter`. */
export interface BlurFilterOptions extends NodeOptions {
  /** Kernel radius in pixels, (0, 32]; the Gaussian's standard deviation is radius / 2. Default 2. */
  radius?: number;
}

/** A separable Gaussian blur. */
export class BlurFilter extends GlobalEffect {
  readonly #radius: number;

  constructor(options: BlurFilterOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'radius'], {
      sigma: 'give the kernel radius in pixels as radius (sigma = radius / 2)',
    });
    this.#radius = numberInRange(this, 'radius', options.radius ?? 2, 0.5, 32);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'BlurFilter';
  }

  /** Kernel radius in pixels. */
  get radius(): number {
    return this.#radius;
  }
}

/** Options of `SharpenFilter`. */
export interface SharpenFilterOptions extends NodeOptions {
  /** How much of the detail (image − its 3×3 blur) is added, [0, 4]; default 1. */
  amount?: number;
}

/** Unsharp masking with a 3×3 binomial blur. */
export class SharpenFilter extends GlobalEffect {
  readonly #amount: number;

  constructor(options: SharpenFilterOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'amount']);
    this.#amount = numberInRange(this, 'amount', options.amount ?? 1, 0, 4);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'SharpenFilter';
  }

  /** Strength of the sharpening. */
  get amount(): number {
    return this.#amount;
  }
}

/** Options of `DepthEdgesFilter`. */
export interface DepthEdgesFilterOptions extends NodeOptions {
  /** sRGB colour of the edges with alpha (alpha = coverage); default opaque black. */
  color?: Color4;
  /**
   * Relative depth jump that makes an edge: neighbours whose distances differ by more
   * than `threshold` × the nearer distance, (0, 10]; default 0.05.
   */
  threshold?: number;
}

/** Outlines where the depth buffer jumps: silhouettes and creases between objects. */
export class DepthEdgesFilter extends GlobalEffect {
  readonly #color: Color4;
  readonly #threshold: number;

  constructor(options: DepthEdgesFilterOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'color', 'threshold']);
    this.#color = color4(this, 'color', options.color ?? [0, 0, 0, 1]);
    this.#threshold = numberInRange(this, 'threshold', options.threshold ?? 0.05, 1e-6, 10);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'DepthEdgesFilter';
  }

  /** Edge colour. */
  get color(): Color4 {
    return this.#color;
  }

  /** Relative depth jump that makes an edge. */
  get threshold(): number {
    return this.#threshold;
  }
}

/** Tone-mapping curves. */
export type ToneMappingOperator = 'aces' | 'reinhard' | 'agx' | 'neutral';

/** Options of `ToneMapping`. */
export interface ToneMappingOptions extends NodeOptions {
  /**
   * `aces` (default): Narkowicz's fit of the ACES filmic curve; `reinhard`: x / (1 + x)
   * on each channel; `agx`: Sobotka's AgX with Wrensch's polynomial fit of its base
   * contrast (bright colours desaturate toward white instead of skewing hue);
   * `neutral`: Khronos's PBR Neutral, which leaves colours below 0.76 as they are
   * (apart from a small offset in the darks), so base colours render true.
   */
  operator?: ToneMappingOperator;
  /** Factor on the linear radiance before the curve, > 0; default 1. */
  exposure?: number;
}

/**
 * Maps linear radiance to display range. With a ToneMapping in the list the scene and
 * every image before it are kept in half-float targets, so radiance above 1 (several
 * lights adding up) reaches the curve instead of being clipped.
 */
export class ToneMapping extends GlobalEffect {
  readonly #operator: ToneMappingOperator;
  readonly #exposure: number;

  constructor(options: ToneMappingOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'operator', 'exposure']);
    this.#operator = oneOf(this, 'operator', options.operator ?? 'aces', ['aces', 'reinhard', 'agx', 'neutral']);
    this.#exposure = positiveNumber(this, 'exposure', options.exposure ?? 1);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'ToneMapping';
  }

  /** The curve. */
  get operator(): ToneMappingOperator {
    return this.#operator;
  }

  /** Factor on radiance before the curve. */
  get exposure(): number {
    return this.#exposure;
  }
}
