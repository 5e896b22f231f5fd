/**
 * The programs of image-based edge enhancement (Saito and Takahashi 1990): the first
 * writes each pixel's view normal and depth into a float texture, the second marks
 * the discontinuities in it, the third widens the marks into lines of their colour.
 *
 * The geometry texture holds rgb = view normal × (1 + k), a = view depth (0 for the
 * background), where k is the 1-based edge style of the pixel's EdgeEnhancement
 * (0 for other shapes): the normal's length carries the style, so one rgba16f texture
 * holds all the detection needs. The marks texture (rgba8) holds k / 255 in red.
 */
import { fragmentDepthChunk } from './chunks/fragment-depth.js';
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { standardVertexChunk } from './chunks/standard-vertex.js';
import { composeProgram, type ComposedProgram } from './composer.js';
import { type DeformFeatures, deformChunk, deformDefines, deformKey } from './chunks/deform-vertex.js';

/** What selects a geometry program. */
export interface EdgeGeometryFeatures {
  readonly normals: boolean;
  readonly doubleSided: boolean;
  readonly fragmentDepth: 'none' | 'linear-in-w' | 'logarithmic';
  /** Morph targets and skin of the shape drawn. Absent: the mesh is drawn as stored. */
  readonly deform?: DeformFeatures;
  /**
   * A CSG primitive: the clip position is `uClipFromObject · position`, the expression the
   * CSG library rasterises, so depth EQUAL finds the solid's depth.
   */
  readonly clipFromObject?: boolean;
}

const geometryFragment = /* glsl */ `
in vec3 vViewPosition;
#ifdef USE_NORMALS
in vec3 vViewNormal;
#endif
uniform float uEdgeStyle;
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
  outGeometry = vec4(n * (1.0 + uEdgeStyle), -vViewPosition.z);
}
`;

/** The cache key of a geometry program. */
export function edgeGeometryProgramKey(f: EdgeGeometryFeatures): string {
  return `edge-geometry:${f.normals ? 'normals' : 'flat'}:ds${+f.doubleSided}:fd-${f.fragmentDepth}${f.clipFromObject ? ':csg' : ''}${deformKey(f.deform)}`;
}

/** Composes the program that writes normals and depth (the standard vertex stage, so depth matches the main pass). */
export function composeEdgeGeometryProgram(f: EdgeGeometryFeatures): ComposedProgram {
  const defines = {
    USE_NORMALS: f.normals,
    DOUBLE_SIDED: f.doubleSided,
    FRAGMENT_DEPTH_LINEAR_IN_W: f.fragmentDepth === 'linear-in-w',
    FRAGMENT_DEPTH_LOGARITHMIC: f.fragmentDepth === 'logarithmic',
    CLIP_FROM_OBJECT: f.clipFromObject === true,
    ...deformDefines(f.deform),
  };
  return composeProgram(
    edgeGeometryProgramKey(f),
    { defines, chunks: [deformChunk(f.deform), { name: 'standard-vertex', source: standardVertexChunk }] },
    {
      defines,
      chunks: [
        { name: 'fragment-depth', source: fragmentDepthChunk },
        { name: 'edge-geometry-fragment', source: geometryFragment },
      ],
    },
  );
}

