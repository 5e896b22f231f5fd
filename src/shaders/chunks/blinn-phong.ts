/**
 * Per-fragment Blinn-Phong in linear light, in view space: the eye is at the origin,
 * so positions and light positions stay small wherever the scene is. Light colours arrive premultiplied by
 * intensity and converted from sRGB on the CPU. Point and spot lights fall off with
 * 1/d^decay (decay 2, the inverse square, by default; 0 for none), windowed to zero
 * at `range` when range > 0 (the convention of glTF's KHR_lights_punctual).
 */
export const blinnPhongChunk = /* glsl */ `
// The direction to the viewer: an orthographic one looks along -Z everywhere, a
// perspective one from the origin. Compiled in, as a select on a uniform costs per fragment.
vec3 toViewer(vec3 p) {
#ifdef ORTHOGRAPHIC_VIEWER
  return vec3(0.0, 0.0, 1.0);
#else
  return normalize(-p);
#endif
}
uniform vec3 uAmbient;
uniform vec3 uDiffuse;
uniform vec3 uSpecular;
uniform float uShininess;
uniform vec3 uEmissive;
uniform float uAlpha;
#if NUM_DIRECTIONAL_LIGHTS > 0
uniform vec3 uDirectionalDirection[NUM_DIRECTIONAL_LIGHTS];
uniform vec3 uDirectionalColor[NUM_DIRECTIONAL_LIGHTS];
#endif
#if NUM_POINT_LIGHTS > 0
uniform vec3 uPointPosition[NUM_POINT_LIGHTS];
uniform vec3 uPointColor[NUM_POINT_LIGHTS];
// (range, decay) per light.
uniform vec2 uPointFalloff[NUM_POINT_LIGHTS];
#endif
#if NUM_SPOT_LIGHTS > 0
uniform vec3 uSpotPosition[NUM_SPOT_LIGHTS];
uniform vec3 uSpotDirection[NUM_SPOT_LIGHTS];
uniform vec3 uSpotColor[NUM_SPOT_LIGHTS];
uniform vec2 uSpotFalloff[NUM_SPOT_LIGHTS];
uniform vec2 uSpotCone[NUM_SPOT_LIGHTS];
#endif

float rangeWindow(float d, float range) {
  if (range <= 0.0) return 1.0;
  float r = d / range;
  float w = clamp(1.0 - r * r * r * r, 0.0, 1.0);
  return w * w;
}

// falloff = (range, decay). decay 2 is multiplied out so the default matches d² exactly.
float distanceFalloff(float d, vec2 falloff) {
#ifdef INVERSE_SQUARE_FALLOFF
  // Every light of this program has no range and decay 2: the uniform-driven branches
  // below cost per fragment on a software rasteriser, which computes both sides (and pow).
  return 1.0 / max(d * d, 1e-8);
#else
  float decay = falloff.y;
  float power = decay == 2.0 ? d * d : decay == 0.0 ? 1.0 : pow(d, decay);
  return rangeWindow(d, falloff.x) / max(power, 1e-8);
#endif
}

#ifdef TOON_LIGHTING
uniform float uToonBands;
#endif

#ifdef PER_LIGHT_NORMALS
// Bumpmaps naming lights: the normal each light sees, by index 0 (the smooth surface's),
// 1 (the first normal map's) or 2 (the second's), set per light as these uniforms say.
vec3 gLightNormals[3];
#if NUM_DIRECTIONAL_LIGHTS > 0
uniform int uDirectionalNormal[NUM_DIRECTIONAL_LIGHTS];
#endif
#if NUM_POINT_LIGHTS > 0
uniform int uPointNormal[NUM_POINT_LIGHTS];
#endif
#if NUM_SPOT_LIGHTS > 0
uniform int uSpotNormal[NUM_SPOT_LIGHTS];
#endif
#define LIGHT_NORMAL(k, n) gLightNormals[k]
#else
#define LIGHT_NORMAL(k, n) (n)
#endif

#ifdef SURFACE_MODEL
// A lighting model given by a shader outside this program (PBR) replaces the per-light
// term and the ambient and emitted light; its chunk, the program's last, defines these.
void prepareSurface(vec3 diffuse, inout float alpha);
vec3 surfaceLightTerm(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 diffuse);
vec3 surfaceBaseTerm(vec3 n, vec3 v, vec3 diffuse);
#endif

vec3 blinnPhongTerm(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 diffuse) {
#ifdef SURFACE_MODEL
  return surfaceLightTerm(n, v, l, radiance, diffuse);
#else
  float nl = dot(n, l);
  if (nl <= 0.0) return vec3(0.0);
  vec3 h = normalize(l + v);
  float spec = pow(max(dot(n, h), 0.0), uShininess);
#ifdef TOON_LIGHTING
  // Cel shading: the cosine in flat bands, the highlight as a hard-edged spot.
  nl = ceil(nl * uToonBands) / uToonBands;
  spec = step(0.5, spec);
#endif
  return radiance * (diffuse * nl + uSpecular * spec);
#endif
}

vec3 directionalTerm(vec3 n, vec3 v, vec3 direction, vec3 radiance, vec3 diffuse) {
  return blinnPhongTerm(n, v, -direction, radiance, diffuse);
}

vec3 pointTerm(vec3 p, vec3 n, vec3 v, vec3 position, vec3 radiance, vec2 falloff, vec3 diffuse) {
  vec3 d = position - p;
  float dist = length(d);
  float atten = distanceFalloff(dist, falloff);
  return blinnPhongTerm(n, v, d / dist, radiance * atten, diffuse);
}

vec3 spotTerm(vec3 p, vec3 n, vec3 v, vec3 position, vec3 direction, vec3 radiance, vec2 falloff, vec2 cone, vec3 diffuse) {
  vec3 d = position - p;
  float dist = length(d);
  vec3 l = d / dist;
  float atten = smoothstep(cone.x, cone.y, dot(-l, direction)) * distanceFalloff(dist, falloff);
  return blinnPhongTerm(n, v, l, radiance * atten, diffuse);
}

#ifdef SHADOWED_LIGHTS
// Lights whose shadow lookup is merged into this pass (section 6.5), each with its own map; defined after the lookups.
// ng, the geometric normal, offsets the lookups; n (bumped, perhaps) shades.
vec3 shadowedLights(vec3 p, vec3 n, vec3 ng, vec3 v, vec3 diffuse);
#endif
`;

