/**
 * glTF's metallic-roughness materials mapped onto effectgraph attributes. By default
 * (`materials: 'pbr'`) a `Material` (base colour, alpha, emissive colour, sides), a
 * `Texture` for the base colour and a `PBRShading` with the metallic and roughness
 * factors, the metallic-roughness, occlusion, emissive and normal textures, the
 * emissive strength and the alpha cutoff. With `materials: 'blinn-phong'` the older
 * approximation: a Blinn-Phong `Material`, the base-colour `Texture` and a `Bumpmap`.
 * glTF factors are linear, effectgraph colours sRGB: every colour is encoded on the
 * way. The Blinn-Phong mapping (documented in docs/gltf.md):
 * - diffuse = baseColor × (1 − metallic); specular = mix(0.04, baseColor, metallic),
 *   the reflectance at normal incidence of a dielectric and of a metal;
 * - shininess = 2 / α² − 2 with α = roughness², the Blinn-Phong exponent whose lobe
 *   matches a Beckmann lobe of that roughness (Walter et al. 2007), kept in [1, 2048];
 * - emissive = emissiveFactor × KHR_materials_emissive_strength, clamped to [0, 1];
 *   an emissive texture enters by its mean colour;
 * - BLEND: alpha = baseColor alpha; MASK: the cutoff decided per texel, baked into the
 *   texture's alpha as 0 or 1; OPAQUE: alpha 1.
 */
import type { Material as GLTFMaterial, Texture as GLTFTexture, TextureInfo } from '@gltf-transform/core';
import type { Attribute } from './attribute.js';
import { linearToSrgb, srgbToLinear, type Color3 } from './color.js';
import { Material } from './material.js';
import { PBRShading, type PBRShadingOptions, type PBRUvs1MapName } from './pbr-shading.js';
import { readTextureTransform, type UvTransform, uvTransformKey } from './gltf-texture-transform.js';
import { Bumpmap } from './surface-shading.js';
import { Texture, type TextureColorSpace, type TexturePixels, type TextureWrap } from './texture.js';

/** How glTF materials are imported: glTF's own shading model, or its Blinn-Phong approximation. */
export type GLTFMaterialShading = 'pbr' | 'blinn-phong';

/** Where a material's textures take their uvs from. */
export interface MaterialUvs {
  /** The TEXCOORD_n set the imported textures use; undefined when the material has none. */
  readonly uvSet: number | undefined;
  /** KHR_texture_transform of the texture that decides the uv set, applied to the mesh's uvs. */
  readonly transform?: UvTransform;
  /**
   * The set the normal, metallic-roughness, occlusion or emissive texture reads where it
   * is not `uvSet` (under PBR): the mesh's `uvs1`; undefined when every texture reads `uvSet`.
   */
  readonly uvSet1?: number;
  /** KHR_texture_transform of the first texture on `uvSet1`, applied to the mesh's `uvs1`. */
  readonly transform1?: UvTransform;
}

/** The slots whose texture may read the second uv set (PBRShading's uvs1Maps); the base colour decides the first. */
const SECOND_SET_SLOTS: Readonly<Record<string, PBRUvs1MapName>> = {
  normalTexture: 'normalMap',
  metallicRoughnessTexture: 'metallicRoughnessMap',
  occlusionTexture: 'occlusionMap',
  emissiveTexture: 'emissiveMap',
};

/** The parts of a material's JSON the mapping reads besides what the reader gives. */
export interface RawMaterial {
  readonly extensions?: Readonly<Record<string, unknown>>;
  readonly pbrMetallicRoughness?: {
    readonly baseColorTexture?: RawTextureInfo;
    readonly metallicRoughnessTexture?: RawTextureInfo;
  };
  readonly normalTexture?: RawTextureInfo;
  readonly occlusionTexture?: RawTextureInfo;
  readonly emissiveTexture?: RawTextureInfo;
}

