/**
 * Depth written by the fragment stage, for depth conventions that cannot get their
 * precision from the rasteriser (see src/techniques/core/depth-convention.ts). The value is
 * a function of gl_FragCoord.w = 1/w_clip, which is exact per pixel, so a fragment
 * writes the depth a zero-to-one reversed-Z rasteriser would have produced.
 */
export const fragmentDepthChunk = /* glsl */ `
#if defined(FRAGMENT_DEPTH_LINEAR_IN_W) || defined(FRAGMENT_DEPTH_LOGARITHMIC)
uniform vec2 uFragmentDepth;
#endif
// invW is 1 / w_clip of the fragment's point: gl_FragCoord.w for ordinary geometry.
void writeFragmentDepthAt(float invW) {
#if defined(FRAGMENT_DEPTH_LINEAR_IN_W)
  gl_FragDepth = uFragmentDepth.x * invW + uFragmentDepth.y;
#elif defined(FRAGMENT_DEPTH_LOGARITHMIC)
  gl_FragDepth = -log2(uFragmentDepth.x * invW) * uFragmentDepth.y;
#endif
}
void writeFragmentDepth() {
  writeFragmentDepthAt(gl_FragCoord.w);
}
`;
