/**
 * Mirrors as cause and effect: `PlanarMirror` makes the facet shapes
 * that follow reflect, `EnvironmentMirror` makes any shapes that follow reflect their
 * surroundings, and `Mirrored(mirror)` makes the shapes that follow appear in that
 * mirror. A shape shows in a mirror only where a `Mirrored` naming it is in effect, so
 * an application decides what each mirror reflects (a mirror never shows itself). Both
 * mirror kinds are one mono attribute type: the innermost decides how a shape mirrors.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import { color3, color4, srgbToLinear, type Color3, type Color4 } from './color.js';
import type { NodeOptions } from './node.js';
import { invalid, knownOptions, numberInRange, oneOf, type Subject } from './validation.js';

/** Options of a planar mirror. */
export interface PlanarMirrorOptions extends NodeOptions {
  /** Share of the reflection in the mirror's colour, 0–1; the rest is its own shaded surface. Default 0.9. */
  brightness?: number;
  /** sRGB tint the reflection is multiplied by (three.js Reflector's `color`); default white, no tint. */
  color?: Color3;
  /** sRGB colour (with alpha) the mirror shows where its reflection meets no geometry; default the scene's background. */
  background?: Color4;
  /**
   * `stencil` draws the reflection into the frame inside the mirror's stencil region;
   * `texture` renders it into a texture first and projects that onto the mirror; `auto`
   * (default) takes the stencil where the target has stencil bits.
   */
  technique?: PlanarMirrorTechnique;
}

/** How a planar mirror's reflection is drawn. */
export type PlanarMirrorTechnique = 'auto' | 'stencil' | 'texture';

/** Base of the mirror attributes: what they share is the share of the reflection. */
export abstract class Mirror extends Attribute {
  /** Mirrors are evaluated by the mirror module. */
  override get requiredModule(): RequiredModule {
    return { module: 'mirrorEffects', what: 'a mirror' };
  }

  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'mirror';
  #brightness: number;
  #color: Color3;

  constructor(options: { name?: string; brightness?: number; color?: Color3 }) {
    super(options);
    this.#brightness = numberInRange(this, 'brightness', options.brightness ?? 0.9, 0, 1);
    this.#color = color3(this, 'color', options.color ?? [1, 1, 1]);
  }

  /** sRGB tint the reflection is multiplied by; white leaves it as it is. */
  get color(): Color3 {
    return this.#color;
  }

  set color(value: Color3) {
    this.#color = color3(this, 'color', value);
    this.touch();
  }

  /** The tint in linear light, as the shading multiplies it. */
  linearColor(): [number, number, number] {
    return [srgbToLinear(this.#color[0]), srgbToLinear(this.#color[1]), srgbToLinear(this.#color[2])];
  }

  /** Share of the reflection in the mirror's colour; the rest is its own shaded surface. */
  get brightness(): number {
    return this.#brightness;
  }

  set brightness(value: number) {
    this.#brightness = numberInRange(this, 'brightness', value, 0, 1);
    this.touch();
  }
}

const MIRROR_HINTS = {
  reflectivity: 'use "brightness" (0–1)',
  tint: 'use "color"',
};

/** The facet shapes that follow reflect the shapes that are `Mirrored` in this mirror. */
export class PlanarMirror extends Mirror {
  #background: Color4 | undefined;
  #technique: PlanarMirrorTechnique;

  constructor(options: PlanarMirrorOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'brightness', 'color', 'background', 'technique'], MIRROR_HINTS);
    this.#background = options.background === undefined ? undefined : color4(this, 'background', options.background);
    this.#technique = oneOf(this, 'technique', options.technique ?? 'auto', ['auto', 'stencil', 'texture']);
  }

  /** How its reflection is drawn. */
  get technique(): PlanarMirrorTechnique {
    return this.#technique;
  }

  set technique(value: PlanarMirrorTechnique) {
    this.#technique = oneOf(this, 'technique', value, ['auto', 'stencil', 'texture']);
    this.touch();
  }

  /** @inheritdoc */
  get kind(): string {
    return 'PlanarMirror';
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

/** Options of an environment mirror. */
export interface EnvironmentMirrorOptions extends NodeOptions {
  /** Share of the reflection in the colour, 0–1; default 0.9. */
  brightness?: number;
  /** sRGB tint the reflection is multiplied by; default white, no tint. */
  color?: Color3;
  /** Texels per side of each face of its dynamic cube map (a power of two, 16–2048); default 256. */
  size?: number;
}

/**
 * The shapes that follow — curved or not — reflect the shapes `Mirrored` in this
 * mirror through a dynamic environment (cube) map rendered from each reflector's
 * centre. Exact for distant surroundings; near ones show the parallax of a cube map.
 */
export class EnvironmentMirror extends Mirror {
  #size: number;

  constructor(options: EnvironmentMirrorOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'brightness', 'color', 'size'], {
      ...MIRROR_HINTS,
      resolution: 'use "size" (texels per cube face)',
    });
    this.#size = cubeSize(this, options.size ?? 256);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'EnvironmentMirror';
  }

  /** Texels per side of each cube face. */
  get size(): number {
    return this.#size;
  }

  set size(value: number) {
    this.#size = cubeSize(this, value);
    this.touch();
  }
}

function cubeSize(subject: Subject, value: unknown): number {
  if (
    typeof value !== 'number' ||
    !Number.isInteger(value) ||
    value < 16 ||
    value > 2048 ||
    (value & (value - 1)) !== 0
  ) {
    invalid(subject, 'size', 'a power of two in [16,2048]', value);
  }
  return value;
}

/** Options of Mirrored. */
export interface MirroredOptions extends NodeOptions {
  /** The mirror the shapes that follow appear in. */
  mirror: Mirror;
}

function mirrorOf(subject: Subject, value: unknown): Mirror {
  if (value instanceof Mirror) return value;
  return invalid(subject, 'mirror', 'a PlanarMirror or EnvironmentMirror', value);
}

/** The shapes that follow appear in `mirror`. */
export class Mirrored extends Attribute {
  /** @inheritdoc */
  readonly multiplicity = 'poly';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'mirrored';
  #mirror: Mirror;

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
  get mirror(): Mirror {
    return this.#mirror;
  }

  set mirror(value: Mirror) {
    this.#mirror = mirrorOf(this, value);
    this.touch();
  }
}
