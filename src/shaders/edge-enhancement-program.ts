/**
 * The programs of image-based edge enhancement (Saito and Takahashi 1990): one writes
 * each pixel's view normal and depth into a float texture, the other finds the
 * discontinuities in it and draws the line colour there.
 *
 * The geometry texture holds rgb = view normal × (1 + k), a = view depth (0 for the
 * background), where k is the 1-based index of the pixel's EdgeEnhancement attribute
 * (0 for other shapes): the normal's length carries the attribute, so one rgba16f
 * texture holds all the lines pass needs.
 */
import { fragmentDepthChunk } from './chunks/fragment-depth.js';
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { standardVertexChunk } from './chunks/standard-vertex.js';
import { composeProgram, type ComposedProgram } from './composer.js';

/** What selects a geometry program. */
export interface EdgeGeometryFeatures {
  readonly normals: boolean;
  readonly doubleSided: boolean;
  readonly fragmentDepth: 'none' | 'linear-in-w' | 'logarithmic';
}

const geometryFragment = /* glsl */ `
in vec3 vViewPosition;
#ifdef USE_NORMALS
in vec3 vViewNormal;
#endif
uniform float uEdgeIndex;
out vec4 outGeometry;

void main() {
  writeFragmentDepth();
#ifdef USE_NORMALS
  vec3 n = normalize(vViewNormal);
#ifdef DOUBLE_SIDED
  if (!gl_FrontFacing) n = -n;
#endif
#else
  vec3 n = normalize(cross(dFdx(vViewPosition), dFdy(vViewPosition)));
#endif
  outGeometry = vec4(n * (1.0 + uEdgeIndex), -vViewPosition.z);
}
`;

/** The cache key of a geometry program. */
export function edgeGeometryProgramKey(f: EdgeGeometryFeatures): string {
  return `edge-geometry:${f.normals ? 'normals' : 'flat'}:ds${+f.doubleSided}:fd-${f.fragmentDepth}`;
}

/** Composes the program that writes normals and depth (the standard vertex stage, so depth matches the main pass). */
export function composeEdgeGeometryProgram(f: EdgeGeometryFeatures): ComposedProgram {
  const defines = {
    USE_NORMALS: f.normals,
    DOUBLE_SIDED: f.doubleSided,
    FRAGMENT_DEPTH_LINEAR_IN_W: f.fragmentDepth === 'linear-in-w',
    FRAGMENT_DEPTH_LOGARITHMIC: f.fragmentDepth === 'logarithmic',
  };
  return composeProgram(
    edgeGeometryProgramKey(f),
    { defines, chunks: [{ name: 'standard-vertex', source: standardVertexChunk }] },
    { defines, chunks: [{ name: 'fragment-depth', source: fragmentDepthChunk }, { name: 'edge-geometry-fragment', source: geometryFragment }] },
  );
}

const linesFragment = /* glsl */ `
uniform highp sampler2D uGeometry;
// This attribute's index k; its line colour, encoded for the target; width in pixels.
uniform float uEdgeIndex;
uniform vec3 uColor;
uniform int uWidth;
uniform float uDepthThreshold;
uniform float uCosNormalThreshold;
// View position from screen position and depth d, from the projection's entries:
// x = d (ndc.x + P[2][0]) / P[0][0] in perspective, x = (ndc.x - P[3][0]) / P[0][0] orthographic.
uniform bool uOrthographic;
uniform vec2 uProjectionScale;
uniform vec2 uProjectionOffset;
out vec4 fragColor;

struct Texel {
  vec3 n;
  vec3 p;
  float index;
};

Texel fetchTexel(ivec2 c, ivec2 size) {
  c = clamp(c, ivec2(0), size - 1);
  vec4 g = texelFetch(uGeometry, c, 0);
  Texel t;
  float len = length(g.rgb);
  t.index = g.a > 0.0 ? floor(len + 0.5) - 1.0 : -1.0;
  t.n = len > 0.0 ? g.rgb / len : vec3(0.0);
  vec2 ndc = (vec2(c) + 0.5) / vec2(size) * 2.0 - 1.0;
  vec2 xy = uOrthographic ? (ndc - uProjectionOffset) / uProjectionScale : g.a * (ndc + uProjectionOffset) / uProjectionScale;
  t.p = vec3(xy, -g.a);
  return t;
}

// A discontinuity between two pixels next to one of this attribute's shapes: shape
// against background, a crease (normals apart), or a depth jump: one pixel lies off
// the other's tangent plane by more than the threshold times the depth. Planes give
// exactly zero there at any slope, which a plain depth difference would not.
bool discontinuous(Texel a, Texel b) {
  if (a.index != uEdgeIndex && b.index != uEdgeIndex) return false;
  if (a.index < 0.0 || b.index < 0.0) return true;
  if (dot(a.n, b.n) < uCosNormalThreshold) return true;
  float off = max(abs(dot(a.n, b.p - a.p)), abs(dot(b.n, a.p - b.p)));
  return off > uDepthThreshold * min(-a.p.z, -b.p.z);
}

void main() {
  ivec2 size = textureSize(uGeometry, 0);
  ivec2 c = ivec2(gl_FragCoord.xy);
  Texel centre = fetchTexel(c, size);
  // Pairs with offsets in [-floor(w/2), ceil(w/2)]^2 mark a band w pixels wide across each edge.
  int lo = -(uWidth / 2);
  int hi = (uWidth + 1) / 2;
  for (int y = lo; y <= hi; y++) {
    for (int x = lo; x <= hi; x++) {
      if (x == 0 && y == 0) continue;
      if (discontinuous(centre, fetchTexel(c + ivec2(x, y), size))) {
        fragColor = vec4(uColor, 1.0);
        return;
      }
    }
  }
  discard;
}
`;

/** The cache key of the lines program. */
export const edgeLinesProgramKey = 'edge-lines';

/** Composes the full-screen program that draws the lines. */
export function composeEdgeLinesProgram(): ComposedProgram {
  return composeProgram(
    edgeLinesProgramKey,
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    { chunks: [{ name: 'edge-lines-fragment', source: linesFragment }] },
  );
}