/** A texture reference's JSON, for its extensions. */
export interface RawTextureInfo {
  readonly extensions?: Readonly<Record<string, unknown>>;
}

/** glTF sampler constants (WebGL enums). */
const NEAREST = 9728;
const CLAMP_TO_EDGE = 33071;
const MIRRORED_REPEAT = 33648;
const LINEAR_MIPMAP_FIRST = 9984;
/** The largest Blinn-Phong exponent the mapping gives: roughness ≈ 0.18 and below. */
const MAX_SHININESS = 2048;
/**
 * Alpha given to a BLEND or MASK material whose factor is 1 but whose texture has
 * translucent texels, so that a transparency technique draws it and the texels'
 * alpha applies (an opaque material ignores texture alpha). 1/1024 less than 1
 * changes a blended colour by under half an 8-bit step.
 */
export const TEXTURE_ALPHA_ONLY = 1 - 1 / 1024;
/** What the Bumpmap attribute accepts as strength. */
const MAX_NORMAL_STRENGTH = 8;

/** Decoded image pixels (bottom row first) of a glTF texture. */
export type TexturePixelSource = (texture: GLTFTexture) => TexturePixels;

/** Maps glTF materials, sharing the effectgraph attributes between the primitives that use one material. */
export class GLTFMaterialMapper {
  readonly #pixels: TexturePixelSource;
  readonly #warn: (message: string) => void;
  readonly #subjects: ReadonlyMap<GLTFMaterial, string>;
  readonly #raw: ReadonlyMap<GLTFMaterial, RawMaterial>;
  readonly #attributes = new Map<string, Attribute[]>();
  /** The attribute lists made for each glTF material (one per uv variant), for animation pointers. */
  readonly #made = new Map<GLTFMaterial, Attribute[][]>();
  readonly #textures = new Map<string, Texture>();
  /** A number per glTF texture, for the keys of `#textures`. */
  readonly #textureIds = new Map<GLTFTexture, number>();
  readonly #warned = new Set<string>();
  readonly #shading: GLTFMaterialShading;
  /** Every material made, in order. */
  readonly materials: Material[] = [];

  /**
   * `subjects` name each material for messages (`materials[1] "paint"`), `raw` holds
   * each one's JSON, whose extensions the reader drops unless they are registered.
   */
  constructor(
    pixels: TexturePixelSource,
    subjects: ReadonlyMap<GLTFMaterial, string>,
    raw: ReadonlyMap<GLTFMaterial, RawMaterial>,
    warn: (message: string) => void,
    shading: GLTFMaterialShading = 'pbr',
  ) {
    this.#shading = shading;
    this.#pixels = pixels;
    this.#subjects = subjects;
    this.#raw = raw;
    this.#warn = warn;
  }

  /**
   * The uv set the material's imported textures read: the base colour's, else the
   * normal map's (and under PBR else the metallic-roughness, occlusion or emissive texture's).
   */
  uvsOf(material: GLTFMaterial | null): MaterialUvs {
    if (!material) return { uvSet: undefined };
    const raw = this.#raw.get(material) ?? {};
    const slots: [TextureInfo | null, RawTextureInfo | undefined][] = [
      [
        material.getBaseColorTexture() ? material.getBaseColorTextureInfo() : null,
        raw.pbrMetallicRoughness?.baseColorTexture,
      ],
      [material.getNormalTexture() ? material.getNormalTextureInfo() : null, raw.normalTexture],
      ...(this.#shading === 'pbr'
        ? ([
            [
              material.getMetallicRoughnessTexture() ? material.getMetallicRoughnessTextureInfo() : null,
              raw.pbrMetallicRoughness?.metallicRoughnessTexture,
            ],
            [material.getOcclusionTexture() ? material.getOcclusionTextureInfo() : null, raw.occlusionTexture],
            [material.getEmissiveTexture() ? material.getEmissiveTextureInfo() : null, raw.emissiveTexture],
          ] as [TextureInfo | null, RawTextureInfo | undefined][])
        : []),
    ];
    const subject = this.#subjects.get(material) ?? 'material';
    const setOf = ([info, raw]: [TextureInfo | null, RawTextureInfo | undefined]) =>
      readTextureTransform(raw, subject)?.texCoord ?? info!.getTexCoord();
    const first = slots.find(([info]) => info !== null);
    if (!first) return { uvSet: undefined };
    const transform = readTextureTransform(first[1], subject);
    const uvSet = setOf(first);
    // Under PBR, the first of the normal, metallic-roughness, occlusion and emissive textures on another set gives uvs1.
    const second =
      this.#shading === 'pbr' ? slots.slice(1).find((s) => s[0] !== null && setOf(s) !== uvSet) : undefined;
    const transform1 = second ? readTextureTransform(second[1], subject) : undefined;
    return {
      uvSet,
      ...(transform ? { transform } : {}),
      ...(second ? { uvSet1: setOf(second) } : {}),
      ...(transform1 ? { transform1 } : {}),
    };
  }

