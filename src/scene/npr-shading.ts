/**
 * Non-photorealistic surface shadings: Gooch tone shading, pen-and-ink
 * hatching and edge enhancement. Like every surface shading they are mono attributes
 * of type `surface-shader` (the innermost applies), and like every NPR shading they
 * ignore shadows: their shapes are lit by every light in the main pass and
 * take no part in the single-light passes that add shadowed light.
 */
import { color3, type Color3 } from './color.js';
import type { NodeOptions } from './node.js';
import { SurfaceShading } from './surface-shading.js';
import { integerInRange, knownOptions, numberInRange } from './validation.js';

/** Options of Gooch shading. */
export interface GoochShadingOptions extends NodeOptions {
  /** sRGB warm tone, facing the light; default [0.66, 0.66, 0] (the paper's yellow, 0.4 in linear light). */
  warm?: Color3;
  /** sRGB cool tone, facing away from the light; default [0, 0, 0.66] (the paper's blue, 0.4 in linear light). */
  cool?: Color3;
  /** Share of the object's diffuse colour in the cool tone, 0–1; default 0.2. */
  alpha?: number;
  /** Share of the object's diffuse colour in the warm tone, 0–1; default 0.6. */
  beta?: number;
}

/**
 * Gooch tone shading (Gooch, Gooch, Shirley, Cohen 1998): instead of light to dark,
 * the surface goes from a warm tone where it faces a light to a cool tone where it
 * faces away, so shape stays readable in the unlit part, as in technical illustration.
 * Per light, k_cool = cool + alpha·diffuse, k_warm = warm + beta·diffuse and the colour
 * is mix(k_cool, k_warm, (1 + n·l) / 2) times the light's radiance, plus the material's
 * highlight. Ambient light is not used: the cool tone takes its place.
 */
export class GoochShading extends SurfaceShading {
  #warm: Color3;
  #cool: Color3;
  #alpha: number;
  #beta: number;

  constructor(options: GoochShadingOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'warm', 'cool', 'alpha', 'beta'], { b: 'use "cool"', y: 'use "warm"' });
    this.#warm = color3(this, 'warm', options.warm ?? [0.66, 0.66, 0]);
    this.#cool = color3(this, 'cool', options.cool ?? [0, 0, 0.66]);
    this.#alpha = numberInRange(this, 'alpha', options.alpha ?? 0.2, 0, 1);
    this.#beta = numberInRange(this, 'beta', options.beta ?? 0.6, 0, 1);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'GoochShading';
  }

  /** sRGB warm tone. */
  get warm(): Color3 {
    return this.#warm;
  }

  set warm(value: Color3) {
    this.#warm = color3(this, 'warm', value);
    this.touch();
  }

  /** sRGB cool tone. */
  get cool(): Color3 {
    return this.#cool;
  }

  set cool(value: Color3) {
    this.#cool = color3(this, 'cool', value);
    this.touch();
  }

  /** Share of the diffuse colour in the cool tone. */
  get alpha(): number {
    return this.#alpha;
  }

  set alpha(value: number) {
    this.#alpha = numberInRange(this, 'alpha', value, 0, 1);
    this.touch();
  }

  /** Share of the diffuse colour in the warm tone. */
  get beta(): number {
    return this.#beta;
  }

  set beta(value: number) {
    this.#beta = numberInRange(this, 'beta', value, 0, 1);
    this.touch();
  }
}

/** Options of hatching. */
export interface HatchingShadingOptions extends NodeOptions {
  /** sRGB ink colour; default near black. */
  ink?: Color3;
  /** sRGB paper colour; default warm white. */
  paper?: Color3;
  /** Distance between parallel strokes in pixels, 3–64; default 6. */
  spacing?: number;
}

/**
 * Pen-and-ink hatching (after Praun et al.'s tonal art maps, 2001): the surface is
 * drawn in two colours, ink strokes on paper, and the stroke density follows the
 * brightness the standard shading would give: full light shows bare paper, and as
 * the light dims a first, second and third stroke direction are added and thicken.
 * The tone is that brightness sRGB-encoded, so the strokes follow perceived lightness.
 * Strokes are procedural and spaced in pixels.
 */
