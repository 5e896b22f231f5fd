/**
 * The second depth test of depth peeling: a fragment survives only behind
 * the previous layer's depth at its pixel. The classic method uses the shadow test for
 * this; a texelFetch of the previous layer's depth texture does the same without
 * filtering. The fragment's own depth is what the depth buffer stores for it: the
 * depth the fragment stage writes (depth conventions that write it) or gl_FragCoord.z.
 */
export const depthPeelChunk = /* glsl */ `
uniform highp sampler2D uPeelDepth;
// +1 when larger depth is farther (conventional), -1 when reversed.
uniform float uPeelFarther;
// Depth difference below which a fragment counts as the previous layer itself (fixed-point depth only).
uniform float uPeelEpsilon;
void peelDepthTest() {
#if defined(FRAGMENT_DEPTH_LINEAR_IN_W)
  float own = uFragmentDepth.x * gl_FragCoord.w + uFragmentDepth.y;
#elif defined(FRAGMENT_DEPTH_LOGARITHMIC)
  float own = -log2(uFragmentDepth.x * gl_FragCoord.w) * uFragmentDepth.y;
#else
  float own = gl_FragCoord.z;
#endif
  float previous = texelFetch(uPeelDepth, ivec2(gl_FragCoord.xy), 0).r;
  if ((own - previous) * uPeelFarther <= uPeelEpsilon) discard;
}
`;
