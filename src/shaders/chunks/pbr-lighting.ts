/**
 * glTF 2.0's metallic-roughness BRDF (the specification's appendix B) as a lighting
 * model of the standard program: GGX distribution, Smith height-correlated visibility
 * (as Filament and the Khronos sample viewer), Schlick Fresnel, Lambert diffuse, and
 * the normative mix of the dielectric and metal lobes by `metallic`.
 *
 * Units: a light of intensity I gives irradiance π·I at normal incidence, so a matte
 * white surface reflects I, as with Blinn-Phong (whose diffuse term has no 1/π); the
 * outgoing radiance is π·BRDF·cosθ·I. An ambient light of intensity I is a uniform
 * environment of radiance I, lit by the split-sum integral (Karis's analytic fit of
 * the DFG terms) with Fdez-Agüera's multiple-scattering compensation, so that a white
 * surface in a white environment reflects all of it, at any roughness.
 */
export const pbrLightingChunk = /* glsl */ `
const float PBR_PI = 3.141592653589793;
uniform float uMetallic;
uniform float uRoughness;
uniform float uEmissiveStrength;
#ifdef PBR_METALLIC_ROUGHNESS_MAP
uniform sampler2D uMetallicRoughnessMap;
#endif
#ifdef PBR_OCCLUSION_MAP
uniform sampler2D uOcclusionMap;
uniform float uOcclusionStrength;
#endif
#ifdef PBR_EMISSIVE_MAP
uniform sampler2D uEmissiveMap;
#endif
#ifdef PBR_ALPHA_CUTOFF
uniform float uAlphaCutoff;
#endif
#ifdef PBR_UNLIT
// 1 in the full-shading pass, 0 in light passes.
uniform float uUnlitColor;
#endif
#ifdef PBR_ENVIRONMENT
// An environment light, prefiltered (see shaders/environment-prefilter-programs.ts).
uniform samplerCube uEnvironmentSpecular;
uniform samplerCube uEnvironmentIrradiance;
uniform sampler2D uEnvironmentBrdf;
// Its tint times intensity, linear.
uniform vec3 uEnvironmentScale;
uniform mat3 uEnvironmentFromView;
uniform float uEnvironmentMaxLevel;
uniform float uEnvironmentBrdfSize;
#endif

// The fragment's surface, set once by prepareSurface() for every light term.
float pbrMetallic;
// GGX alpha: the perceptual roughness squared.
float pbrAlpha;
float pbrOcclusion;
vec3 pbrEmitted;
// Per light: the specular lobe's Fresnel at normal incidence, and the diffuse lobe's
// colour times the dielectric's 1 - F(0.04) at normal incidence (0.96).
vec3 pbrF0;
vec3 pbrDiffuse;
// Set by surfaceBaseTerm(), which the standard program calls before any light term: what
// no light changes (every light sees the same normal under PBR). n.v, alpha squared, and
// the view's half of the height-correlated visibility, sqrt(n.v^2 (1 - a2) + a2).
float pbrNv;
float pbrA2;
float pbrViewVisibility;

// Each map is placed by the first uv set, or by the second where PBRShading.uvs1Maps says so.
#ifdef PBR_METALLIC_ROUGHNESS_UV1
#define PBR_METALLIC_ROUGHNESS_UV vUv1
#else
#define PBR_METALLIC_ROUGHNESS_UV vUv
#endif
#ifdef PBR_OCCLUSION_UV1
#define PBR_OCCLUSION_UV vUv1
#else
#define PBR_OCCLUSION_UV vUv
#endif
#ifdef PBR_EMISSIVE_UV1
#define PBR_EMISSIVE_UV vUv1
#else
#define PBR_EMISSIVE_UV vUv
#endif
void prepareSurface(vec3 baseColor, inout float alpha) {
#ifdef PBR_ALPHA_CUTOFF
  if (alpha < uAlphaCutoff) discard;
  alpha = 1.0;
#endif
  float metallic = uMetallic;
  float roughness = uRoughness;
#ifdef PBR_METALLIC_ROUGHNESS_MAP
  vec4 packed = texture(uMetallicRoughnessMap, PBR_METALLIC_ROUGHNESS_UV);
  roughness *= packed.g;
  metallic *= packed.b;
#endif
  pbrMetallic = clamp(metallic, 0.0, 1.0);
  pbrF0 = mix(vec3(0.04), baseColor, pbrMetallic);
  pbrDiffuse = baseColor * (0.96 * (1.0 - pbrMetallic));
  // Below 0.045 the GGX peak outgrows float precision (Filament's bound).
  float r = clamp(roughness, 0.045, 1.0);
  pbrAlpha = r * r;
  pbrOcclusion = 1.0;
#ifdef PBR_OCCLUSION_MAP
  pbrOcclusion = 1.0 + uOcclusionStrength * (texture(uOcclusionMap, PBR_OCCLUSION_UV).r - 1.0);
#endif
  pbrEmitted = uEmissive * uEmissiveStrength;
#ifdef PBR_EMISSIVE_MAP
  pbrEmitted *= texture(uEmissiveMap, PBR_EMISSIVE_UV).rgb;
#endif
}

vec3 surfaceLightTerm(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 baseColor) {
#ifdef PBR_UNLIT
  return vec3(0.0);
#endif
  float nl = dot(n, l);
  if (nl <= 0.0) return vec3(0.0);
  // No branch for l = -v (no half vector): h is then 0, and so are n.h and v.h.
  vec3 halfway = l + v;
  vec3 h = halfway * inversesqrt(max(dot(halfway, halfway), 1e-12));
  float nh = max(dot(n, h), 0.0);
  float vh = max(dot(v, h), 0.0);
  float a2 = pbrA2;
  float d = nh * nh * (a2 - 1.0) + 1.0;
  // The GGX distribution times pi (the pi of the outgoing radiance, pi * BRDF * cos * I)
  // times the visibility, as one quotient: a2 / (d^2) * 0.5 / (nl Lv + nv Ll).
  float lightVisibility = sqrt(nl * nl * (1.0 - a2) + a2);
  float specular = (0.5 * a2) / (d * d * (nl * pbrViewVisibility + pbrNv * lightVisibility));
  float fv = 1.0 - vh;
  float fv2 = fv * fv;
  float schlick = fv2 * fv2 * fv;
  // glTF's mix of the metal and dielectric lobes by metallic is one Fresnel of f0 on
  // the specular lobe and the dielectric's 1 - F(0.04) on the diffuse one.
  vec3 fresnel = pbrF0 + (1.0 - pbrF0) * schlick;
  return (pbrDiffuse * (1.0 - schlick) + fresnel * specular) * (nl * radiance);
}

// The split-sum scale and bias of f0 for a uniform environment (Karis, "Physically
// Based Shading on Mobile", 2014).
vec2 environmentBrdf(float nv, float roughness) {
  vec4 r = roughness * vec4(-1.0, -0.0275, -0.572, 0.022) + vec4(1.0, 0.0425, 1.04, -0.04);
  float a004 = min(r.x * r.x, exp2(-9.28 * nv)) * r.x + r.y;
  return vec2(-1.04, 1.04) * a004 + r.zw;
}

vec3 surfaceBaseTerm(vec3 n, vec3 v, vec3 baseColor) {
  pbrNv = max(dot(n, v), 1e-4);
  pbrA2 = pbrAlpha * pbrAlpha;
  pbrViewVisibility = sqrt(pbrNv * pbrNv * (1.0 - pbrA2) + pbrA2);
#ifdef PBR_UNLIT
  return baseColor * uUnlitColor;
#endif
#ifndef PBR_AMBIENT
  // No ambient or environment light reaches the draw: only its own light.
  return pbrEmitted;
#else
  float nv = pbrNv;
  float roughness = sqrt(pbrAlpha);
#ifdef PBR_ENVIRONMENT
  // The table of this BRDF, sampled at texel centres (cos(n, v) across, roughness up).
  vec2 ab = texture(uEnvironmentBrdf, (vec2(nv, roughness) * (uEnvironmentBrdfSize - 1.0) + 0.5) / uEnvironmentBrdfSize).rg;
#else
  vec2 ab = environmentBrdf(nv, roughness);
#endif
  vec3 f0 = pbrF0;
  // Multiple scattering (Fdez-Agüera 2019): the energy single scattering loses returns.
  vec3 singleScattering = f0 * ab.x + ab.y;
  float lost = 1.0 - (ab.x + ab.y);
  vec3 averageFresnel = f0 + (1.0 - f0) / 21.0;
  vec3 multipleScattering = lost * singleScattering * averageFresnel / (1.0 - lost * averageFresnel);
  vec3 specular = singleScattering + multipleScattering;
  vec3 diffuse = baseColor * (1.0 - pbrMetallic) * (1.0 - specular);
  vec3 color = uAmbient * (diffuse + specular);
#ifdef PBR_ENVIRONMENT
  // Split sum: the prefiltered radiance along the reflected ray carries single
  // scattering; multiple scattering and the diffuse lobe take the irradiance.
  vec3 r = uEnvironmentFromView * reflect(-v, n);
  vec3 prefiltered = textureLod(uEnvironmentSpecular, r, roughness * uEnvironmentMaxLevel).rgb;
  vec3 irradiance = texture(uEnvironmentIrradiance, uEnvironmentFromView * n).rgb;
  color += uEnvironmentScale * (singleScattering * prefiltered + (multipleScattering + diffuse) * irradiance);
#endif
  return color * pbrOcclusion + pbrEmitted;
#endif
}
`;