/** How many lights of each kind a program shades; part of its cache key. */
export interface LightCounts {
  readonly directionalLights: number;
  readonly pointLights: number;
  readonly spotLights: number;
}

/**
 * `shadeBlinnPhong`, after the Blinn-Phong chunk: ambient and emitted light, then one
 * call per light with constant indices. A loop over the light arrays, even of one light,
 * made the bench scenes' frames 1.1–1.3× as long on SwiftShader (docs/benchmarks.md);
 * the counts are in the program's key, so the calls are too.
 */
export function shadeBlinnPhongChunk(counts: LightCounts): string {
  const calls = (count: number, call: (i: number) => string) =>
    Array.from({ length: count }, (_, i) => `  color += ${call(i)};`);
  return [
    'vec3 shadeBlinnPhong(vec3 p, vec3 n, vec3 ng, vec3 diffuse) {',
    '  vec3 v = toViewer(p);',
    '#ifdef SURFACE_MODEL',
    '  vec3 color = surfaceBaseTerm(n, v, diffuse);',
    '#else',
    '  vec3 color = uEmissive + uAmbient * diffuse;',
    '#endif',
    ...calls(
      counts.directionalLights,
      (i) =>
        `directionalTerm(LIGHT_NORMAL(uDirectionalNormal[${i}], n), v, uDirectionalDirection[${i}], uDirectionalColor[${i}], diffuse)`,
    ),
    ...calls(
      counts.pointLights,
      (i) =>
        `pointTerm(p, LIGHT_NORMAL(uPointNormal[${i}], n), v, uPointPosition[${i}], uPointColor[${i}], uPointFalloff[${i}], diffuse)`,
    ),
    ...calls(
      counts.spotLights,
      (i) =>
        `spotTerm(p, LIGHT_NORMAL(uSpotNormal[${i}], n), v, uSpotPosition[${i}], uSpotDirection[${i}], uSpotColor[${i}], uSpotFalloff[${i}], uSpotCone[${i}], diffuse)`,
    ),
    '#ifdef SHADOWED_LIGHTS',
    '  color += shadowedLights(p, n, ng, v, diffuse);',
    '#endif',
    '  return color;',
    '}',
  ].join('\n');
}