const detectFragment = /* glsl */ `
uniform highp sampler2D uGeometry;
// Per edge style k (1-based, index k - 1): the depth threshold and the cosine of the crease angle.
uniform float uDepthThreshold[NUM_STYLES];
uniform float uCosNormalThreshold[NUM_STYLES];
// View position from screen position and depth d, from the projection's entries:
// x = d (ndc.x + P[2][0]) / P[0][0] in perspective, x = (ndc.x - P[3][0]) / P[0][0] orthographic.
uniform bool uOrthographic;
uniform vec2 uProjectionScale;
uniform vec2 uProjectionOffset;
// 1, or -1 in a reflected view, whose image is the reflected camera's flipped left to
// right: the neighbour compared is then the left one, as that camera would compare it.
uniform int uStepX;
out vec4 outEdge;

struct Texel {
  vec3 n;
  vec3 p;
  // -1 background, 0 a shape without edge enhancement, k its style.
  int style;
};

Texel fetchTexel(ivec2 c, ivec2 size) {
  c = min(c, size - 1);
  vec4 g = texelFetch(uGeometry, c, 0);
  Texel t;
  float len = length(g.rgb);
  t.style = g.a > 0.0 ? int(len + 0.5) - 1 : -1;
  t.n = len > 0.0 ? g.rgb / len : vec3(0.0);
  vec2 ndc = (vec2(c) + 0.5) / vec2(size) * 2.0 - 1.0;
  vec2 xy = uOrthographic ? (ndc - uProjectionOffset) / uProjectionScale : g.a * (ndc + uProjectionOffset) / uProjectionScale;
  t.p = vec3(xy, -g.a);
  return t;
}

// The style of a discontinuity between two pixels, 0 for none. It needs an enhanced
// shape on one side (the centre's style first) and there: shape against background,
// a crease (normals apart), or a depth jump: one pixel lies off the other's tangent
// plane by more than the threshold times the depth. Planes give exactly zero there at
// any slope, which a plain depth difference would not.
int discontinuity(Texel a, Texel b) {
  int style = a.style > 0 ? a.style : b.style;
  if (style <= 0) return 0;
  if (a.style < 0 || b.style < 0) return style;
  if (dot(a.n, b.n) < uCosNormalThreshold[style - 1]) return style;
  float off = max(abs(dot(a.n, b.p - a.p)), abs(dot(b.n, a.p - b.p)));
  return off > uDepthThreshold[style - 1] * min(-a.p.z, -b.p.z) ? style : 0;
}

// Marks pixel c when it differs from its right or upper neighbour: the edge lies
// between them, and the lines pass widens it.
void main() {
  ivec2 size = textureSize(uGeometry, 0);
  ivec2 c = ivec2(gl_FragCoord.xy);
  Texel centre = fetchTexel(c, size);
  // At the border the clamped neighbour is the pixel itself: no discontinuity.
  int right = discontinuity(centre, fetchTexel(c + ivec2(uStepX, 0), size));
  int up = discontinuity(centre, fetchTexel(c + ivec2(0, 1), size));
  int style = right > 0 ? right : up;
  outEdge = vec4(float(style) / 255.0, 0.0, 0.0, 1.0);
}
`;

/** The cache key of the detection program for `styles` edge styles. */
export function edgeDetectProgramKey(styles: number): string {
  return `edge-detect:${styles}`;
}

/** Composes the full-screen program that marks discontinuities in the geometry texture with their style. */
export function composeEdgeDetectProgram(styles: number): ComposedProgram {
  return composeProgram(
    edgeDetectProgramKey(styles),
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    { defines: { NUM_STYLES: styles }, chunks: [{ name: 'edge-detect-fragment', source: detectFragment }] },
  );
}

const linesFragment = /* glsl */ `
uniform highp sampler2D uEdges;
// Per style: line colour (encoded for the target) and width in pixels. MAX_WIDTH, the
// widest, is a constant so that the compiler unrolls the window.
uniform vec3 uColor[NUM_STYLES];
uniform int uWidth[NUM_STYLES];
// 1, or -1 in a reflected view: the window is flipped left to right with the marks.
uniform int uStepX;
out vec4 fragColor;

// An edge marked at pixel e lies between e and e + 1; a line w pixels wide covers
// e - floor((w - 1) / 2) ... e + floor(w / 2), so a pixel looks at marks within that
// window behind and ahead of it. No early exit: branching out of the unrolled window
// costs more than finishing it.
void main() {
  ivec2 last = textureSize(uEdges, 0) - 1;
  ivec2 c = ivec2(gl_FragCoord.xy);
  int found = 0;
  for (int y = -(MAX_WIDTH / 2); y <= (MAX_WIDTH - 1) / 2; y++) {
    for (int x = -(MAX_WIDTH / 2); x <= (MAX_WIDTH - 1) / 2; x++) {
      int style = int(texelFetch(uEdges, clamp(c + ivec2(x * uStepX, y), ivec2(0), last), 0).r * 255.0 + 0.5);
#if NUM_STYLES == 1
      int w = uWidth[0];
#else
      int w = style > 0 ? uWidth[style - 1] : 0;
#endif
      bool inside = -x <= w / 2 && -y <= w / 2 && x <= (w - 1) / 2 && y <= (w - 1) / 2;
      if (found == 0 && style > 0 && inside) found = style;
    }
  }
  if (found == 0) discard;
  fragColor = vec4(uColor[found - 1], 1.0);
}
`;

/** The cache key of the lines program for `styles` edge styles, the widest `maxWidth` pixels. */
export function edgeLinesProgramKey(styles: number, maxWidth: number): string {
  return `edge-lines:${styles}:w${maxWidth}`;
}

/** Composes the full-screen program that draws the lines: the marks, widened by their style's width. */
export function composeEdgeLinesProgram(styles: number, maxWidth: number): ComposedProgram {
  return composeProgram(
    edgeLinesProgramKey(styles, maxWidth),
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    {
      defines: { NUM_STYLES: styles, MAX_WIDTH: maxWidth },
      chunks: [{ name: 'edge-lines-fragment', source: linesFragment }],
    },
  );
}
