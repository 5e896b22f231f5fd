/**
 * Mirrors as cause and effect (§3.4.1, §5.5.3): `PlanarMirror` makes the facet shapes
 * that follow reflect, `Mirrored(mirror)` makes the shapes that follow appear in that
 * mirror. A shape shows in a mirror only where a `Mirrored` naming it is in effect, so
 * an application decides what each mirror reflects (a mirror never shows itself).
 */
import { Attribute } from './attribute.js';
import { color4, type Color4 } from './color.js';
import type { NodeOptions } from './node.js';
import { invalid, knownOptions, numberInRange, type Subject } from './validation.js';

/** Options of a planar mirror. */
export interface PlanarMirrorOptions extends NodeOptions {
  /** Share of the reflection in the mirror's colour, 0–1; the rest is its own shaded surface. Default 0.9. */
  brightness?: number;
  /** sRGB colour (with alpha) the mirror shows where its reflection meets no geometry; default the scene's background. */
  background?: Color4;
}

/** The facet shapes that follow reflect the shapes that are `Mirrored` in this mirror. */
export class PlanarMirror extends Attribute {
  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'mirror';
  #brightness: number;
  #background: Color4 | undefined;

  constructor(options: PlanarMirrorOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'brightness', 'background'], { reflectivity: 'use "brightness" (0–1)', color: 'a mirror shows its reflection; its own colour is its Material' });
    this.#brightness = numberInRange(this, 'brightness', options.brightness ?? 0.9, 0, 1);
    this.#background = options.background === undefined ? undefined : color4(this, 'background', options.background);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'PlanarMirror';
  }

  /** Share of the reflection in the mirror's colour. */
  get brightness(): number {
    return this.#brightness;
  }

  set brightness(value: number) {
    this.#brightness = numberInRange(this, 'brightness', value, 0, 1);
    this.touch();
  }

  /** What the mirror shows where its reflection meets nothing; undefined = the scene's background. */
  get background(): Color4 | undefined {
    return this.#background;
  }

  set background(value: Color4 | undefined) {
    this.#background = value === undefined ? undefined : color4(this, 'background', value);
    this.touch();
  }
}

/** Options of Mirrored. */
export interface MirroredOptions extends NodeOptions {
  /** The mirror the shapes that follow appear in. */
  mirror: PlanarMirror;
}

function mirrorOf(subject: Subject, value: unknown): PlanarMirror {
  if (value instanceof PlanarMirror) return value;
  return invalid(subject, 'mirror', 'a PlanarMirror', value);
}

/** The shapes that follow appear in `mirror`. */
export class Mirrored extends Attribute {
  /** @inheritdoc */
  readonly multiplicity = 'poly';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'mirrored';
  #mirror: PlanarMirror;

  constructor(options: MirroredOptions) {
    super(options);
    knownOptions(this, options, ['name', 'mirror'], { mirrors: 'one attribute names one mirror; add one per mirror' });
    this.#mirror = mirrorOf(this, options?.mirror);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Mirrored';
  }

  /** The mirror meant. */
  get mirror(): PlanarMirror {
    return this.#mirror;
  }

  set mirror(value: PlanarMirror) {
    this.#mirror = mirrorOf(this, value);
    this.touch();
  }
}
