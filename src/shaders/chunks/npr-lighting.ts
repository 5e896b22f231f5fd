/**
 * The NPR lighting variants of the standard program: Gooch tone shading and
 * pen-and-ink hatching. Included after the Blinn-Phong chunk, and only when one of
 * them is used; the standard fragment calls `shadeNpr` instead of `shadeBlinnPhong`.
 * Both use the Blinn-Phong chunk's light uniforms, in view space.
 */
export const nprLightingChunk = /* glsl */ `
#ifdef GOOCH_LIGHTING
// Linear warm and cool tones, and the shares of the diffuse colour in them.
uniform vec3 uGoochWarm;
uniform vec3 uGoochCool;
uniform float uGoochAlpha;
uniform float uGoochBeta;

// Gooch et al. 1998: the tone goes from cool (facing away) to warm (facing the light);
// the highlight is the material's Blinn-Phong one, on the lit side only.
vec3 goochTerm(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 diffuse) {
  float nl = dot(n, l);
  vec3 cool = uGoochCool + uGoochAlpha * diffuse;
  vec3 warm = uGoochWarm + uGoochBeta * diffuse;
  vec3 tone = mix(cool, warm, 0.5 * (1.0 + nl));
  float spec = nl > 0.0 ? pow(max(dot(n, normalize(l + v)), 0.0), uShininess) : 0.0;
  return radiance * (tone + uSpecular * spec);
}

vec3 shadeNpr(vec3 p, vec3 n, vec3 diffuse) {
  vec3 v = toViewer(p);
  // No ambient term: the cool tone is what the unlit side shows.
  vec3 color = uEmissive;
#if NUM_DIRECTIONAL_LIGHTS > 0
  for (int i = 0; i < NUM_DIRECTIONAL_LIGHTS; i++) {
    color += goochTerm(n, v, -uDirectionalDirection[i], uDirectionalColor[i], diffuse);
  }
#endif
#if NUM_POINT_LIGHTS > 0
  for (int i = 0; i < NUM_POINT_LIGHTS; i++) {
    vec3 d = uPointPosition[i] - p;
    float dist = length(d);
    float atten = distanceFalloff(dist, uPointFalloff[i]);
    color += goochTerm(n, v, d / dist, uPointColor[i] * atten, diffuse);
  }
#endif
#if NUM_SPOT_LIGHTS > 0
  for (int i = 0; i < NUM_SPOT_LIGHTS; i++) {
    vec3 d = uSpotPosition[i] - p;
    float dist = length(d);
    vec3 l = d / dist;
    float atten = smoothstep(uSpotCone[i].x, uSpotCone[i].y, dot(-l, uSpotDirection[i])) * distanceFalloff(dist, uSpotFalloff[i]);
    color += goochTerm(n, v, l, uSpotColor[i] * atten, diffuse);
  }
#endif
  return color;
}
#endif

#ifdef HATCHING_LIGHTING
// Linear ink and paper colours, stroke spacing in pixels, and the screen position (pixels)
// of the shape's origin, so the strokes move with the shape on the screen. uHatchAxes is
// (-1, 1) in a reflected view (a stencil or texture mirror's pass): that image is the
// reflected camera's, flipped left to right, so the strokes are laid out flipped too.
uniform vec3 uHatchInk;
uniform vec3 uHatchPaper;
uniform float uHatchSpacing;
uniform vec2 uHatchOrigin;
uniform vec2 uHatchAxes;

// Ink coverage of one family of parallel strokes, antialiased over a pixel; strokes
// thinner than a pixel fade instead of vanishing abruptly.
float hatchStrokes(vec2 q, vec2 direction, float width) {
  float d = abs(fract(dot(q, direction) / uHatchSpacing) - 0.5) * uHatchSpacing;
  return clamp(0.5 * width - d + 0.5, 0.0, 1.0) * min(width, 1.0);
}

// A tonal art map in three layers: each stroke direction appears below a tone and
// widens to half the spacing as the tone falls by 0.3, so darker means more ink.
float hatchLayer(float tone, float start) {
  return clamp((start - tone) / 0.3, 0.0, 1.0) * 0.5 * uHatchSpacing;
}

vec3 shadeNpr(vec3 p, vec3 n, vec3 diffuse) {
  // The tone is the lightness the standard shading gives here: its luminance, sRGB-encoded,
  // so stroke density follows what the eye sees, not linear radiance.
  vec3 lit = shadeBlinnPhong(p, n, n, diffuse);
  float tone = linearToSrgb(vec3(dot(lit, vec3(0.2126, 0.7152, 0.0722)))).r;
  vec2 q = (gl_FragCoord.xy - uHatchOrigin) * uHatchAxes;
  float ink = hatchStrokes(q, vec2(0.70710678, 0.70710678), hatchLayer(tone, 0.9));
  ink = max(ink, hatchStrokes(q, vec2(0.70710678, -0.70710678), hatchLayer(tone, 0.6)));
  ink = max(ink, hatchStrokes(q, vec2(0.0, 1.0), hatchLayer(tone, 0.3)));
  return mix(uHatchPaper, uHatchInk, ink);
}
#endif
`;