export class HatchingShading extends SurfaceShading {
  #ink: Color3;
  #paper: Color3;
  #spacing: number;

  constructor(options: HatchingShadingOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'ink', 'paper', 'spacing'], {
      color: 'use "ink" and "paper"',
      density: 'use "spacing" (pixels)',
    });
    this.#ink = color3(this, 'ink', options.ink ?? [0.08, 0.08, 0.1]);
    this.#paper = color3(this, 'paper', options.paper ?? [0.97, 0.95, 0.9]);
    this.#spacing = numberInRange(this, 'spacing', options.spacing ?? 6, 3, 64);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'HatchingShading';
  }

  /** sRGB ink colour. */
  get ink(): Color3 {
    return this.#ink;
  }

  set ink(value: Color3) {
    this.#ink = color3(this, 'ink', value);
    this.touch();
  }

  /** sRGB paper colour. */
  get paper(): Color3 {
    return this.#paper;
  }

  set paper(value: Color3) {
    this.#paper = color3(this, 'paper', value);
    this.touch();
  }

  /** Stroke spacing in pixels. */
  get spacing(): number {
    return this.#spacing;
  }

  set spacing(value: number) {
    this.#spacing = numberInRange(this, 'spacing', value, 3, 64);
    this.touch();
  }
}

/** Options of edge enhancement. */
export interface EdgeEnhancementOptions extends NodeOptions {
  /** sRGB line colour; default black. */
  color?: Color3;
  /** Line width in pixels, 1–4; default 2. */
  width?: number;
  /**
   * A depth discontinuity: a neighbour lies off the surface's tangent plane by more
   * than this fraction of the view depth, 0.001–1; default 0.02.
   */
  depthThreshold?: number;
  /** A crease: the normals of neighbouring pixels differ by more than this angle in degrees, 1–179; default 40. */
  normalThreshold?: number;
}

/**
 * Image-based edge enhancement (Saito and Takahashi 1990): the
 * shapes are shaded with Blinn-Phong and get lines where the depth or the normal of
 * neighbouring pixels jumps — silhouettes, contours in front of other surfaces, and
 * creases. The depth and normals of every opaque shape are rendered into a float
 * texture, so other shapes occlude the lines; a full-screen pass draws them.
 */
export class EdgeEnhancement extends SurfaceShading {
  #color: Color3;
  #width: number;
  #depthThreshold: number;
  #normalThreshold: number;

  constructor(options: EdgeEnhancementOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'color', 'width', 'depthThreshold', 'normalThreshold'], {
      thickness: 'use "width" (pixels)',
      threshold: 'use "depthThreshold" and "normalThreshold"',
      creaseAngle: 'use "normalThreshold" (degrees)',
    });
    this.#color = color3(this, 'color', options.color ?? [0, 0, 0]);
    this.#width = integerInRange(this, 'width', options.width ?? 2, 1, 4);
    this.#depthThreshold = numberInRange(this, 'depthThreshold', options.depthThreshold ?? 0.02, 0.001, 1);
    this.#normalThreshold = numberInRange(this, 'normalThreshold', options.normalThreshold ?? 40, 1, 179);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'EdgeEnhancement';
  }

  /** sRGB line colour. */
  get color(): Color3 {
    return this.#color;
  }

  set color(value: Color3) {
    this.#color = color3(this, 'color', value);
    this.touch();
  }

  /** Line width in pixels. */
  get width(): number {
    return this.#width;
  }

  set width(value: number) {
    this.#width = integerInRange(this, 'width', value, 1, 4);
    this.touch();
  }

  /** Relative depth threshold. */
  get depthThreshold(): number {
    return this.#depthThreshold;
  }

  set depthThreshold(value: number) {
    this.#depthThreshold = numberInRange(this, 'depthThreshold', value, 0.001, 1);
    this.touch();
  }

  /** Crease angle threshold in degrees. */
  get normalThreshold(): number {
    return this.#normalThreshold;
  }

  set normalThreshold(value: number) {
    this.#normalThreshold = numberInRange(this, 'normalThreshold', value, 1, 179);
    this.touch();
  }
}