  /**
   * The attributes of a primitive with `material` (null = glTF's default material),
   * given whether its mesh has the uvs the textures need (`hasUvs1`: the second set, `uvs1`)
   * and whether it is a surface (false: lines or points, drawn unlit).
   */
  attributesFor(material: GLTFMaterial | null, hasUvs: boolean, hasUvs1 = false, surface = true): Attribute[] {
    // Blinn-Phong splits the base colour by metallic; unlit lines show all of it (three.js's LineBasicMaterial).
    const unlit = !surface && this.#shading === 'blinn-phong';
    const key = `${material ? this.#subjects.get(material) : 'default'}|${hasUvs}|${hasUvs1}${unlit ? '|unlit' : ''}`;
    let list = this.#attributes.get(key);
    if (!list) {
      list = this.#map(material, hasUvs, hasUvs1, unlit);
      this.#attributes.set(key, list);
      if (material) this.#made.set(material, [...(this.#made.get(material) ?? []), list]);
    }
    return list;
  }

  /** The attributes made for `material` so far, one list per uv variant; empty when no shape uses it. */
  madeFor(material: GLTFMaterial): readonly (readonly Attribute[])[] {
    return this.#made.get(material) ?? [];
  }

  /** How materials are shaded in this import. */
  get shading(): GLTFMaterialShading {
    return this.#shading;
  }

