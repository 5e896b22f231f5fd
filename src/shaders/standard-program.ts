import { blinnPhongChunk, shadeBlinnPhongChunk } from './chunks/blinn-phong.js';
import { colorSpaceChunk } from './chunks/color-space.js';
import { csgVisibilityGLSL } from './chunks/csg-visibility.js';
import { shadowedLightsKey, type ShadowChunks, type ShadowedLightFeature } from './chunks/shadowed-lights.js';
import { fragmentDepthChunk } from './chunks/fragment-depth.js';
import { depthPeelChunk } from './chunks/depth-peel.js';
import { nprLightingChunk } from './chunks/npr-lighting.js';
import { standardFragmentChunk } from './chunks/standard-fragment.js';
import { standardVertexChunk } from './chunks/standard-vertex.js';
import { type DeformFeatures, deformChunk, deformDefines, deformKey } from './chunks/deform-vertex.js';
import { composeProgram, type ComposedProgram } from './composer.js';

/**
 * A lighting model that a shader outside the standard program brings (PBR): its GLSL
 * defines `prepareSurface`, `surfaceLightTerm` and `surfaceBaseTerm` (declared in the
 * blinn-phong chunk), which replace Blinn-Phong's per-light term and its ambient and
 * emitted light. Everything else — lights, merged and single-light shadow lookups,
 * reflections, depth peeling, CSG's clip matrix — stays the standard program's.
 */
export interface SurfaceModel {
  /** Determines `source` and `defines` exactly; part of the program's cache key. */
  readonly key: string;
  /** The model's GLSL, placed last in the fragment stage. */
  readonly source: string;
  /** Its own `#define`s. */
  readonly defines: Readonly<Record<string, boolean | number>>;
  /** Whether it samples textures at the mesh's uvs. */
  readonly readsUv: boolean;
  /** Whether it also samples at the mesh's second uv set (`Mesh.uvs1`, in the uv stream's zw). */
  readonly readsUv1?: boolean;
}

/** The features of the standard surface program; each combination is one program. */
export interface StandardFeatures {
  readonly directionalLights: number;
  readonly pointLights: number;
  readonly spotLights: number;
  readonly diffuseMap: boolean;
  readonly doubleSided: boolean;
  /** `srgb` when writing an 8-bit display target, `linear` for float targets. */
  readonly output: 'srgb' | 'linear';
  /** What the fragment stage writes to gl_FragDepth (the depth convention's choice, perspective only). */
  readonly fragmentDepth: 'none' | 'linear-in-w' | 'logarithmic';
  /** Opaque passes write alpha 1, so a texture's alpha never punches holes in the canvas. */
  readonly opaque: boolean;
  /** Whether the mesh has vertex normals; without them it is lit with flat face normals. */
  readonly normals: boolean;
  /** Blinn-Phong, its toon variant (flat diffuse bands, hard highlight), or an NPR model of chunks/npr-lighting.ts. */
  readonly lighting: 'blinn-phong' | 'toon' | 'gooch' | 'hatching';
  /** Shadow-map lookup for the single light of a light pass: none, a 2D map, a cube map (point lights) or a soft shadow. */
  readonly shadowMap: 'none' | '2d' | 'cube' | 'soft';
  /** PCF taps per side of the square filter grid (1–5). */
  readonly shadowTapsPerSide: number;
  /**
   * A mirror's reflection from a texture, mixed into the colour by brightness: `cube`
   * along the reflected ray (environment mirrors), `screen` at the fragment's screen
   * position (texture mirrors), `screen-srgb` likewise from a texture of sRGB-encoded
   * values (a stencil mirror's reflection copied from the canvas); `surface` only scales
   * the colour by 1 − brightness (light passes).
   */
  readonly reflection: 'none' | 'cube' | 'screen' | 'screen-srgb' | 'surface';
  /**
   * Tangent-space normal map (Bumpmap): needs uvs, normals and the tangent stream;
   * lighting and reflection use the bumped normal, shadow biasing the geometric one.
   */
  readonly normalMap: boolean;
  /**
   * Bumpmaps that name their lights: each light sees the smooth normal or one of one or
   * two normal maps (the first is `normalMap`'s), chosen per light by uniform. Absent:
   * every light sees the one map's normal.
   */
  readonly lightNormalMaps?: 1 | 2;
  /**
   * CSG shading: the clip position is `uClipFromObject · position`, the very
   * expression the CSG library rasterises, so the depth test EQUAL finds its depth.
   */
  readonly clipFromObject: boolean;
  /** Full-shading passes: shadowed lights whose lookup is merged into this program, in uniform order. */
  readonly shadowedLights: readonly ShadowedLightFeature[];
  /** Depth peeling: discard fragments not behind the previous layer's depth. Absent means false. */
  readonly depthPeel?: boolean;
  /**
   * CSG shading during the CSG library's visibility transfer: the fragment is discarded
   * where the product's ID texture does not name its primitive (csgVisibilityGLSL).
   * Absent means false.
   */
  readonly csgVisibility?: boolean;
  /** One draw for many shapes of one mesh and material: model-view and normal matrices per instance. Absent means false. */
  readonly instanced?: boolean;
  /** The mesh's linear RGBA vertex colours multiply the diffuse colour and alpha. Absent means false. */
  readonly vertexColors?: boolean;
  /** A lighting model of another shader in place of Blinn-Phong's. Absent: Blinn-Phong (or `lighting`'s variant). */
  readonly surfaceModel?: SurfaceModel;
  /** Morph targets and skin of the shape drawn. Absent: the mesh is drawn as stored. */
  readonly deform?: DeformFeatures;
  /**
   * Every point and spot light the program shades (merged shadowed ones too) has no
   * range window and decay 2, so the falloff is 1/d² without per-light branches. Absent means false.
   */
  readonly inverseSquareFalloff?: boolean;
  /** The view's projection is orthographic (the viewer looks along −Z everywhere). Absent means false: perspective. */
  readonly orthographic?: boolean;
}

