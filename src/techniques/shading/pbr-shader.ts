/**
 * The PBRShader: the local technique of `PBRShading` (§6.4). It draws with the standard
 * program and glTF's metallic-roughness model in place of Blinn-Phong, in the
 * full-shading pass (every light, merged shadow lookups) and in each single-light pass
 * that adds a shadowed light, so every shadow technique, mirror, transparency and CSG
 * shade it as they shade the standard surface.
 */
import type { UniformValue } from '../../gl/program.js';
import { srgbToLinear } from '../../scene/color.js';
import { EnvironmentLight } from '../../scene/environment-light.js';
import type { PBRShading } from '../../scene/pbr-shading.js';
import { pbrLightingChunk } from '../../shaders/chunks/pbr-lighting.js';
import type { SurfaceModel } from '../../shaders/standard-program.js';
import type { DrawItem } from '../core/draw-item.js';
import { type PassView, viewToWorldRotation } from '../core/pass-view.js';
import { BRDF_TABLE_SIZE, type PrefilteredEnvironment, SPECULAR_LEVELS } from './environment-lighting.js';
import type { ViewLight } from './light-uniforms.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { ShadingOptions } from './options.js';
import { StandardShader, type SurfaceNormalMap } from './standard-shader.js';

/** Which of its maps a PBR draw samples, and whether it tests alpha. */
interface PBRVariant {
  readonly metallicRoughnessMap: boolean;
  readonly occlusionMap: boolean;
  readonly emissiveMap: boolean;
  readonly alphaCutoff: boolean;
  /** Whether ambient or environment light reaches the draw; without, the split-sum terms are left out. */
  readonly ambient: boolean;
  readonly environment: boolean;
  readonly unlit: boolean;
  /** Bits of the maps placed by the mesh's second uv set: 1 metallic-roughness, 2 occlusion, 4 emissive, 8 normal. */
  readonly uvs1: number;
}

const UVS1_BITS = { metallicRoughnessMap: 1, occlusionMap: 2, emissiveMap: 4, normalMap: 8 } as const;

const models = new Map<string, SurfaceModel>();

/** The lighting model of a variant, made once per variant. */
function pbrModel(v: PBRVariant): SurfaceModel {
  const key = `pbr${v.metallicRoughnessMap ? '-mr' : ''}${v.occlusionMap ? '-ao' : ''}${v.emissiveMap ? '-em' : ''}${v.alphaCutoff ? '-cut' : ''}${v.ambient ? '-amb' : ''}${v.environment ? '-env' : ''}${v.unlit ? '-unlit' : ''}${v.uvs1 ? `-uv1-${v.uvs1}` : ''}`;
  let model = models.get(key);
  if (!model) {
    model = {
      key,
      source: pbrLightingChunk,
      defines: {
        PBR_METALLIC_ROUGHNESS_MAP: v.metallicRoughnessMap,
        PBR_OCCLUSION_MAP: v.occlusionMap,
        PBR_EMISSIVE_MAP: v.emissiveMap,
        PBR_ALPHA_CUTOFF: v.alphaCutoff,
        PBR_AMBIENT: v.ambient,
        PBR_ENVIRONMENT: v.environment,
        PBR_UNLIT: v.unlit,
        PBR_METALLIC_ROUGHNESS_UV1: (v.uvs1 & UVS1_BITS.metallicRoughnessMap) !== 0,
        PBR_OCCLUSION_UV1: (v.uvs1 & UVS1_BITS.occlusionMap) !== 0,
        PBR_EMISSIVE_UV1: (v.uvs1 & UVS1_BITS.emissiveMap) !== 0,
        NORMAL_MAP_UV1: (v.uvs1 & UVS1_BITS.normalMap) !== 0,
      },
      readsUv: v.metallicRoughnessMap || v.occlusionMap || v.emissiveMap,
      readsUv1: v.uvs1 !== 0,
    };
    models.set(key, model);
  }
  return model;
}

const noUniforms: Record<string, UniformValue> = {};

/** Evaluates `PBRShading`. */
export class PBRShader extends StandardShader {
  private readonly textures: [string, WebGLTexture, GLenum?][] = [];
  private readonly surface: {
    model: SurfaceModel;
    uniforms: Record<string, UniformValue>;
    textures: readonly (readonly [string, WebGLTexture, GLenum?])[];
  } = {
    model: pbrModel({
      metallicRoughnessMap: false,
      occlusionMap: false,
      emissiveMap: false,
      alphaCutoff: false,
      ambient: false,
      environment: false,
      unlit: false,
      uvs1: 0,
    }),
    uniforms: {},
    textures: this.textures,
  };
  /** The ambient lights other than the environment, summed. */
  private readonly ambient = new Float32Array(3);
  /** The environment's tint times intensity, linear. */
  private readonly environmentScale = new Float32Array(3);
  /** The normal map as the standard program takes it, made again only when the attribute's changes. */
  private normalMap: SurfaceNormalMap | undefined;

  constructor(
    private readonly res: RenderResources,
    private readonly attribute: PBRShading,
  ) {
    super(res);
  }

  /** @inheritdoc */
  override get label(): string {
    return `PBRShader for ${this.attribute.label()}`;
  }

  /** @inheritdoc */
  override discardsFragments(): boolean {
    return this.attribute.alphaCutoff !== undefined;
  }

