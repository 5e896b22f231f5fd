/**
 * The depth steps of a transparent CSG union's inner layers: full-screen triangles that
 * read one or two depth images and write a depth (as gl_FragDepth, no colour) where a
 * per-pixel rule holds, under the ordinary depth test of the bound target, which then
 * keeps the nearest or the farthest. The modes:
 * 0 `exit`: a = a product's nearest entering surface, b = its nearest leaving one behind
 *   the same depth; writes b where the point there is inside the product (b before a);
 * 1 `copy`: writes a where something was drawn (a < 1);
 * 2 `advance`: writes a, or 1 (nothing left to search) where a is 0;
 * 3 `accept`: writes b where a is 0 (inside no product) and b < 1;
 * 4 `before`: writes a little in front of a (1 where a is 1), by more than the CSG
 *   library's tolerance for "behind" plus the depth step of the surface per pixel, so
 *   that the surface at a is the nearest behind it.
 */
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const fragment = /* glsl */ `
uniform highp sampler2D uA;
uniform highp sampler2D uB;
uniform int uMode;
out vec4 fragColor;

void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  float a = texelFetch(uA, texel, 0).r;
  float b = texelFetch(uB, texel, 0).r;
  float depth;
  if (uMode == 0) {
    if (!(b < a && b < 1.0)) discard;
    depth = b;
  } else if (uMode == 1) {
    if (a >= 1.0) discard;
    depth = a;
  } else if (uMode == 2) {
    depth = a > 0.0 ? a : 1.0;
  } else if (uMode == 3) {
    if (a > 0.0 || b >= 1.0) discard;
    depth = b;
  } else {
    if (a >= 1.0) {
      depth = 1.0;
    } else {
      ivec2 last = textureSize(uA, 0) - 1;
      float slope = 0.0;
      for (int k = 0; k < 4; k++) {
        ivec2 o = k == 0 ? ivec2(1, 0) : k == 1 ? ivec2(-1, 0) : k == 2 ? ivec2(0, 1) : ivec2(0, -1);
        float n = texelFetch(uA, clamp(texel + o, ivec2(0), last), 0).r;
        if (n < 1.0) slope = max(slope, abs(n - a));
      }
      depth = max(0.0, a - (exp2(-21.0) + 2.0 * min(slope, exp2(-10.0))));
    }
  }
  gl_FragDepth = depth;
  fragColor = vec4(0.0);
}
`;

/** The cache key of the union-layer program. */
export const csgUnionLayerProgramKey = 'csg-union-layer';

/** Composes the union-layer program. */
export function composeCSGUnionLayerProgram(): ComposedProgram {
  return composeProgram(
    csgUnionLayerProgramKey,
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    { chunks: [{ name: 'csg-union-layer-fragment', source: fragment }] },
  );
}
