/**
 * Full-screen programs of the global effects: the running mean of the
 * accumulating effects, copies into part of a target (side-by-side stereo), the
 * anaglyph, and the post filters. Every image holds linear colour premultiplied by
 * alpha; every program reads texels with texelFetch (float targets need no filtering).
 */
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

/** The global-effect programs by name. */
export type GlobalEffectProgram =
  | 'accumulate'
  | 'copy'
  | 'anaglyph'
  | 'blur'
  | 'sharpen'
  | 'depth-edges'
  | 'tone-map-aces'
  | 'tone-map-reinhard'
  | 'tone-map-agx'
  | 'tone-map-neutral'
  | 'depth-of-field';

/** Most taps of the image-based depth of field. */
export const DOF_TAPS = 48;

const fetchClamped = /* glsl */ `
vec4 fetchClamped(sampler2D image, ivec2 p) {
  return texelFetch(image, clamp(p, ivec2(0), textureSize(image, 0) - 1), 0);
}
`;

// Distance from the eye of a stored depth under a reversed convention (near -> 1, far -> 0):
// v = n(f - d) / (d(f - n)) for perspective, (f - d) / (f - n) for parallel projections.
const depthDistance = /* glsl */ `
uniform sampler2D uDepth;
uniform vec2 uClip;
uniform bool uOrthographic;
uniform bool uReversed;

float distanceAt(ivec2 p) {
  float v = texelFetch(uDepth, clamp(p, ivec2(0), textureSize(uDepth, 0) - 1), 0).r;
  if (!uReversed) v = 1.0 - v;
  float n = uClip.x, f = uClip.y;
  return uOrthographic ? f - v * (f - n) : n * f / (n + v * (f - n));
}
`;

/**
 * A tone-mapping pass around `curve`, GLSL defining `vec3 toneCurve(vec3 x)`: the
 * premultiplied source is divided by its alpha and scaled by the exposure, mapped,
 * and premultiplied again.
 */
function toneMapProgram(curve: string): string {
  return /* glsl */ `
uniform sampler2D uSource;
uniform float uExposure;
out vec4 fragColor;
${curve}
void main() {
  vec4 c = texelFetch(uSource, ivec2(gl_FragCoord.xy), 0);
  vec3 x = c.a > 0.0 ? c.rgb / c.a * uExposure : vec3(0.0);
  fragColor = vec4(toneCurve(x) * c.a, c.a);
}
`;
}

