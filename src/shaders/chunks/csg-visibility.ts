/**
 * GLSL ES 3.00 for a fragment shader that shades during renderCSG's
 * visibility transfer (the `shade` option): declares the `csg*` uniforms and
 * `bool csgHidden()`, true where the fragment is not the product's visible surface.
 * Paste it above `main` and begin `main` with `if (csgHidden()) discard;`, before any
 * other branch: it takes a screen-space derivative, which needs uniform control flow.
 * Every declaration is highp, whatever the shader's default precision: the test compares
 * window depths to 2^-20.
 */
export const csgVisibilityGLSL = `
uniform highp sampler2D csgIds;
uniform highp sampler2D csgLayerDepth;
uniform highp vec2 csgOrigin;
uniform highp vec4 csgMask;
uniform highp vec4 csgMatch;
uniform bool csgTestLayer;
uniform highp vec2 csgDepthRange;
uniform highp float csgDepthTolerance;
bool csgHidden() {
  highp float depthStep = fwidth(gl_FragCoord.z);
  highp ivec2 texel = ivec2(gl_FragCoord.xy - csgOrigin);
  highp vec4 id = texelFetch(csgIds, texel, 0) * 255.0;
  if (any(greaterThan(abs(id - csgMatch) * csgMask, vec4(0.5)))) return true;
  if (!csgTestLayer) return false;
  highp float depth = clamp(gl_FragCoord.z, min(csgDepthRange.x, csgDepthRange.y), max(csgDepthRange.x, csgDepthRange.y));
  return abs(depth - texelFetch(csgLayerDepth, texel, 0).r) > csgDepthTolerance + depthStep;
}
`;
