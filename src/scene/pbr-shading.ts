/**
 * Physically based shading: glTF 2.0's metallic-roughness model as a surface-shading
 * attribute. It is a surface shading rather than a kind of material because shading
 * models are declared that way (one per shape, the innermost wins) and evaluated by a
 * local technique in every pass type; the `Material` before the shape keeps what all
 * shadings share — base colour (`diffuse`), `alpha`, `emissive`, `doubleSided` — so
 * transparency, mirrors, shadows and CSG read it as they read any material.
 */
import type { RequiredModule } from './effect-module-name.js';
import { dependents } from './change-tracking.js';
import { InvalidValueError } from './errors.js';
import type { NodeOptions } from './node.js';
import { SurfaceShading } from './surface-shading.js';
import { Texture } from './texture.js';
import { booleanValue, invalid, knownOptions, nonNegativeNumber, numberInRange } from './validation.js';

/** The texture slots of a `PBRShading`. */
export type PBRMapName = 'metallicRoughnessMap' | 'occlusionMap' | 'emissiveMap' | 'normalMap';

/**
 * The maps that may be placed by the mesh's second uv set (`Mesh.uvs1`): every map of a
 * `PBRShading`. The base-colour `Texture` reads the first set, `uvs`.
 */
export type PBRUvs1MapName = 'metallicRoughnessMap' | 'occlusionMap' | 'emissiveMap' | 'normalMap';

const UVS1_MAPS: readonly PBRUvs1MapName[] = ['metallicRoughnessMap', 'occlusionMap', 'emissiveMap', 'normalMap'];

/** Options of physically based shading; every one is optional. */
export interface PBRShadingOptions extends NodeOptions {
  /** 0 for a dielectric, 1 for a metal; default 0. */
  metallic?: number;
  /** Perceptual roughness, 0 (polished) to 1 (matte); default 1. Values below 0.045 shade as 0.045. */
  roughness?: number;
  /** `linear` texture: green scales roughness, blue scales metallic (glTF's packing). */
  metallicRoughnessMap?: Texture;
  /** `linear` texture: red is the ambient occlusion, applied to ambient light only. */
  occlusionMap?: Texture;
  /** How much of the occlusion map applies, 0–1; default 1. */
  occlusionStrength?: number;
  /** `srgb` texture multiplied into the material's emissive colour. */
  emissiveMap?: Texture;
  /** Multiplies the emitted light (KHR_materials_emissive_strength), ≥ 0; default 1. */
  emissiveStrength?: number;
  /** `linear` tangent-space normal map (OpenGL/glTF convention, as `Bumpmap` takes). */
  normalMap?: Texture;
  /** Scales the normal map's tilt, 0–8; default 1 (glTF's `normalTexture.scale`). */
  normalScale?: number;
  /**
   * Alpha test (glTF's `MASK` mode): fragments whose alpha (material alpha times the
   * texture's) is below the cutoff are not drawn, the others are opaque. Absent: no test.
   */
  alphaCutoff?: number;
  /**
   * Unlit (KHR_materials_unlit): the surface shows its base colour (times the base-colour
   * map) whatever the lights, as three.js's `MeshBasicMaterial`; default false.
   */
  unlit?: boolean;
  /**
   * The maps placed by the mesh's second uv set (`Mesh.uvs1`, glTF's TEXCOORD_1: an
   * occlusion map baked on its own unwrap) instead of its `uvs`; default none. A normal
   * map on the second set takes its generated tangents from that set. A mesh without
   * `uvs1` draws these maps at its `uvs`.
   */
  uvs1Maps?: readonly PBRUvs1MapName[];
}

const MAP_COLOR_SPACES: Record<PBRMapName, 'linear' | 'srgb'> = {
  metallicRoughnessMap: 'linear',
  occlusionMap: 'linear',
  emissiveMap: 'srgb',
  normalMap: 'linear',
};

/**
 * Physically based shading (glTF 2.0 metallic-roughness: GGX distribution, Smith
 * height-correlated visibility, Schlick Fresnel, Lambert diffuse). Its shader draws the
 * full-shading and the single-light passes, so shadows, mirrors, transparency and CSG
 * combine with it as with the standard shading. Base colour, alpha and emissive colour
 * come from the `Material`, a base-colour map from the `Texture` before the shape.
 * Evaluated by the `pbrEffects` module.
 */
export class PBRShading extends SurfaceShading {
  /** PBR is drawn by its own module, so bundles without it carry none of its code. */
  override get requiredModule(): RequiredModule {
    return { module: 'pbrEffects', what: 'physically based shading' };
  }

  #metallic: number;
  #roughness: number;
  #occlusionStrength: number;
  #emissiveStrength: number;
  #normalScale: number;
  #alphaCutoff: number | undefined;
  #unlit: boolean;
  #uvs1Maps: readonly PBRUvs1MapName[];
  readonly #maps: Partial<Record<PBRMapName, Texture>> = {};