  #map(material: GLTFMaterial | null, hasUvs: boolean, hasUvs1: boolean, unlit: boolean): Attribute[] {
    if (!material && this.#shading === 'pbr')
      return [
        this.#pbrMaterial('glTF default material', [1, 1, 1], [0, 0, 0], 1, false),
        new PBRShading({ name: 'glTF default material', metallic: 1, roughness: 1 }),
      ];
    if (!material)
      return [
        this.#material({
          name: 'glTF default material',
          base: [1, 1, 1, 1],
          metallic: unlit ? 0 : 1,
          roughness: 1,
          emissive: [0, 0, 0],
          alpha: 1,
          doubleSided: false,
        }),
      ];
    const subject = this.#subjects.get(material)!;
    const name = material.getName() || subject;
    const raw = this.#raw.get(material) ?? {};
    const extensions = raw.extensions ?? {};
    if (this.#shading === 'pbr') return this.#mapPBR(material, hasUvs, hasUvs1, subject, name, raw);
    for (const extension of Object.keys(extensions)) {
      if (extension !== 'KHR_materials_emissive_strength')
        this.#once(
          `${subject}: extension ${extension} is not imported; the core metallic-roughness parameters are used`,
        );
    }
    if (material.getMetallicRoughnessTexture())
      this.#once(
        `${subject}: the metallicRoughnessTexture is not imported (Blinn-Phong has no per-texel roughness); its factors are used`,
      );
    if (material.getOcclusionTexture()) this.#once(`${subject}: the occlusionTexture is not imported`);
    const base = material.getBaseColorFactor();
    const mode = material.getAlphaMode();
    const attributes: Attribute[] = [];
    let alpha = mode === 'BLEND' ? base[3] : mode === 'MASK' ? (base[3] >= material.getAlphaCutoff() ? 1 : 0) : 1;
    const baseTexture = material.getBaseColorTexture();
    const baseInfo = material.getBaseColorTextureInfo();
    const uvSet = this.uvsOf(material).uvSet;
    if (baseTexture && baseInfo && !hasUvs)
      this.#once(
        `${subject}: its baseColorTexture needs TEXCOORD_${baseInfo.getTexCoord()}, which a primitive using it lacks; that primitive gets the factor only`,
      );
    if (baseTexture && baseInfo && hasUvs) {
      this.#checkTransform(raw.pbrMetallicRoughness?.baseColorTexture, subject, 'baseColorTexture', material);
      const texture = this.#texture(
        baseTexture,
        baseInfo,
        'srgb',
        mode === 'MASK' ? { cutoff: material.getAlphaCutoff(), factor: base[3] } : undefined,
      );
      attributes.push(texture);
      const translucent = hasTranslucentTexels(texture.source as TexturePixels);
      // Under MASK the baked texture has decided every texel, the factor included.
      if (mode === 'MASK') alpha = translucent ? TEXTURE_ALPHA_ONLY : 1;
      else if (mode === 'BLEND' && alpha === 1 && translucent) alpha = TEXTURE_ALPHA_ONLY;
    }
    const normalTexture = material.getNormalTexture();
    const normalInfo = material.getNormalTextureInfo();
    if (normalTexture && normalInfo) {
      if (!hasUvs)
        this.#once(
          `${subject}: its normalTexture needs TEXCOORD_${normalInfo.getTexCoord()}, which a primitive using it lacks; that primitive is not bump mapped`,
        );
      else if (normalInfo.getTexCoord() !== uvSet)
        this.#once(
          `${subject}: its normalTexture reads TEXCOORD_${normalInfo.getTexCoord()} and its baseColorTexture TEXCOORD_${uvSet}; the Blinn-Phong mapping places every texture by one uv set, so the normal map is left out`,
        );
      else {
        this.#checkTransform(raw.normalTexture, subject, 'normalTexture', material);
        const scale = material.getNormalScale();
        const strength = Math.min(MAX_NORMAL_STRENGTH, Math.max(0, scale));
        if (strength !== scale)
          this.#once(
            `${subject}: normalTexture scale ${scale} is outside the Bumpmap strength range [0, ${MAX_NORMAL_STRENGTH}]; ${strength} is used`,
          );
        attributes.push(
          new Bumpmap({
            name: `${name} normal map`,
            normalMap: this.#texture(normalTexture, normalInfo, 'linear'),
            strength,
          }),
        );
      }
    }
    const strength = emissiveStrength(extensions);
    let emissive = material.getEmissiveFactor().map((c) => c * strength) as [number, number, number];
    const emissiveTexture = material.getEmissiveTexture();
    if (emissiveTexture && emissive.some((c) => c > 0)) {
      const mean = meanLinearColor(this.#pixels(emissiveTexture));
      emissive = [emissive[0] * mean[0], emissive[1] * mean[1], emissive[2] * mean[2]];
      this.#once(`${subject}: the emissiveTexture enters by its mean colour (Material has one emissive colour)`);
    }
    if (emissive.some((c) => c > 1))
      this.#once(`${subject}: emissive ${emissive.map((c) => c.toFixed(3)).join(', ')} is clamped to [0, 1]`);
    attributes.push(
      this.#material({
        name,
        base: [base[0], base[1], base[2], base[3]],
        metallic: unlit ? 0 : material.getMetallicFactor(),
        roughness: material.getRoughnessFactor(),
        emissive,
        alpha,
        doubleSided: material.getDoubleSided(),
      }),
    );
    return attributes;
  }

  /**
   * glTF's model itself: the factors and every texture on the primitive's uv set, and the
   * metallic-roughness, occlusion and emissive textures also on a second one (`uvs1`).
   */
  #mapPBR(
    material: GLTFMaterial,
    hasUvs: boolean,
    hasUvs1: boolean,
    subject: string,
    name: string,
    raw: RawMaterial,
  ): Attribute[] {
    const extensions = raw.extensions ?? {};
    for (const extension of Object.keys(extensions)) {
      if (extension !== 'KHR_materials_emissive_strength' && extension !== 'KHR_materials_unlit')
        this.#once(
          `${subject}: extension ${extension} is not imported; the core metallic-roughness parameters are used`,
        );
    }
    const unlit = extensions.KHR_materials_unlit !== undefined;
    const base = material.getBaseColorFactor();
    const mode = material.getAlphaMode();
    const uvs = this.uvsOf(material);
    const uvSet = uvs.uvSet;
    const uvs1Maps: PBRUvs1MapName[] = [];
    const attributes: Attribute[] = [];
    const options: PBRShadingOptions = {
      name: `${name} shading`,
      metallic: clamp01(material.getMetallicFactor()),
      roughness: clamp01(material.getRoughnessFactor()),
      emissiveStrength: emissiveStrength(extensions),
      ...(unlit ? { unlit: true } : {}),
    };
    // BLEND: the factor's alpha (or just under 1 for translucent texels); MASK: a cutoff test in opaque passes.
    let alpha = mode === 'BLEND' ? base[3] : mode === 'MASK' ? (base[3] >= material.getAlphaCutoff() ? 1 : 0) : 1;
    /** A texture slot on the primitive's uv set, or null with a warning why not. */
    const slot = (
      texture: GLTFTexture | null,
      info: TextureInfo | null,
      slotName: string,
      rawInfo: RawTextureInfo | undefined,
    ): { texture: GLTFTexture; info: TextureInfo } | null => {
      if (!texture || !info) return null;
      if (!hasUvs) {
        this.#once(
          `${subject}: its ${slotName} needs TEXCOORD_${info.getTexCoord()}, which a primitive using it lacks; that primitive gets the factor only`,
        );
        return null;
      }
      const texCoord = readTextureTransform(rawInfo, subject)?.texCoord ?? info.getTexCoord();
      const secondMap = SECOND_SET_SLOTS[slotName];
      if (texCoord !== uvSet && (texCoord !== uvs.uvSet1 || !secondMap)) {
        // The base colour decides the first set, so only a third set gets here.
        this.#once(
          `${subject}: its ${slotName} reads TEXCOORD_${texCoord}, a third uv set besides TEXCOORD_${uvSet} and TEXCOORD_${uvs.uvSet1} of its other textures; effectgraph meshes carry two uv sets, so it is left out`,
        );
        return null;
      }
      if (texCoord !== uvSet) {
        if (!hasUvs1) {
          this.#once(
            `${subject}: its ${slotName} needs TEXCOORD_${texCoord}, which a primitive using it lacks; that primitive gets the factor only`,
          );
          return null;
        }
        uvs1Maps.push(secondMap!);
      }
      this.#checkTransform(rawInfo, subject, slotName, material, texCoord !== uvSet);
      return { texture, info };
    };
    const baseColor = slot(
      material.getBaseColorTexture(),
      material.getBaseColorTextureInfo(),
      'baseColorTexture',
      raw.pbrMetallicRoughness?.baseColorTexture,
    );
    if (baseColor) {
      const texture = this.#texture(
        baseColor.texture,
        baseColor.info,
        'srgb',
        mode === 'MASK' ? { cutoff: material.getAlphaCutoff(), factor: base[3] } : undefined,
      );
      attributes.push(texture);
      if (mode === 'MASK') {
        // The baked texture holds 0 or 1 per texel, the factor included; the shader drops the 0s.
        alpha = 1;
        options.alphaCutoff = 0.5;
      } else if (mode === 'BLEND' && alpha === 1 && hasTranslucentTexels(texture.source as TexturePixels))
        alpha = TEXTURE_ALPHA_ONLY;
    }
    const metallicRoughness = slot(
      material.getMetallicRoughnessTexture(),
      material.getMetallicRoughnessTextureInfo(),
      'metallicRoughnessTexture',
      raw.pbrMetallicRoughness?.metallicRoughnessTexture,
    );
    if (metallicRoughness)
      options.metallicRoughnessMap = this.#texture(metallicRoughness.texture, metallicRoughness.info, 'linear');
    const occlusion = slot(
      material.getOcclusionTexture(),
      material.getOcclusionTextureInfo(),
      'occlusionTexture',
      raw.occlusionTexture,
    );
    if (occlusion) {
      options.occlusionMap = this.#texture(occlusion.texture, occlusion.info, 'linear');
      options.occlusionStrength = clamp01(material.getOcclusionStrength());
    }
    const emissive = slot(
      material.getEmissiveTexture(),
      material.getEmissiveTextureInfo(),
      'emissiveTexture',
      raw.emissiveTexture,
    );
    if (emissive) options.emissiveMap = this.#texture(emissive.texture, emissive.info, 'srgb');
    const normal = slot(
      material.getNormalTexture(),
      material.getNormalTextureInfo(),
      'normalTexture',
      raw.normalTexture,
    );
    if (normal) {
      const scale = material.getNormalScale();
      const strength = Math.min(MAX_NORMAL_STRENGTH, Math.max(0, scale));
      if (strength !== scale)
        this.#once(
          `${subject}: normalTexture scale ${scale} is outside the normalScale range [0, ${MAX_NORMAL_STRENGTH}]; ${strength} is used`,
        );
      options.normalMap = this.#texture(normal.texture, normal.info, 'linear');
      options.normalScale = strength;
    }
    if (uvs1Maps.length > 0) options.uvs1Maps = uvs1Maps;
    const factor = material.getEmissiveFactor();
    attributes.push(
      this.#pbrMaterial(name, base, factor, clamp01(alpha), material.getDoubleSided()),
      new PBRShading(options),
    );
    return attributes;
  }

  #pbrMaterial(
    name: string,
    base: readonly number[],
    emissive: readonly number[],
    alpha: number,
    doubleSided: boolean,
  ): Material {
    const encode = (c: readonly number[]): Color3 => [
      linearToSrgb(clamp01(c[0]!)),
      linearToSrgb(clamp01(c[1]!)),
      linearToSrgb(clamp01(c[2]!)),
    ];
    const material = new Material({ name, diffuse: encode(base), emissive: encode(emissive), alpha, doubleSided });
    this.materials.push(material);
    return material;
  }

  #material(p: {
    name: string;
    base: readonly number[];
    metallic: number;
    roughness: number;
    emissive: readonly number[];
    alpha: number;
    doubleSided: boolean;
  }): Material {
    const m = clamp01(p.metallic),
      r = clamp01(p.roughness);
    const encode = (c: readonly number[]): Color3 => [
      linearToSrgb(clamp01(c[0]!)),
      linearToSrgb(clamp01(c[1]!)),
      linearToSrgb(clamp01(c[2]!)),
    ];
    const diffuse = p.base.slice(0, 3).map((c) => c * (1 - m));
    const specular = p.base.slice(0, 3).map((c) => 0.04 * (1 - m) + c * m);
    const a = r * r;
    const shininess = a === 0 ? MAX_SHININESS : Math.min(MAX_SHININESS, Math.max(1, 2 / (a * a) - 2));
    const material = new Material({
      name: p.name,
      diffuse: encode(diffuse),
      specular: encode(specular),
      shininess,
      emissive: encode(p.emissive),
      alpha: clamp01(p.alpha),
      doubleSided: p.doubleSided,
    });
    this.materials.push(material);
    return material;
  }

  #texture(
    source: GLTFTexture,
    info: TextureInfo,
    colorSpace: TextureColorSpace,
    mask?: { cutoff: number; factor: number },
  ): Texture {
    if (!this.#textureIds.has(source)) this.#textureIds.set(source, this.#textureIds.size);
    const key = [
      this.#textureIds.get(source),
      info.getWrapS(),
      info.getWrapT(),
      info.getMagFilter(),
      info.getMinFilter(),
      colorSpace,
      mask?.cutoff,
      mask?.factor,
    ].join('|');
    let texture = this.#textures.get(key);
    if (!texture) {
      let pixels = this.#pixels(source);
      if (mask) pixels = thresholdAlpha(pixels, mask.cutoff, mask.factor);
      const min = info.getMinFilter();
      texture = new Texture(pixels, {
        name: source.getName() || source.getURI() || 'glTF texture',
        colorSpace,
        wrap: [wrapOf(info.getWrapS()), wrapOf(info.getWrapT())],
        filter: info.getMagFilter() === NEAREST ? 'nearest' : 'linear',
        mipmaps: min === null || min >= LINEAR_MIPMAP_FIRST,
      });
      this.#textures.set(key, texture);
    }
    return texture;
  }

  /**
   * Each of the mesh's uv sets carries one KHR_texture_transform (see
   * gltf-texture-transform.ts); a texture with another than its set's, or with an
   * extension not read, is said to be misplaced.
   */
  #checkTransform(
    raw: RawTextureInfo | undefined,
    subject: string,
    slot: string,
    material: GLTFMaterial,
    secondSet = false,
  ): void {
    for (const extension of Object.keys(raw?.extensions ?? {})) {
      if (extension !== 'KHR_texture_transform')
        this.#once(
          `${subject}: ${slot} extension ${extension} is not imported; the texture is placed by its plain uvs`,
        );
    }
    const uvs = this.uvsOf(material);
    const applied = secondSet ? uvs.transform1 : uvs.transform;
    const own = readTextureTransform(raw, subject);
    if (uvTransformKey(own) !== uvTransformKey(applied))
      this.#once(
        `${subject}: ${slot} has another KHR_texture_transform than the texture whose transform its uv set carries; it is placed by that one`,
      );
  }

  #once(message: string): void {
    if (this.#warned.has(message)) return;
    this.#warned.add(message);
    this.#warn(message);
  }
}

