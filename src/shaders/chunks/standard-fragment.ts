/** The standard surface: material (times diffuse map) lit by Blinn-Phong in view space, encoded for the target. */
export const standardFragmentChunk = /* glsl */ `
in vec3 vViewPosition;
#ifdef USE_NORMALS
in vec3 vViewNormal;
#endif
#ifdef USE_UV
in vec2 vUv;
#endif
#ifdef USE_DIFFUSE_MAP
uniform sampler2D uDiffuseMap;
#endif
#if defined(REFLECTION_CUBE) || defined(REFLECTION_SCREEN) || defined(REFLECTION_SURFACE)
uniform float uReflectionBrightness;
#endif
#ifdef REFLECTION_CUBE
// The reflector's cube (linear colour) and view-space directions -> the cube's world axes.
uniform samplerCube uEnvironmentMap;
uniform mat3 uViewToWorld;
#endif
#ifdef REFLECTION_SCREEN
// The mirror's reflected view, rendered from this camera: aligned with the screen.
uniform sampler2D uMirrorTexture;
uniform vec2 uViewportSize;
#endif
out vec4 fragColor;

void main() {
  writeFragmentDepth();
#ifdef USE_NORMALS
  vec3 n = normalize(vViewNormal);
#ifdef DOUBLE_SIDED
  if (!gl_FrontFacing) n = -n;
#endif
#else
  // A mesh without normals is lit flat: the face normal from the screen-space
  // derivatives of the position, which always faces the viewer.
  vec3 n = normalize(cross(dFdx(vViewPosition), dFdy(vViewPosition)));
#endif
  vec3 diffuse = uDiffuse;
  float alpha = uAlpha;
#ifdef USE_DIFFUSE_MAP
  vec4 texel = texture(uDiffuseMap, vUv);
  diffuse *= texel.rgb;
  alpha *= texel.a;
#endif
#ifdef NPR_LIGHTING
  vec3 color = shadeNpr(vViewPosition, n, diffuse);
#else
  vec3 color = shadeBlinnPhong(vViewPosition, n, diffuse);
#endif
#if defined(SHADOW_MAP_2D) || defined(SHADOW_MAP_CUBE) || defined(SHADOW_MAP_SOFT)
  // Single-light passes only: all of the colour is the one light's.
  color *= shadowVisibility(vViewPosition, n);
#endif
#if defined(REFLECTION_CUBE)
  vec3 toEye = uOrthographic ? vec3(0.0, 0.0, 1.0) : normalize(-vViewPosition);
  vec3 reflected = uViewToWorld * reflect(-toEye, n);
  color = mix(color, texture(uEnvironmentMap, reflected).rgb, uReflectionBrightness);
#elif defined(REFLECTION_SCREEN)
  color = mix(color, texture(uMirrorTexture, gl_FragCoord.xy / uViewportSize).rgb, uReflectionBrightness);
#elif defined(REFLECTION_SURFACE)
  color *= 1.0 - uReflectionBrightness;
#endif
#ifdef OPAQUE
  alpha = 1.0;
#endif
// Colour leaves premultiplied by alpha, so blending over a transparent background and
// the canvas's compositing both come out right.
#ifdef OUTPUT_SRGB
  fragColor = vec4(linearToSrgb(color) * alpha, alpha);
#else
  fragColor = vec4(color * alpha, alpha);
#endif
}
`;
