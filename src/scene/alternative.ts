/**
 * Alternative (abstract): the shapes that follow are one design alternative,
 * shown transparently by only its front-most layer, blended over the opaque scene
 * with `alpha`. Comparing planning alternatives in a city model needs
 * exactly this: each alternative recognisable, free of the artefacts of its own
 * hidden back faces. Shapes with the same `id` form one alternative; the
 * alternative's `alpha` replaces their material alpha.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import type { NodeOptions } from './node.js';
import { invalid, knownOptions, numberInRange } from './validation.js';

/** Options of an alternative. */
export interface AlternativeOptions extends NodeOptions {
  /** Which alternative the shapes belong to (non-empty); shapes under Alternatives of one id are drawn together. */
  id: string;
  /** Share of the alternative in the image, 0 (invisible) to 1 (its front layer opaque); default 0.5. */
  alpha?: number;
}

function alternativeId(subject: Alternative, value: unknown): string {
  if (typeof value !== 'string' || value.trim() === '')
    invalid(subject, 'id', 'a non-empty string naming the alternative', value);
  return value;
}

/** Marks the shapes that follow as one design alternative. */
export class Alternative extends Attribute {
  /** Alternatives are drawn by the transparency module. */
  override get requiredModule(): RequiredModule {
    return { module: 'transparencyEffects', what: 'an alternative' };
  }

  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'alternative';
  readonly #id: string;
  #alpha: number;

  constructor(options: AlternativeOptions) {
    super(options);
    knownOptions(this, options, ['name', 'id', 'alpha'], { opacity: 'use "alpha" (0 to 1)' });
    this.#id = alternativeId(this, (options as Partial<AlternativeOptions> | undefined)?.id);
    this.#alpha = numberInRange(this, 'alpha', options.alpha ?? 0.5, 0, 1);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Alternative';
  }

  /** Which alternative the shapes belong to (the `id` option; a node's own `id` is its serial number). */
  get alternativeId(): string {
    return this.#id;
  }

  /** Share of the alternative in the image. */
  get alpha(): number {
    return this.#alpha;
  }

  set alpha(value: number) {
    this.#alpha = numberInRange(this, 'alpha', value, 0, 1);
    this.touch();
  }
}
