/** The standard surface: material (times diffuse map) lit by Blinn-Phong in view space, encoded for the target. */
export const standardFragmentChunk = /* glsl */ `
in vec3 vViewPosition;
in vec3 vViewNormal;
#ifdef USE_UV
in vec2 vUv;
#endif
#ifdef USE_DIFFUSE_MAP
uniform sampler2D uDiffuseMap;
#endif
out vec4 fragColor;

void main() {
  writeFragmentDepth();
  vec3 n = normalize(vViewNormal);
#ifdef DOUBLE_SIDED
  if (!gl_FrontFacing) n = -n;
#endif
  vec3 diffuse = uDiffuse;
  float alpha = uAlpha;
#ifdef USE_DIFFUSE_MAP
  vec4 texel = texture(uDiffuseMap, vUv);
  diffuse *= texel.rgb;
  alpha *= texel.a;
#endif
  vec3 color = shadeBlinnPhong(vViewPosition, n, diffuse);
#ifdef OPAQUE
  alpha = 1.0;
#endif
#ifdef OUTPUT_SRGB
  fragColor = vec4(linearToSrgb(color), alpha);
#else
  fragColor = vec4(color, alpha);
#endif
}
`;