const sources: Record<GlobalEffectProgram, string> = {
  accumulate: /* glsl */ `
uniform sampler2D uMean;
uniform sampler2D uSample;
uniform float uWeight;
uniform bool uFirst;
out vec4 fragColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 s = texelFetch(uSample, p, 0);
  // A running mean: exact for equal samples, and the first one is taken as it is.
  fragColor = uFirst ? s : texelFetch(uMean, p, 0) + (s - texelFetch(uMean, p, 0)) * uWeight;
}
`,
  copy: /* glsl */ `
uniform sampler2D uSource;
uniform ivec2 uOffset;
out vec4 fragColor;
void main() {
  fragColor = texelFetch(uSource, ivec2(gl_FragCoord.xy) - uOffset, 0);
}
`,
  anaglyph: /* glsl */ `
uniform sampler2D uLeft;
uniform sampler2D uRight;
out vec4 fragColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 l = texelFetch(uLeft, p, 0), r = texelFetch(uRight, p, 0);
  // Colour anaglyph for red/cyan glasses: red from the left eye, green and blue from the right.
  fragColor = vec4(l.r, r.g, r.b, max(l.a, r.a));
}
`,
  blur: /* glsl */ `
uniform sampler2D uSource;
uniform ivec2 uDirection;
uniform int uRadius;
uniform float uSigma;
out vec4 fragColor;
${fetchClamped}
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 sum = vec4(0.0);
  float total = 0.0;
  for (int i = -32; i <= 32; i++) {
    if (i < -uRadius || i > uRadius) continue;
    float w = exp(-float(i * i) / (2.0 * uSigma * uSigma));
    sum += w * fetchClamped(uSource, p + i * uDirection);
    total += w;
  }
  fragColor = sum / total;
}
`,
  sharpen: /* glsl */ `
uniform sampler2D uSource;
uniform float uAmount;
out vec4 fragColor;
${fetchClamped}
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 c = fetchClamped(uSource, p);
  vec4 b = 4.0 * c;
  b += 2.0 * (fetchClamped(uSource, p + ivec2(1, 0)) + fetchClamped(uSource, p - ivec2(1, 0)) + fetchClamped(uSource, p + ivec2(0, 1)) + fetchClamped(uSource, p - ivec2(0, 1)));
  b += fetchClamped(uSource, p + ivec2(1, 1)) + fetchClamped(uSource, p - ivec2(1, 1)) + fetchClamped(uSource, p + ivec2(1, -1)) + fetchClamped(uSource, p - ivec2(1, -1));
  b /= 16.0;
  vec4 s = c + uAmount * (c - b);
  fragColor = vec4(max(s.rgb, vec3(0.0)), c.a);
}
`,
  'depth-edges': /* glsl */ `
uniform sampler2D uSource;
uniform vec4 uEdgeColor;
uniform float uThreshold;
out vec4 fragColor;
${depthDistance}
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  float d = distanceAt(p);
  // Only the nearer side of a jump is marked, so an edge is one pixel wide.
  float jump = 0.0;
  for (int i = 0; i < 4; i++) {
    ivec2 o = i == 0 ? ivec2(1, 0) : i == 1 ? ivec2(-1, 0) : i == 2 ? ivec2(0, 1) : ivec2(0, -1);
    jump = max(jump, (distanceAt(p + o) - d) / d);
  }
  vec4 c = texelFetch(uSource, p, 0);
  float edge = jump > uThreshold ? 1.0 : 0.0;
  fragColor = mix(c, uEdgeColor, edge * uEdgeColor.a);
}
`,
  'tone-map-aces': toneMapProgram(`
// Narkowicz's fit of the ACES reference rendering transform.
vec3 toneCurve(vec3 x) {
  return clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}`),
  'tone-map-reinhard': toneMapProgram(`
vec3 toneCurve(vec3 x) {
  return x / (1.0 + x);
}`),
  'tone-map-agx': toneMapProgram(`
// AgX (Troy Sobotka): into the AgX working space, a log2 encoding of 16.5 stops, the
// base contrast curve (Benjamin Wrensch's sixth-order fit), back out and to linear.
const mat3 agxInset = mat3(
  0.842479062253094, 0.0423282422610123, 0.0423756549057051,
  0.0784335999999992, 0.878468636469772, 0.0784336,
  0.0792237451477643, 0.0791661274605434, 0.879142973793104);
const mat3 agxOutset = mat3(
  1.19687900512017, -0.0528968517574562, -0.0529716355144438,
  -0.0980208811401368, 1.15190312990417, -0.0980434501171241,
  -0.0990297440797205, -0.0989611768448433, 1.15107367264116);
const float agxMinEv = -12.47393;
const float agxMaxEv = 4.026069;
vec3 toneCurve(vec3 x) {
  vec3 v = agxInset * x;
  v = (clamp(log2(max(v, vec3(1e-10))), agxMinEv, agxMaxEv) - agxMinEv) / (agxMaxEv - agxMinEv);
  vec3 v2 = v * v;
  vec3 v4 = v2 * v2;
  v = 15.5 * v4 * v2 - 40.14 * v4 * v + 31.96 * v4 - 6.868 * v2 * v + 0.4298 * v2 + 0.1191 * v - 0.00232;
  // The curve's output is display-encoded with a 2.2 power: decoded to linear here, the present encodes it.
  return clamp(pow(max(agxOutset * v, vec3(0.0)), vec3(2.2)), 0.0, 1.0);
}`),
  'tone-map-neutral': toneMapProgram(`
// Khronos PBR Neutral: an offset in the darks, then the peak channel compressed above
// 0.76 and the colour desaturated toward the compressed peak.
vec3 toneCurve(vec3 x) {
  const float start = 0.76;
  const float desaturation = 0.15;
  float low = min(x.r, min(x.g, x.b));
  x -= low < 0.08 ? low - 6.25 * low * low : 0.04;
  float peak = max(x.r, max(x.g, x.b));
  if (peak >= start) {
    float d = 1.0 - start;
    float compressed = 1.0 - d * d / (peak + d - start);
    x *= compressed / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - compressed) + 1.0);
    x = mix(x, vec3(compressed), g);
  }
  return clamp(x, 0.0, 1.0);
}`),
  'depth-of-field': /* glsl */ `
uniform sampler2D uSource;
uniform float uFocus;
uniform float uLensRadius;
uniform float uPixelScale;
uniform float uMaxRadius;
uniform vec2 uTaps[${DOF_TAPS}];
out vec4 fragColor;
${depthDistance}
// Radius in pixels of the circle of confusion of a point at distance d: the shift a lens
// offset e gives it is e * |1/F - 1/d| (perspective) or e * |d/F - 1| (parallel) in view
// units on the focus plane, scaled to pixels.
float coc(float d) {
  float k = uOrthographic ? abs(d / uFocus - 1.0) : abs(1.0 / uFocus - 1.0 / d);
  return min(uLensRadius * k * uPixelScale, uMaxRadius);
}
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  ivec2 last = textureSize(uSource, 0) - 1;
  float d = distanceAt(p);
  float r = coc(d);
  // The pixel's own blur: samples within its circle that are not nearer than it, so a
  // sharp foreground does not bleed over the blurred background behind it.
  vec4 own = texelFetch(uSource, p, 0);
  float ownWeight = 1.0;
  if (r >= 0.5) {
    for (int i = 0; i < ${DOF_TAPS}; i++) {
      ivec2 q = clamp(p + ivec2(round(uTaps[i] * r)), ivec2(0), last);
      if (distanceAt(q) < d * 0.999) continue;
      own += texelFetch(uSource, q, 0);
      ownWeight += 1.0;
    }
  }
  own /= ownWeight;
  // A blurred foreground spreads over what is behind it: nearer samples whose circle of
  // confusion reaches this pixel, each covering its tap's share of the search disc
  // spread over its own circle (coverage = tap area / circle area).
  vec4 front = vec4(0.0);
  float coverage = 0.0;
  float tapArea = uMaxRadius * uMaxRadius / float(${DOF_TAPS});
  for (int i = 0; i < ${DOF_TAPS}; i++) {
    vec2 o = uTaps[i] * uMaxRadius;
    ivec2 q = clamp(p + ivec2(round(o)), ivec2(0), last);
    float ds = distanceAt(q);
    if (ds >= d * 0.999) continue;
    float cs = coc(ds);
    if (cs < length(o)) continue;
    float w = tapArea / max(cs * cs, tapArea);
    front += w * texelFetch(uSource, q, 0);
    coverage += w;
  }
  fragColor = coverage > 0.0 ? mix(own, front / coverage, min(coverage, 1.0)) : own;
}
`,
};

