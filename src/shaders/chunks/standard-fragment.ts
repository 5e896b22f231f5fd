/** The standard surface: material (times diffuse map) lit by Blinn-Phong in view space, encoded for the target. */
export const standardFragmentChunk = /* glsl */ `
in vec3 vViewPosition;
#ifdef USE_NORMALS
in vec3 vViewNormal;
#endif
#ifdef USE_UV
in vec2 vUv;
#endif
#ifdef USE_UV1
in vec2 vUv1;
#endif
#ifdef USE_DIFFUSE_MAP
uniform sampler2D uDiffuseMap;
#endif
#ifdef USE_VERTEX_COLOR
in vec4 vVertexColor;
#endif
#ifdef USE_NORMAL_MAP
// A surface model may place the normal map by the second uv set (PBRShading.uvs1Maps).
#ifdef NORMAL_MAP_UV1
#define NORMAL_MAP_UV vUv1
#else
#define NORMAL_MAP_UV vUv
#endif
in vec4 vViewTangent;
uniform sampler2D uNormalMap;
uniform float uBumpStrength;
#ifdef USE_NORMAL_MAP_1
// A second Bumpmap's map, for the lights it names (PER_LIGHT_NORMALS).
uniform sampler2D uNormalMap1;
uniform float uBumpStrength1;
#endif
// -1 where the model-view matrix mirrors (a reflected view): it flips n x t against the bitangent.
uniform float uBitangentSign;
#endif
#if defined(REFLECTION_CUBE) || defined(REFLECTION_SCREEN) || defined(REFLECTION_SURFACE)
uniform float uReflectionBrightness;
#endif
#if defined(REFLECTION_CUBE) || defined(REFLECTION_SCREEN)
// The mirror's tint, linear.
uniform vec3 uReflectionTint;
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
#ifdef USE_NORMAL_MAP
uniform mat4 uProjection;
#endif
#endif
out vec4 fragColor;

#ifdef USE_NORMAL_MAP
// A normal map's texel m (as stored) in the surface's tangent frame (front side).
vec3 bumpedNormal(vec3 n, vec3 texel, float strength) {
  vec3 t = vViewTangent.xyz - n * dot(n, vViewTangent.xyz);
  t = dot(t, t) > 0.0 ? normalize(t) : vec3(0.0);
  vec3 b = cross(n, t) * (vViewTangent.w * uBitangentSign);
  vec3 m = texel * 2.0 - 1.0;
  m.xy *= strength;
  vec3 bumped = t * m.x + b * m.y + n * m.z;
  return dot(bumped, bumped) > 0.0 ? normalize(bumped) : n;
}
#endif

void main() {
#ifdef CSG_VISIBILITY
  // First: the test takes a derivative, which needs uniform control flow.
  if (csgHidden()) discard;
#endif
#ifdef DEPTH_PEEL
  peelDepthTest();
#endif
  writeFragmentDepth();
#ifdef USE_NORMALS
  vec3 n = normalize(vViewNormal);
#ifdef USE_NORMAL_MAP
  vec3 shadingNormal = bumpedNormal(n, texture(uNormalMap, NORMAL_MAP_UV).xyz, uBumpStrength);
#else
  vec3 shadingNormal = n;
#endif
#ifdef USE_NORMAL_MAP_1
  vec3 secondNormal = bumpedNormal(n, texture(uNormalMap1, vUv).xyz, uBumpStrength1);
#endif
#ifdef DOUBLE_SIDED
  // The back of a bumped surface has the same bumps, seen from the other side.
  if (!gl_FrontFacing) {
    n = -n;
    shadingNormal = -shadingNormal;
#ifdef USE_NORMAL_MAP_1
    secondNormal = -secondNormal;
#endif
  }
#endif
#ifdef PER_LIGHT_NORMALS
  gLightNormals[0] = n;
  gLightNormals[1] = shadingNormal;
#ifdef USE_NORMAL_MAP_1
  gLightNormals[2] = secondNormal;
#else
  gLightNormals[2] = shadingNormal;
#endif
#endif
#else
  // A mesh without normals is lit flat: the face normal from the screen-space
  // derivatives of the position, which always faces the viewer.
  vec3 n = normalize(cross(dFdx(vViewPosition), dFdy(vViewPosition)));
  vec3 shadingNormal = n;
#endif
  vec3 diffuse = uDiffuse;
  float alpha = uAlpha;
#ifdef USE_DIFFUSE_MAP
  vec4 texel = texture(uDiffuseMap, vUv);
  diffuse *= texel.rgb;
  alpha *= texel.a;
#endif
#ifdef USE_VERTEX_COLOR
  diffuse *= vVertexColor.rgb;
  alpha *= vVertexColor.a;
#endif
#ifdef SURFACE_MODEL
  // The model's own maps (PBR: metallic-roughness, occlusion, emissive; the alpha test).
  prepareSurface(diffuse, alpha);
#endif
#ifdef NPR_LIGHTING
  vec3 color = shadeNpr(vViewPosition, shadingNormal, diffuse);
#else
  vec3 color = shadeBlinnPhong(vViewPosition, shadingNormal, n, diffuse);
#endif
#if defined(SHADOW_MAP_2D) || defined(SHADOW_MAP_CUBE) || defined(SHADOW_MAP_SOFT)
  // Single-light passes only: all of the colour is the one light's.
  color *= shadowVisibility(vViewPosition, n);
#endif
#if defined(REFLECTION_CUBE)
  vec3 toEye = toViewer(vViewPosition);
  vec3 reflected = uViewToWorld * reflect(-toEye, shadingNormal);
  color = mix(color, texture(uEnvironmentMap, reflected).rgb * uReflectionTint, uReflectionBrightness);
#elif defined(REFLECTION_SCREEN)
#ifdef USE_NORMAL_MAP
  // The texture holds what the flat mirror reflects. A bumped ray is followed as far
  // behind the mirror as the eye is in front of it, mirrored back into the texture's
  // view and projected: exact for a flat normal map, an estimate of depth otherwise.
  vec3 toEye = toViewer(vViewPosition);
  vec3 virtualPoint = vViewPosition + reflect(reflect(-toEye, shadingNormal), n) * length(vViewPosition);
  vec4 clip = uProjection * vec4(virtualPoint, 1.0);
  vec2 mirrorUv = clamp(clip.xy / clip.w * 0.5 + 0.5, 0.0, 1.0);
#else
  vec2 mirrorUv = gl_FragCoord.xy / uViewportSize;
#endif
  vec3 reflection = texture(uMirrorTexture, mirrorUv).rgb;
#ifdef REFLECTION_SCREEN_SRGB
  // Copied from an 8-bit sRGB canvas: decoded exactly, as an sRGB target's blending would.
  reflection = mix(reflection / 12.92, pow((reflection + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), reflection));
#endif
  color = mix(color, reflection * uReflectionTint, uReflectionBrightness);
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
