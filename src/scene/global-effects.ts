/**
 * Scene-configuration attributes: global effects that apply to the whole image
 * rather than to geometry. A scene holds an ordered list of them, read like a filter
 * chain: the first works on the rendered scene, each later one on the result of those
 * before it.
 */
import { SceneNode, type NodeOptions } from './node.js';
import { knownOptions, numberInRange } from './validation.js';

/** Base of the global effects a scene can be configured with. */
export abstract class GlobalEffect extends SceneNode {}

/** Options of the colour filters. */
export interface ColorFilterOptions extends NodeOptions {
  /** Blend between the original (0) and the filtered image (1); default 1. */
  amount?: number;
}

/** A post-processing filter that maps each pixel's colour. */
export abstract class ColorFilter extends GlobalEffect {
  #amount: number;

  constructor(options: ColorFilterOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'amount']);
    this.#amount = numberInRange(this, 'amount', options.amount ?? 1, 0, 1);
  }

  /** Blend between original and filtered colour. */
  get amount(): number {
    return this.#amount;
  }

  set amount(value: number) {
    this.#amount = numberInRange(this, 'amount', value, 0, 1);
    this.touch();
  }
}

/** Grey-scale: each pixel becomes its luminance (Rec. 709 weights, in linear light). */
export class GreyscaleFilter extends ColorFilter {
  /** @inheritdoc */
  get kind(): string {
    return 'GreyscaleFilter';
  }
}

/** Sepia: luminance tinted warm brown, like an old photograph. */
export class SepiaFilter extends ColorFilter {
  /** @inheritdoc */
  get kind(): string {
    return 'SepiaFilter';
  }
}