function clamp01(x: number): number {
  return Math.min(1, Math.max(0, x));
}

function wrapOf(mode: number): TextureWrap {
  return mode === CLAMP_TO_EDGE ? 'clamp' : mode === MIRRORED_REPEAT ? 'mirror' : 'repeat';
}

function emissiveStrength(extensions: Readonly<Record<string, unknown>>): number {
  const ext = extensions.KHR_materials_emissive_strength as { emissiveStrength?: unknown } | undefined;
  const value = ext?.emissiveStrength;
  return typeof value === 'number' && Number.isFinite(value) && value >= 0 ? value : 1;
}

export function hasTranslucentTexels(pixels: TexturePixels): boolean {
  for (let i = 3; i < pixels.data.length; i += 4) if (pixels.data[i]! < 255) return true;
  return false;
}

/** MASK: a texel is opaque where factor × its alpha reaches the cutoff, else fully transparent. */
function thresholdAlpha(pixels: TexturePixels, cutoff: number, factor: number): TexturePixels {
  const data = Uint8Array.from(pixels.data);
  for (let i = 3; i < data.length; i += 4) data[i] = (factor * data[i]!) / 255 >= cutoff ? 255 : 0;
  return { width: pixels.width, height: pixels.height, data };
}

function meanLinearColor(pixels: TexturePixels): [number, number, number] {
  const sum = [0, 0, 0];
  const count = pixels.width * pixels.height;
  for (let p = 0; p < count; p++) for (let c = 0; c < 3; c++) sum[c] += srgbToLinear(pixels.data[p * 4 + c]! / 255);
  return [sum[0]! / count, sum[1]! / count, sum[2]! / count];
}
