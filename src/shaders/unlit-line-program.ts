import { colorSpaceChunk } from './chunks/color-space.js';
import { type DeformFeatures, deformChunk, deformDefines, deformKey } from './chunks/deform-vertex.js';
import { depthPeelChunk } from './chunks/depth-peel.js';
import { fragmentDepthChunk } from './chunks/fragment-depth.js';
import { composeProgram, type ComposedProgram } from './composer.js';

/**
 * The features of the unlit program of line and point meshes: a line or a point has no
 * normal to light by, so it shows its base colour (material diffuse × texture × vertex
 * colour), as three.js's LineBasicMaterial and PointsMaterial do.
 */
export interface UnlitLineFeatures {
  /** Points write gl_PointSize; lines are 1 px wide, the width every WebGL2 implementation draws. */
  readonly points: boolean;
  readonly diffuseMap: boolean;
  /**
   * Points whose mesh has no uvs: the texture spans each point's square, read at
   * (x, 1 − y) of gl_PointCoord, the image upright, as three.js's PointsMaterial reads it,
   * through `uSpriteUvTransform` (the texture transform of the mesh's points).
   */
  readonly spriteUvs: boolean;
  readonly vertexColors: boolean;
  /** `srgb` when writing an 8-bit display target, `linear` for float targets. */
  readonly output: 'srgb' | 'linear';
  /** What the fragment stage writes to gl_FragDepth (the depth convention's choice). */
  readonly fragmentDepth: 'none' | 'linear-in-w' | 'logarithmic';
  /** Opaque passes write alpha 1. */
  readonly opaque: boolean;
  /** Fragments whose alpha is below `uAlphaCutoff` are discarded (glTF MASK, three.js's `alphaTest`). */
  readonly alphaCutoff: boolean;
  /** Depth peeling: discard fragments not behind the previous layer's depth. */
  readonly depthPeel: boolean;
  /** Morph targets and skin of the shape drawn; absent: the mesh as stored. */
  readonly deform?: DeformFeatures;
}

/** The cache key of a feature set. */
export function unlitLineFeatureKey(f: UnlitLineFeatures): string {
  return `unlit-line:${f.points ? 'points' : 'lines'}:map${+f.diffuseMap}${f.spriteUvs ? '-sprite' : ''}:vc${+f.vertexColors}:${f.output}:fd-${f.fragmentDepth}:${f.opaque ? 'opaque' : 'blend'}${f.alphaCutoff ? ':cutoff' : ''}${f.depthPeel ? ':peel' : ''}${deformKey(f.deform)}`;
}

const vertexChunk = /* glsl */ `
layout(location = 0) in vec3 position;
#if defined(USE_DIFFUSE_MAP) && !defined(SPRITE_UVS)
// With a second uv set the stream has 4 components; the first two are the uvs.
layout(location = 2) in vec2 uv;
out vec2 vUv;
#endif
#ifdef USE_VERTEX_COLOR
layout(location = 15) in vec4 vertexColor;
out vec4 vVertexColor;
#endif
uniform mat4 uModelView;
uniform mat4 uProjection;
#ifdef POINTS
uniform float uPointSize;
#endif
invariant gl_Position;

void main() {
  beginDeform();
  gl_Position = uProjection * (uModelView * vec4(deformPosition(position), 1.0));
#if defined(USE_DIFFUSE_MAP) && !defined(SPRITE_UVS)
  vUv = uv;
#endif
#ifdef USE_VERTEX_COLOR
  vVertexColor = vertexColor;
#endif
#ifdef POINTS
  gl_PointSize = uPointSize;
#endif
}
`;

const fragmentChunk = /* glsl */ `
uniform vec3 uDiffuse;
uniform float uAlpha;
#ifdef ALPHA_CUTOFF
uniform float uAlphaCutoff;
#endif
#ifdef USE_DIFFUSE_MAP
uniform sampler2D uDiffuseMap;
#ifdef SPRITE_UVS
// Affine, from the sprite's (x, 1 − y) to uv: columns x, y and offset.
uniform mat3 uSpriteUvTransform;
#else
in vec2 vUv;
#endif
#endif
#ifdef USE_VERTEX_COLOR
in vec4 vVertexColor;
#endif
out vec4 fragColor;

void main() {
#ifdef DEPTH_PEEL
  peelDepthTest();
#endif
  writeFragmentDepth();
  vec3 color = uDiffuse;
  float alpha = uAlpha;
#ifdef USE_DIFFUSE_MAP
#ifdef SPRITE_UVS
  // gl_PointCoord runs down the square; uv v runs up the image.
  vec2 vUv = (uSpriteUvTransform * vec3(gl_PointCoord.x, 1.0 - gl_PointCoord.y, 1.0)).xy;
#endif
  vec4 texel = texture(uDiffuseMap, vUv);
  color *= texel.rgb;
  alpha *= texel.a;
#endif
#ifdef USE_VERTEX_COLOR
  color *= vVertexColor.rgb;
  alpha *= vVertexColor.a;
#endif
#ifdef ALPHA_CUTOFF
  // As the surface programs test it: what passes is opaque.
  if (alpha < uAlphaCutoff) discard;
  alpha = 1.0;
#endif
#ifdef OPAQUE
  alpha = 1.0;
#endif
// Premultiplied by alpha, as the standard program writes.
#ifdef OUTPUT_SRGB
  fragColor = vec4(linearToSrgb(color) * alpha, alpha);
#else
  fragColor = vec4(color * alpha, alpha);
#endif
}
`;

/** Composes the unlit program of line and point meshes for a feature set. */
export function composeUnlitLineProgram(f: UnlitLineFeatures): ComposedProgram {
  const defines = {
    POINTS: f.points,
    USE_DIFFUSE_MAP: f.diffuseMap,
    SPRITE_UVS: f.diffuseMap && f.spriteUvs,
    USE_VERTEX_COLOR: f.vertexColors,
    OUTPUT_SRGB: f.output === 'srgb',
    FRAGMENT_DEPTH_LINEAR_IN_W: f.fragmentDepth === 'linear-in-w',
    FRAGMENT_DEPTH_LOGARITHMIC: f.fragmentDepth === 'logarithmic',
    OPAQUE: f.opaque,
    ALPHA_CUTOFF: f.alphaCutoff,
    DEPTH_PEEL: f.depthPeel,
    ...deformDefines(f.deform),
  };
  return composeProgram(
    unlitLineFeatureKey(f),
    { defines, chunks: [deformChunk(f.deform), { name: 'unlit-line-vertex', source: vertexChunk }] },
    {
      defines,
      chunks: [
        { name: 'color-space', source: colorSpaceChunk },
        { name: 'fragment-depth', source: fragmentDepthChunk },
        ...(f.depthPeel ? [{ name: 'depth-peel', source: depthPeelChunk }] : []),
        { name: 'unlit-line-fragment', source: fragmentChunk },
      ],
    },
  );
}