/** The cache key of a global-effect program. */
export function globalEffectProgramKey(name: GlobalEffectProgram): string {
  return `global:${name}`;
}

const motionTrailVertex = /* glsl */ `
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 uModelView0;
uniform mat4 uModelView1;
uniform mat3 uNormalMatrix0;
uniform mat4 uProjection;
out vec2 vSource;
out float vLead;
out float vDistance;
void main() {
  vec4 p0 = uModelView0 * vec4(position, 1.0);
  vec4 p1 = uModelView1 * vec4(position, 1.0);
  // Vertices facing the motion move to where the shape is at the end of the shutter; the
  // others stay, so the hull stretches over the swept volume.
  float lead = dot(normalize(uNormalMatrix0 * normal), p1.xyz - p0.xyz) > 0.0 ? 1.0 : 0.0;
  vec4 p = mix(p0, p1, lead);
  vec4 c0 = uProjection * p0;
  // Where this point of the shape is in the image at t = 0: the trail carries that colour.
  vSource = c0.xy / c0.w * 0.5 + 0.5;
  vLead = lead;
  vDistance = -p.z;
  gl_Position = uProjection * p;
}
`;

const motionTrailFragment = /* glsl */ `
uniform sampler2D uImage;
uniform float uOpacity;
in vec2 vSource;
in float vLead;
in float vDistance;
out vec4 fragColor;
${depthDistance}
void main() {
  // The depth test by hand, against the scene's depth: the trail is hidden behind what is nearer.
  if (vDistance > distanceAt(ivec2(gl_FragCoord.xy)) * 1.001) discard;
  fragColor = texture(uImage, vSource) * (uOpacity * (1.0 - vLead));
}
`;

/** The cache key of the motion-trail program (the two-pass motion blur's second pass). */
export const motionTrailProgramKey = 'global:motion-trail';

/** Composes the motion-trail program. */
export function composeMotionTrailProgram(): ComposedProgram {
  return composeProgram(
    motionTrailProgramKey,
    { chunks: [{ name: 'motion-trail-vertex', source: motionTrailVertex }] },
    { chunks: [{ name: 'motion-trail-fragment', source: motionTrailFragment }] },
  );
}

/** Composes one global-effect program. */
export function composeGlobalEffectProgram(name: GlobalEffectProgram): ComposedProgram {
  return composeProgram(
    globalEffectProgramKey(name),
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    { chunks: [{ name: name, source: sources[name] }] },
  );
}