/** The cache key of a feature set. */
export function standardFeatureKey(f: StandardFeatures): string {
  return `standard:d${f.directionalLights}:p${f.pointLights}:s${f.spotLights}:map${+f.diffuseMap}:ds${+f.doubleSided}:${f.output}:fd-${f.fragmentDepth}:${f.opaque ? 'opaque' : 'blend'}:${f.lighting}:${f.normals ? 'normals' : 'flat'}:shadow-${f.shadowMap}${f.shadowMap === 'none' ? '' : f.shadowTapsPerSide}${f.shadowedLights.length ? `:merged-${shadowedLightsKey(f.shadowedLights)}` : ''}${f.reflection === 'none' ? '' : `:reflection-${f.reflection}`}${f.normalMap ? ':normal-map' : ''}${f.lightNormalMaps ? `:light-normals${f.lightNormalMaps}` : ''}${f.clipFromObject ? ':clip-from-object' : ''}${f.csgVisibility ? ':csg-visibility' : ''}${f.depthPeel ? ':peel' : ''}${f.instanced ? ':instanced' : ''}${f.vertexColors ? ':vertex-colors' : ''}${f.surfaceModel ? `:${f.surfaceModel.key}` : ''}${deformKey(f.deform)}${f.inverseSquareFalloff ? ':inverse-square' : ''}${f.orthographic ? ':orthographic' : ''}`;
}

