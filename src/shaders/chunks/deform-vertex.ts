/**
 * Deformation in the vertex stage, shared by every program that draws a mesh so that
 * all passes put a deformed vertex at the same place (depth-EQUAL passes need
 * bit-identical positions). Morph targets first, then the skin, as glTF orders them.
 *
 * Morph deltas come from a float texture, not attributes: a mesh may have dozens of
 * targets, and attribute locations (16, of which 11 are taken) would allow two or
 * three. Texel `(target · kinds + kind) · vertexCount + gl_VertexID`, rows of the
 * texture's width; weights are a uniform array, four to a vec4.
 * Joint matrices come from a float texture as well (every skeleton's joints in one
 * texture from `uJointBase` on, 256 joints to a row): WebGL2 contexts may offer as few
 * as 256 vertex uniform vectors, too few for a character's joints beside the programs'
 * own uniforms. A joint matrix is affine, so the texture holds its top three rows, three
 * texels: a vertex of 4 influences fetches 12 texels instead of 16.
 * A program without deformation compiles none of this: it gets `noDeformChunk`,
 * whose macros leave the vertex as stored.
 */

/** What one shape's draw deforms; part of every mesh program's key. */
export interface DeformFeatures {
  /** Number of morph targets (0 = none). */
  readonly morphTargets: number;
  /** Whether the targets carry normal deltas. */
  readonly morphNormals: boolean;
  /** Whether the targets carry tangent deltas. */
  readonly morphTangents: boolean;
  /** Joint influences per vertex: 0 (not skinned), 4 or 8. */
  readonly skinInfluences: 0 | 4 | 8;
}

/** Attribute locations of the skin streams (after the instancing matrices at 4–10). */
export const SkinLocation = { joints0: 11, weights0: 12, joints1: 13, weights1: 14 } as const;

/** The key suffix of a deformation (empty for none), appended to a program's key. */
export function deformKey(f: DeformFeatures | undefined): string {
  if (!f) return '';
  const morph =
    f.morphTargets > 0 ? `:morph${f.morphTargets}${f.morphNormals ? 'n' : ''}${f.morphTangents ? 't' : ''}` : '';
  return `${morph}${f.skinInfluences ? `:skin${f.skinInfluences}` : ''}`;
}

/** The `#define`s of a deformation. */
export function deformDefines(f: DeformFeatures | undefined): Record<string, number | boolean> {
  if (!f) return {};
  const kinds = 1 + +f.morphNormals + +f.morphTangents;
  return {
    MORPH_TARGETS: f.morphTargets > 0 ? f.morphTargets : false,
    MORPH_WEIGHT_VECTORS: f.morphTargets > 0 ? Math.ceil(f.morphTargets / 4) : false,
    MORPH_KINDS: f.morphTargets > 0 ? kinds : false,
    MORPH_NORMALS: f.morphTargets > 0 && f.morphNormals,
    MORPH_TANGENTS: f.morphTargets > 0 && f.morphTangents,
    MORPH_TANGENT_KIND: f.morphTargets > 0 && f.morphTangents ? morphTangentKind(f) : false,
    SKIN_INFLUENCES: f.skinInfluences || false,
  };
}

/** Morph texel kind of tangent deltas: after positions, and after normals when there are those. */
export function morphTangentKind(f: DeformFeatures): number {
  return f.morphNormals ? 2 : 1;
}

/** The GLSL: `beginDeform()` once, then `deformPosition`, `deformNormal`, `deformTangent`. */
export const deformVertexChunk = /* glsl */ `
#ifdef MORPH_TARGETS
uniform highp sampler2D uMorphDeltas;
uniform vec4 uMorphWeights[MORPH_WEIGHT_VECTORS];
uniform int uMorphVertexCount;
vec3 morphed(vec3 base, int kind) {
  int width = textureSize(uMorphDeltas, 0).x;
  for (int k = 0; k < MORPH_TARGETS; k++) {
    float w = uMorphWeights[k / 4][k % 4];
    if (w == 0.0) continue;
    int i = (k * MORPH_KINDS + kind) * uMorphVertexCount + gl_VertexID;
    base += w * texelFetch(uMorphDeltas, ivec2(i % width, i / width), 0).xyz;
  }
  return base;
}
#endif
#ifdef SKIN_INFLUENCES
layout(location = 11) in vec4 aJoints0;
layout(location = 12) in vec4 aWeights0;
#if SKIN_INFLUENCES == 8
layout(location = 13) in vec4 aJoints1;
layout(location = 14) in vec4 aWeights1;
#endif
uniform highp sampler2D uJointMatrices;
// The skeleton's first joint in the texture all skeletons share, 256 joints (768 texels) to a row.
uniform int uJointBase;
// A joint's rows 0-2 as the columns of a mat3x4: vec4(p, 1) * m is the affine transform of p.
mat3x4 jointRows(float joint) {
  int i = uJointBase + int(joint + 0.5);
  ivec2 at = ivec2((i & 255) * 3, i >> 8);
  return mat3x4(texelFetch(uJointMatrices, at, 0), texelFetch(uJointMatrices, at + ivec2(1, 0), 0),
                texelFetch(uJointMatrices, at + ivec2(2, 0), 0));
}
mat3x4 deformSkin;
#endif

void beginDeform() {
#ifdef SKIN_INFLUENCES
  deformSkin = aWeights0.x * jointRows(aJoints0.x) + aWeights0.y * jointRows(aJoints0.y) +
               aWeights0.z * jointRows(aJoints0.z) + aWeights0.w * jointRows(aJoints0.w);
#if SKIN_INFLUENCES == 8
  deformSkin += aWeights1.x * jointRows(aJoints1.x) + aWeights1.y * jointRows(aJoints1.y) +
                aWeights1.z * jointRows(aJoints1.z) + aWeights1.w * jointRows(aJoints1.w);
#endif
#endif
}

vec3 deformPosition(vec3 p) {
#ifdef MORPH_TARGETS
  p = morphed(p, 0);
#endif
#ifdef SKIN_INFLUENCES
  p = vec4(p, 1.0) * deformSkin;
#endif
  return p;
}

vec3 deformNormal(vec3 n) {
#ifdef MORPH_NORMALS
  n = morphed(n, 1);
#endif
#ifdef SKIN_INFLUENCES
  n = n * mat3(deformSkin);
#endif
  return n;
}

vec3 deformTangent(vec3 t) {
#ifdef MORPH_TANGENTS
  t = morphed(t, MORPH_TANGENT_KIND);
#endif
#ifdef SKIN_INFLUENCES
  t = t * mat3(deformSkin);
#endif
  return t;
}
`;

/** The stand-in of `deformVertexChunk` for programs without deformation: macros, no code. */
export const noDeformChunk = /* glsl */ `
#define beginDeform()
#define deformPosition(p) (p)
#define deformNormal(n) (n)
#define deformTangent(t) (t)
`;

/** The chunk a program with `f` (or without deformation) puts before its vertex stage. */
export function deformChunk(f: DeformFeatures | undefined): { name: string; source: string } {
  return f ? { name: 'deform-vertex', source: deformVertexChunk } : { name: 'no-deform', source: noDeformChunk };
}
