/**
 * Per-fragment Blinn-Phong in linear light, in view space: the eye is at the origin,
 * so positions and light positions stay small wherever the scene is (DESIGN §5). Light colours arrive premultiplied by
 * intensity and converted from sRGB on the CPU. Point and spot lights fall off with
 * the inverse square of distance, windowed to zero at `range` when range > 0 (the
 * convention of glTF's KHR_lights_punctual).
 */
export const blinnPhongChunk = /* glsl */ `
// An orthographic viewer looks along -Z everywhere; a perspective one from the origin.
uniform bool uOrthographic;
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
uniform float uPointRange[NUM_POINT_LIGHTS];
#endif
#if NUM_SPOT_LIGHTS > 0
uniform vec3 uSpotPosition[NUM_SPOT_LIGHTS];
uniform vec3 uSpotDirection[NUM_SPOT_LIGHTS];
uniform vec3 uSpotColor[NUM_SPOT_LIGHTS];
uniform float uSpotRange[NUM_SPOT_LIGHTS];
uniform vec2 uSpotCone[NUM_SPOT_LIGHTS];
#endif

float rangeWindow(float d, float range) {
  if (range <= 0.0) return 1.0;
  float r = d / range;
  float w = clamp(1.0 - r * r * r * r, 0.0, 1.0);
  return w * w;
}

#ifdef TOON_LIGHTING
uniform float uToonBands;
#endif

vec3 blinnPhongTerm(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 diffuse) {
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
}

vec3 shadeBlinnPhong(vec3 p, vec3 n, vec3 diffuse) {
  vec3 v = uOrthographic ? vec3(0.0, 0.0, 1.0) : normalize(-p);
  vec3 color = uEmissive + uAmbient * diffuse;
#if NUM_DIRECTIONAL_LIGHTS > 0
  for (int i = 0; i < NUM_DIRECTIONAL_LIGHTS; i++) {
    color += blinnPhongTerm(n, v, -uDirectionalDirection[i], uDirectionalColor[i], diffuse);
  }
#endif
#if NUM_POINT_LIGHTS > 0
  for (int i = 0; i < NUM_POINT_LIGHTS; i++) {
    vec3 d = uPointPosition[i] - p;
    float dist = length(d);
    float atten = rangeWindow(dist, uPointRange[i]) / max(dist * dist, 1e-8);
    color += blinnPhongTerm(n, v, d / dist, uPointColor[i] * atten, diffuse);
  }
#endif
#if NUM_SPOT_LIGHTS > 0
  for (int i = 0; i < NUM_SPOT_LIGHTS; i++) {
    vec3 d = uSpotPosition[i] - p;
    float dist = length(d);
    vec3 l = d / dist;
    float cone = smoothstep(uSpotCone[i].x, uSpotCone[i].y, dot(-l, uSpotDirection[i]));
    float atten = cone * rangeWindow(dist, uSpotRange[i]) / max(dist * dist, 1e-8);
    color += blinnPhongTerm(n, v, l, uSpotColor[i] * atten, diffuse);
  }
#endif
  return color;
}
`;