/** Composes the standard Blinn-Phong program for a feature set; one with shadow lookups needs their `shadow` chunks. */
export function composeStandardProgram(f: StandardFeatures, shadow?: ShadowChunks): ComposedProgram {
  if (!shadow && (f.shadowMap !== 'none' || f.shadowedLights.length > 0)) {
    throw new TypeError(
      `composeStandardProgram: features ${standardFeatureKey(f)} look shadows up, but no shadow chunks were given`,
    );
  }
  const defines = {
    NUM_DIRECTIONAL_LIGHTS: f.directionalLights,
    NUM_POINT_LIGHTS: f.pointLights,
    NUM_SPOT_LIGHTS: f.spotLights,
    USE_UV: f.diffuseMap || f.normalMap || (f.surfaceModel?.readsUv ?? false),
    USE_UV1: f.surfaceModel?.readsUv1 ?? false,
    USE_NORMAL_MAP: f.normalMap,
    PER_LIGHT_NORMALS: f.normalMap && f.lightNormalMaps !== undefined,
    USE_NORMAL_MAP_1: f.normalMap && f.lightNormalMaps === 2,
    CLIP_FROM_OBJECT: f.clipFromObject,
    INSTANCED: f.instanced ?? false,
    USE_VERTEX_COLOR: f.vertexColors ?? false,
    USE_DIFFUSE_MAP: f.diffuseMap,
    DOUBLE_SIDED: f.doubleSided,
    OUTPUT_SRGB: f.output === 'srgb',
    FRAGMENT_DEPTH_LINEAR_IN_W: f.fragmentDepth === 'linear-in-w',
    FRAGMENT_DEPTH_LOGARITHMIC: f.fragmentDepth === 'logarithmic',
    OPAQUE: f.opaque,
    TOON_LIGHTING: f.lighting === 'toon',
    GOOCH_LIGHTING: f.lighting === 'gooch',
    HATCHING_LIGHTING: f.lighting === 'hatching',
    NPR_LIGHTING: f.lighting === 'gooch' || f.lighting === 'hatching',
    USE_NORMALS: f.normals,
    SHADOW_MAP_2D: f.shadowMap === '2d',
    SHADOW_MAP_CUBE: f.shadowMap === 'cube',
    SHADOW_MAP_SOFT: f.shadowMap === 'soft',
    SHADOW_TAPS_PER_SIDE: f.shadowMap === 'none' ? false : f.shadowTapsPerSide,
    SHADOWED_LIGHTS: f.shadowedLights.length > 0,
    REFLECTION_CUBE: f.reflection === 'cube',
    REFLECTION_SCREEN: f.reflection === 'screen' || f.reflection === 'screen-srgb',
    REFLECTION_SCREEN_SRGB: f.reflection === 'screen-srgb',
    REFLECTION_SURFACE: f.reflection === 'surface',
    DEPTH_PEEL: f.depthPeel ?? false,
    CSG_VISIBILITY: f.csgVisibility ?? false,
    SURFACE_MODEL: f.surfaceModel !== undefined,
    INVERSE_SQUARE_FALLOFF: f.inverseSquareFalloff ?? false,
    ORTHOGRAPHIC_VIEWER: f.orthographic ?? false,
    ...f.surfaceModel?.defines,
    ...deformDefines(f.deform),
  };
  return composeProgram(
    standardFeatureKey(f),
    {
      defines,
      chunks: [deformChunk(f.deform), { name: 'standard-vertex', source: standardVertexChunk }],
    },
    {
      defines,
      chunks: [
        { name: 'color-space', source: colorSpaceChunk },
        { name: 'fragment-depth', source: fragmentDepthChunk },
        ...(f.depthPeel ? [{ name: 'depth-peel', source: depthPeelChunk }] : []),
        ...(f.csgVisibility ? [{ name: 'csg-visibility', source: csgVisibilityGLSL }] : []),
        { name: 'blinn-phong', source: blinnPhongChunk },
        { name: 'shade-blinn-phong', source: shadeBlinnPhongChunk(f) },
        ...(f.lighting === 'gooch' || f.lighting === 'hatching'
          ? [{ name: 'npr-lighting', source: nprLightingChunk }]
          : []),
        ...(f.shadowMap === 'none' ? [] : [{ name: 'shadow-lookup', source: shadow!.lookup }]),
        ...(f.shadowedLights.length === 0
          ? []
          : [{ name: 'shadowed-lights', source: shadow!.shadowedLights(f.shadowedLights) }]),
        { name: 'standard-fragment', source: standardFragmentChunk },
        ...(f.surfaceModel ? [{ name: f.surfaceModel.key, source: f.surfaceModel.source }] : []),
      ],
    },
  );
}