  constructor(options: PBRShadingOptions = {}) {
    super(options);
    knownOptions(
      this,
      options,
      [
        'name',
        'metallic',
        'roughness',
        'metallicRoughnessMap',
        'occlusionMap',
        'occlusionStrength',
        'emissiveMap',
        'emissiveStrength',
        'normalMap',
        'normalScale',
        'alphaCutoff',
        'unlit',
        'uvs1Maps',
      ],
      {
        metalness: 'use "metallic"',
        baseColor: 'the base colour is the Material\'s "diffuse" (sRGB)',
        color: 'the base colour is the Material\'s "diffuse" (sRGB)',
        map: 'a base-colour map is a Texture attribute before the shape',
        emissive: 'the emitted colour is the Material\'s "emissive"; PBRShading has "emissiveStrength"',
        aoMap: 'use "occlusionMap"',
        roughnessMap: 'use "metallicRoughnessMap" (green: roughness, blue: metallic)',
        metalnessMap: 'use "metallicRoughnessMap" (green: roughness, blue: metallic)',
      },
    );
    this.#metallic = numberInRange(this, 'metallic', options.metallic ?? 0, 0, 1);
    this.#roughness = numberInRange(this, 'roughness', options.roughness ?? 1, 0, 1);
    this.#occlusionStrength = numberInRange(this, 'occlusionStrength', options.occlusionStrength ?? 1, 0, 1);
    this.#emissiveStrength = nonNegativeNumber(this, 'emissiveStrength', options.emissiveStrength ?? 1);
    this.#normalScale = numberInRange(this, 'normalScale', options.normalScale ?? 1, 0, 8);
    this.#alphaCutoff =
      options.alphaCutoff === undefined ? undefined : numberInRange(this, 'alphaCutoff', options.alphaCutoff, 0, 1);
    this.#unlit = booleanValue(this, 'unlit', options.unlit ?? false);
    this.#uvs1Maps = this.#checkUvs1Maps(options.uvs1Maps ?? []);
    for (const name of Object.keys(MAP_COLOR_SPACES) as PBRMapName[]) {
      const map = options[name];
      if (map !== undefined) this.#setMap(name, map);
    }
  }

  /** @inheritdoc */
  get kind(): string {
    return 'PBRShading';
  }

  /** 0 for a dielectric, 1 for a metal. */
  get metallic(): number {
    return this.#metallic;
  }

  set metallic(value: number) {
    this.#metallic = numberInRange(this, 'metallic', value, 0, 1);
    this.touch();
  }

  /** Perceptual roughness (shaded as at least 0.045). */
  get roughness(): number {
    return this.#roughness;
  }

  set roughness(value: number) {
    this.#roughness = numberInRange(this, 'roughness', value, 0, 1);
    this.touch();
  }

  /** How much of the occlusion map applies. */
  get occlusionStrength(): number {
    return this.#occlusionStrength;
  }

  set occlusionStrength(value: number) {
    this.#occlusionStrength = numberInRange(this, 'occlusionStrength', value, 0, 1);
    this.touch();
  }

  /** Multiplies the emitted light. */
  get emissiveStrength(): number {
    return this.#emissiveStrength;
  }

  set emissiveStrength(value: number) {
    this.#emissiveStrength = nonNegativeNumber(this, 'emissiveStrength', value);
    this.touch();
  }

  /** Scales the normal map's tilt. */
  get normalScale(): number {
    return this.#normalScale;
  }

  set normalScale(value: number) {
    this.#normalScale = numberInRange(this, 'normalScale', value, 0, 8);
    this.touch();
  }

  /** The alpha-test threshold, or undefined for none. */
  get alphaCutoff(): number | undefined {
    return this.#alphaCutoff;
  }

  set alphaCutoff(value: number | undefined) {
    this.#alphaCutoff = value === undefined ? undefined : numberInRange(this, 'alphaCutoff', value, 0, 1);
    this.touch();
  }

  /** Whether the surface shows its base colour unlit. */
  get unlit(): boolean {
    return this.#unlit;
  }

  set unlit(value: boolean) {
    this.#unlit = booleanValue(this, 'unlit', value);
    this.touch();
  }

  /** The maps placed by the mesh's second uv set (`Mesh.uvs1`). */
  get uvs1Maps(): readonly PBRUvs1MapName[] {
    return this.#uvs1Maps;
  }

  set uvs1Maps(value: readonly PBRUvs1MapName[]) {
    this.#uvs1Maps = this.#checkUvs1Maps(value);
    this.touch();
  }

  #checkUvs1Maps(value: unknown): readonly PBRUvs1MapName[] {
    const expected = `an array of map names from ${UVS1_MAPS.join(', ')}`;
    if (!Array.isArray(value)) invalid(this, 'uvs1Maps', expected, value);
    for (const name of value) if (!UVS1_MAPS.includes(name)) invalid(this, 'uvs1Maps', expected, name);
    return Object.freeze([...new Set(value as PBRUvs1MapName[])]);
  }

  /** The texture in slot `name`, or undefined. */
  map(name: PBRMapName): Texture | undefined {
    return this.#maps[name];
  }

  /** Puts `texture` into slot `name` (undefined empties it). */
  setMap(name: PBRMapName, texture: Texture | undefined): void {
    if (!(name in MAP_COLOR_SPACES)) invalid(this, 'setMap', Object.keys(MAP_COLOR_SPACES).join(', '), name);
    if (texture === undefined) {
      this.#maps[name]?.[dependents].delete(this);
      delete this.#maps[name];
    } else this.#setMap(name, texture);
    this.touch();
  }

  #setMap(name: PBRMapName, value: unknown): void {
    if (!(value instanceof Texture)) invalid(this, name, `a Texture (colorSpace "${MAP_COLOR_SPACES[name]}")`, value);
    const wanted = MAP_COLOR_SPACES[name];
    if (value.colorSpace !== wanted) {
      throw new InvalidValueError(
        this.label(),
        name,
        `${value.label()} has colorSpace "${value.colorSpace}"; ${name === 'emissiveMap' ? 'an emissive map holds colours' : 'this map holds data'}, give it colorSpace "${wanted}"`,
      );
    }
    this.#maps[name]?.[dependents].delete(this);
    this.#maps[name] = value;
    // New pixels in the map change what this attribute draws.
    value[dependents].add(this);
  }
}