  /** @inheritdoc */
  override eval(item: DrawItem, view: PassView, options: ShadingOptions): void {
    const a = this.attribute;
    const hasUvs = item.shape.geometry.uvs !== undefined;
    // A map still loading (or a mesh without uvs) is drawn without that map.
    const gpu = (name: 'metallicRoughnessMap' | 'occlusionMap' | 'emissiveMap') => {
      const texture = a.map(name);
      return texture && hasUvs ? this.res.textures.get(texture) : null;
    };
    const metallicRoughness = gpu('metallicRoughnessMap');
    const occlusion = gpu('occlusionMap');
    const emissive = gpu('emissiveMap');
    // Filled in place: a steady frame allocates nothing per draw.
    const textures = this.textures;
    textures.length = 0;
    if (metallicRoughness) textures.push(['uMetallicRoughnessMap', metallicRoughness.handle]);
    if (occlusion) textures.push(['uOcclusionMap', occlusion.handle]);
    if (emissive) textures.push(['uEmissiveMap', emissive.handle]);
    const uniforms = this.surface.uniforms;
    uniforms.uMetallic = a.metallic;
    uniforms.uRoughness = a.roughness;
    uniforms.uEmissiveStrength = a.emissiveStrength;
    uniforms.uOcclusionStrength = a.occlusionStrength;
    uniforms.uAlphaCutoff = a.alphaCutoff ?? 0;
    // Image-based light only where ambient light goes: the full-shading pass.
    const environmentLight = options.singleLight || a.unlit ? undefined : item.lights.find(isEnvironment);
    const maps = environmentLight && this.res.cache('environmentLighting').get(environmentLight.light);
    // A captured environment lights nothing in a capture (one bounce) nor before its first capture.
    const environment = maps ? environmentLight : undefined;
    // An unlit surface shows its colour once, in the full-shading pass; light passes add nothing.
    uniforms.uUnlitColor = options.singleLight ? 0 : 1;
    if (environment && maps) this.bindEnvironment(environment.light, maps, item, view);
    else if ('uAmbient' in uniforms) delete uniforms.uAmbient;
    const normalMap = a.map('normalMap');
    // Maps on the second set read it only where the mesh has one (else they fall back to its uvs).
    let uvs1 = 0;
    if (item.shape.geometry.uvs1) {
      const drawn = { metallicRoughnessMap: metallicRoughness, occlusionMap: occlusion, emissiveMap: emissive };
      for (const name of a.uvs1Maps)
        if (name === 'normalMap' ? normalMap && hasUvs && this.res.textures.get(normalMap) : drawn[name])
          uvs1 |= UVS1_BITS[name];
    }
    const normalUvs1 = (uvs1 & UVS1_BITS.normalMap) !== 0;
    this.surface.model = pbrModel({
      metallicRoughnessMap: metallicRoughness !== null,
      occlusionMap: occlusion !== null,
      emissiveMap: emissive !== null,
      alphaCutoff: a.alphaCutoff !== undefined,
      // Light passes add no ambient light, and a scene may have none.
      ambient: !options.singleLight && item.lights.some((l) => l.kind === 'ambient'),
      environment: environment !== undefined,
      unlit: a.unlit,
      uvs1,
    });
    if (!normalMap) this.normalMap = undefined;
    else if (
      this.normalMap?.texture !== normalMap ||
      this.normalMap.strength !== a.normalScale ||
      (this.normalMap.secondUvSet ?? false) !== normalUvs1
    )
      this.normalMap = { texture: normalMap, strength: a.normalScale, ...(normalUvs1 ? { secondUvSet: true } : {}) };
    this.draw(item, view, options, noUniforms, this.normalMap, undefined, this.surface);
  }

  /** The environment's maps and scale; the ambient uniform keeps only the other ambient lights. */
  private bindEnvironment(light: EnvironmentLight, maps: PrefilteredEnvironment, item: DrawItem, view: PassView): void {
    const { gl } = this.res.device;
    this.textures.push(
      ['uEnvironmentSpecular', maps.specular, gl.TEXTURE_CUBE_MAP],
      ['uEnvironmentIrradiance', maps.irradiance, gl.TEXTURE_CUBE_MAP],
      ['uEnvironmentBrdf', maps.brdfTable],
    );
    const ambient = this.ambient;
    ambient.fill(0);
    for (const l of item.lights) {
      if (l.kind === 'ambient' && !isEnvironment(l)) for (let c = 0; c < 3; c++) ambient[c]! += l.radiance[c]!;
    }
    const uniforms = this.surface.uniforms;
    uniforms.uAmbient = ambient;
    const scale = this.environmentScale;
    for (let c = 0; c < 3; c++) scale[c] = srgbToLinear(light.color[c]!) * light.intensity;
    uniforms.uEnvironmentScale = scale;
    uniforms.uEnvironmentFromView = viewToWorldRotation(view);
    uniforms.uEnvironmentMaxLevel = SPECULAR_LEVELS - 1;
    uniforms.uEnvironmentBrdfSize = BRDF_TABLE_SIZE;
  }
}

function isEnvironment(l: ViewLight): l is ViewLight & { light: EnvironmentLight } {
  return l.light instanceof EnvironmentLight;
}
