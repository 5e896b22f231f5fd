/**
 * TextureEdges on CSG solids. A solid's visible edges are of two kinds: its
 * primitives' own mesh edges where they lie on the solid's visible surface, and the
 * curves where one primitive's surface cuts another's, which belong to no mesh. Both
 * are found in the solid's image, evaluated alone: `id` draws each primitive's number
 * into it (depth EQUAL on the solid's depth), the texture-edges program with
 * `SOLID_SURFACE` keeps an edge's stroke where the solid's depth near the edge is the
 * edge's own, and `curves` strokes the id image's boundaries where the two surfaces,
 * each extended linearly from its own side, cross between the two texels.
 */
import { colorSpaceChunk } from './chunks/color-space.js';
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const idVertex = /* glsl */ `
layout(location = 0) in vec3 aPosition;
uniform mat4 uClipFromObject;

void main() {
  gl_Position = uClipFromObject * vec4(aPosition, 1.0);
}
`;

const idFragment = /* glsl */ `
uniform float uId;
out vec4 fragColor;

void main() {
  // 1-based, 16 bits over red and green: 0 is "no solid here".
  fragColor = vec4(mod(uId, 256.0) / 255.0, floor(uId / 256.0) / 255.0, 0.0, 1.0);
}
`;

/**
 * The solid's image: id and window depth per texel. Window depth is affine in screen
 * space over a plane, so a face's depth extends exactly across a texel step.
 */
export const solidImageChunk = /* glsl */ `
uniform highp sampler2D uSolidIds;
uniform highp sampler2D uSolidDepth;

int solidId(ivec2 texel) {
  ivec2 size = textureSize(uSolidIds, 0);
  if (any(lessThan(texel, ivec2(0))) || any(greaterThanEqual(texel, size))) return 0;
  vec4 c = texelFetch(uSolidIds, texel, 0);
  return int(round(c.r * 255.0)) + 256 * int(round(c.g * 255.0));
}

float solidDepth(ivec2 texel) {
  return texelFetch(uSolidDepth, texel, 0).r;
}
`;

const curvesFragment = /* glsl */ `
uniform vec3 uColor;
uniform float uHalfWidth;
// Window-depth slack of the crossing test (the depth image's quantisation).
uniform float uEpsilon;
out vec4 fragColor;

// Whether the surfaces seen at texel p and at its neighbour q = p + d belong to different
// primitives and cross between them: each extended from its own side by its own step.
bool crossing(ivec2 p, ivec2 d) {
  ivec2 q = p + d;
  int a = solidId(p), b = solidId(q);
  if (a == 0 || b == 0 || a == b) return false;
  float za = solidDepth(p), zb = solidDepth(q);
  float sa = solidId(p - d) == a ? za - solidDepth(p - d) : 0.0;
  float sb = solidId(q + d) == b ? solidDepth(q + d) - zb : 0.0;
  float f0 = za - (zb - sb);
  float f1 = za + sa - zb;
  return min(f0, f1) <= uEpsilon && max(f0, f1) >= -uEpsilon;
}

void main() {
  ivec2 here = ivec2(gl_FragCoord.xy);
  int r = int(ceil(uHalfWidth + 0.5));
  float best = 1e9;
  float depth = 1.0;
  for (int dy = -r - 1; dy <= r; dy++) {
    for (int dx = -r - 1; dx <= r; dx++) {
      ivec2 p = here + ivec2(dx, dy);
      // A boundary sits half-way between the two texel centres.
      for (int k = 0; k < 2; k++) {
        ivec2 d = k == 0 ? ivec2(1, 0) : ivec2(0, 1);
        float dist = length(vec2(p) + 0.5 * vec2(d) - vec2(here));
        if (dist >= best || !crossing(p, d)) continue;
        best = dist;
        depth = min(solidDepth(p), solidDepth(p + d));
      }
    }
  }
  float alpha = clamp(uHalfWidth - best + 0.5, 0.0, 1.0);
  if (alpha <= 0.002) discard;
  // Tested against the frame at the solid's depth here (or the curve's, beside the solid), pulled a little towards the eye.
  if (solidId(here) != 0) depth = solidDepth(here);
  gl_FragDepth = max(depth - 8.0 * uEpsilon, 0.0);
#ifdef OUTPUT_SRGB
  fragColor = vec4(linearToSrgb(uColor) * alpha, alpha);
#else
  fragColor = vec4(uColor * alpha, alpha);
#endif
}
`;

/** The cache key of the solid-id program. */
export const solidIdProgramKey = 'solid-edges:id';

/** Composes the program that draws a primitive's number with depth EQUAL on the solid's depth. */
export function composeSolidIdProgram(): ComposedProgram {
  return composeProgram(
    solidIdProgramKey,
    { chunks: [{ name: 'solid-id-vertex', source: idVertex }] },
    { chunks: [{ name: 'solid-id-fragment', source: idFragment }] },
  );
}

/** The cache key of the intersection-curve program for an output encoding. */
export function solidCurvesProgramKey(output: 'srgb' | 'linear'): string {
  return `solid-edges:curves:${output}`;
}

/** Composes the full-screen program that strokes the curves where a solid's primitives cut each other. */
export function composeSolidCurvesProgram(output: 'srgb' | 'linear'): ComposedProgram {
  return composeProgram(
    solidCurvesProgramKey(output),
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    {
      defines: { OUTPUT_SRGB: output === 'srgb' },
      chunks: [
        { name: 'color-space', source: colorSpaceChunk },
        { name: 'solid-image', source: solidImageChunk },
        { name: 'solid-curves-fragment', source: curvesFragment },
      ],
    },
  );
}
