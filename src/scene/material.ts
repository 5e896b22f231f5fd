/**
 * Material (aggregating): the Blinn-Phong surface parameters of the shapes
 * that follow, set together. Colours are sRGB as users pick them.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import { color3, srgbColorToLinear, type Color3 } from './color.js';
import type { NodeOptions } from './node.js';
import { booleanValue, knownOptions, nonNegativeNumber, numberInRange } from './validation.js';

/** Material parameters; every one is optional. */
export interface MaterialOptions extends NodeOptions {
  /** sRGB diffuse colour; default [0.8, 0.8, 0.8]. */
  diffuse?: Color3;
  /** sRGB specular colour; default [0.25, 0.25, 0.25] (≈ 0.05 linear, a dielectric's reflectance). */
  specular?: Color3;
  /** Blinn-Phong exponent ≥ 0; default 32. */
  shininess?: number;
  /** sRGB emitted colour; default black. */
  emissive?: Color3;
  /** Opacity in [0, 1]; default 1. Below 1 the shape is drawn by a transparency technique. */
  alpha?: number;
  /** Light and draw back faces too; default false. */
  doubleSided?: boolean;
}

/** The default material parameters. */
export const MATERIAL_DEFAULTS = Object.freeze({
  /** Light grey (sRGB). */
  diffuse: Object.freeze([0.8, 0.8, 0.8] as const),
  /** A faint highlight (sRGB). */
  specular: Object.freeze([0.25, 0.25, 0.25] as const),
  /** The Blinn-Phong exponent. */
  shininess: 32,
  /** No light of its own. */
  emissive: Object.freeze([0, 0, 0] as const),
  /** Opaque. */
  alpha: 1,
  /** Front faces only. */
  doubleSided: false,
});

/** Surface parameters (mono, aggregating, type `material`). */
export class Material extends Attribute {
  /** A material with alpha below 1 makes transparent shapes, which the transparency module draws. */
  override get requiredModule(): RequiredModule | undefined {
    return this.#alpha < 1 ? { module: 'transparencyEffects', what: 'a transparent material' } : undefined;
  }

  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'aggregating';
  /** @inheritdoc */
  readonly attributeType = 'material';
  #diffuse: Color3;
  #specular: Color3;
  #shininess: number;
  #emissive: Color3;
  #alpha: number;
  #doubleSided: boolean;

  constructor(options: MaterialOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'diffuse', 'specular', 'shininess', 'emissive', 'alpha', 'doubleSided'], {
      color: 'the base colour is "diffuse" (sRGB)',
      opacity: 'use "alpha"',
      transparent: 'set "alpha" below 1',
      map: 'textures are attributes: put a Texture before the shape',
      side: 'use "doubleSided: true"',
    });
    const d = MATERIAL_DEFAULTS;
    this.#diffuse = color3(this, 'diffuse', options.diffuse ?? d.diffuse);
    this.#specular = color3(this, 'specular', options.specular ?? d.specular);
    this.#shininess = nonNegativeNumber(this, 'shininess', options.shininess ?? d.shininess);
    this.#emissive = color3(this, 'emissive', options.emissive ?? d.emissive);
    this.#alpha = numberInRange(this, 'alpha', options.alpha ?? d.alpha, 0, 1);
    this.#doubleSided = booleanValue(this, 'doubleSided', options.doubleSided ?? d.doubleSided);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Material';
  }

  /** sRGB diffuse colour. */
  get diffuse(): Color3 {
    return this.#diffuse;
  }

  set diffuse(value: Color3) {
    this.#diffuse = color3(this, 'diffuse', value);
    this.touch();
  }

  /** sRGB specular colour. */
  get specular(): Color3 {
    return this.#specular;
  }

  set specular(value: Color3) {
    this.#specular = color3(this, 'specular', value);
    this.touch();
  }

  /** Blinn-Phong exponent. */
  get shininess(): number {
    return this.#shininess;
  }

  set shininess(value: number) {
    this.#shininess = nonNegativeNumber(this, 'shininess', value);
    this.touch();
  }

  /** sRGB emitted colour. */
  get emissive(): Color3 {
    return this.#emissive;
  }

  set emissive(value: Color3) {
    this.#emissive = color3(this, 'emissive', value);
    this.touch();
  }

  /** Opacity in [0, 1]. */
  get alpha(): number {
    return this.#alpha;
  }

  set alpha(value: number) {
    this.#alpha = numberInRange(this, 'alpha', value, 0, 1);
    this.touch();
  }

  /** Whether back faces are drawn and lit too. */
  get doubleSided(): boolean {
    return this.#doubleSided;
  }

  set doubleSided(value: boolean) {
    this.#doubleSided = booleanValue(this, 'doubleSided', value);
    this.touch();
  }

  /** Whether a transparency technique must draw it (alpha below 1). */
  get transparent(): boolean {
    return this.#alpha < 1;
  }

  /** The diffuse colour in linear light. */
  linearDiffuse(): [number, number, number] {
    return srgbColorToLinear(this.#diffuse);
  }

  /** The specular colour in linear light. */
  linearSpecular(): [number, number, number] {
    return srgbColorToLinear(this.#specular);
  }

  /** The emitted colour in linear light. */
  linearEmissive(): [number, number, number] {
    return srgbColorToLinear(this.#emissive);
  }
}
