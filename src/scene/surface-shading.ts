/**
 * Surface shading attributes: abstract mono attributes of one type, so exactly
 * one surface shading applies to a shape — the innermost. Each is evaluated by a local
 * technique (a Shader); without one, the standard Blinn-Phong shading applies.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import { dependents } from './change-tracking.js';
import { InvalidValueError } from './errors.js';
import type { NodeOptions } from './node.js';
import { Light, PlacedLight } from './light.js';
import { Texture } from './texture.js';
import { integerInRange, invalid, knownOptions, numberInRange } from './validation.js';

/** Base of the surface shading attributes. */
export abstract class SurfaceShading extends Attribute {
  /** Surface shadings (bump mapping, NPR) are drawn by the shading module. */
  override get requiredModule(): RequiredModule {
    return { module: 'shadingEffects', what: 'a surface shading' };
  }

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
 * and a hard-edged highlight. Like every NPR shader it ignores shadows: it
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

/** Options of bump mapping. */
export interface BumpmapOptions extends NodeOptions {
  /**
   * Tangent-space normal map: RGB = (normal + 1) / 2, +Z out of the surface, +X along
   * increasing u, +Y along increasing v (the OpenGL / glTF convention). Must be a
   * `linear` texture: normals are data, not colours.
   */
  normalMap: Texture;
  /** Scales the bump's tilt (the normal's tangential part), 0–8; default 1. */
  strength?: number;
  /**
   * The lights that see the bumps; the others light the shape as if it were smooth.
   * Default: every light. Bumpmaps nested with different lights combine: each light sees
   * the bumps of the innermost Bumpmap that names it (or names no lights).
   */
  lights?: readonly PlacedLight[];
}

function bumpLights(subject: Bumpmap, value: unknown): readonly PlacedLight[] | undefined {
  if (value === undefined) return undefined;
  if (!Array.isArray(value) || value.length === 0)
    return invalid(subject, 'lights', 'a non-empty array of directional, point or spot lights', value);
  for (const light of value) {
    if (light instanceof PlacedLight) continue;
    if (light instanceof Light)
      invalid(
        subject,
        'lights',
        'directional, point or spot lights (ambient light has no direction to bump)',
        light.label(),
      );
    invalid(subject, 'lights', 'directional, point or spot lights', light);
  }
  return Object.freeze([...new Set(value as PlacedLight[])]);
}

/**
 * Bump (normal) mapping: per-fragment normals from a tangent-space
 * normal map, a photorealistic shading that every light in scope uses, shadowed
 * lights included — its shader draws the full-shading and the single-light passes, so
 * shadows fall on the bumps. Needs uvs; tangents are generated when the mesh has none.
 * Mirrors that carry it reflect along the bumped normal (texture and environment mirrors).
 */
export class Bumpmap extends SurfaceShading {
  #normalMap: Texture;
  #strength: number;
  #lights: readonly PlacedLight[] | undefined;

  constructor(options: BumpmapOptions) {
    super(options);
    knownOptions(this, options, ['name', 'normalMap', 'strength', 'lights'], {
      texture: 'use "normalMap"',
      map: 'use "normalMap"',
      scale: 'use "strength"',
      light: 'use "lights": [light]',
    });
    this.#normalMap = this.#validateMap(options?.normalMap);
    this.#normalMap[dependents].add(this);
    this.#strength = numberInRange(this, 'strength', options.strength ?? 1, 0, 8);
    this.#lights = bumpLights(this, options.lights);
  }

  /** The lights that see the bumps; undefined for every light. */
  get lights(): readonly PlacedLight[] | undefined {
    return this.#lights;
  }

  set lights(value: readonly PlacedLight[] | undefined) {
    this.#lights = bumpLights(this, value);
    this.touch();
  }

  /** Whether `light` sees this Bumpmap's bumps (when no Bumpmap further in takes it). */
  bumps(light: Light): boolean {
    return this.#lights === undefined || this.#lights.includes(light as PlacedLight);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Bumpmap';
  }

  /** The tangent-space normal map. */
  get normalMap(): Texture {
    return this.#normalMap;
  }

  set normalMap(value: Texture) {
    const map = this.#validateMap(value);
    this.#normalMap[dependents].delete(this);
    this.#normalMap = map;
    // New pixels in the map change what this attribute draws.
    this.#normalMap[dependents].add(this);
    this.touch();
  }

  /** Tilt scale. */
  get strength(): number {
    return this.#strength;
  }

  set strength(value: number) {
    this.#strength = numberInRange(this, 'strength', value, 0, 8);
    this.touch();
  }

  #validateMap(value: unknown): Texture {
    if (!(value instanceof Texture)) return invalid(this, 'normalMap', 'a Texture (colorSpace "linear")', value);
    if (value.colorSpace !== 'linear') {
      throw new InvalidValueError(
        this.label(),
        'normalMap',
        `${value.label()} has colorSpace "${value.colorSpace}"; a normal map holds data, give it colorSpace "linear"`,
      );
    }
    return value;
  }
}
