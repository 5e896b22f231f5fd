/**
 * The programs that prefilter an environment for image-based lighting (Karis's split
 * sum, "Real Shading in Unreal Engine 4", 2013): the image resampled onto a cube (or a
 * captured cube copied into one with a mip chain), the
 * cube prefiltered by GGX for a chain of roughnesses, its cosine-weighted irradiance,
 * and the table of the BRDF's scale and bias of f0 for this library's BRDF (Smith
 * height-correlated visibility). Each draws one full-screen triangle into one cube
 * face and level, or into the table.
 */
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

/** What a prefilter program computes. */
export type PrefilterStep = 'equirectangular-to-cube' | 'cube-copy' | 'specular' | 'irradiance' | 'brdf-table';

/** Importance samples per texel of the specular prefilter. */
export const SPECULAR_SAMPLES = 256;
/** Importance samples per entry of the BRDF table. */
export const BRDF_TABLE_SAMPLES = 1024;
/** Texels per side of the irradiance cube, and of the source level its quadrature reads. */
export const IRRADIANCE_SIZE = 16;

const common = /* glsl */ `
const float PI = 3.141592653589793;
uniform float uFace;
uniform float uSize;
out vec4 fragColor;

// The direction through texel centre fragCoord of cube face uFace (GL's face layout).
vec3 faceDirection(vec2 fragCoord, float face, float size) {
  vec2 uv = fragCoord / size * 2.0 - 1.0;
  float u = uv.x;
  float v = uv.y;
  vec3 d;
  if (face < 0.5) d = vec3(1.0, -v, -u);
  else if (face < 1.5) d = vec3(-1.0, -v, u);
  else if (face < 2.5) d = vec3(u, 1.0, v);
  else if (face < 3.5) d = vec3(u, -1.0, -v);
  else if (face < 4.5) d = vec3(u, -v, 1.0);
  else d = vec3(-u, -v, -1.0);
  return normalize(d);
}

vec2 hammersley(uint i, uint n) {
  uint bits = i;
  bits = (bits << 16u) | (bits >> 16u);
  bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
  bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
  bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
  bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
  return vec2(float(i) / float(n), float(bits) * 2.3283064365386963e-10);
}

// A GGX half vector around n for the sample xi (alpha = perceptual roughness squared).
vec3 ggxHalfVector(vec2 xi, float alpha, vec3 n) {
  float phi = 2.0 * PI * xi.x;
  float cosTheta = sqrt((1.0 - xi.y) / (1.0 + (alpha * alpha - 1.0) * xi.y));
  float sinTheta = sqrt(max(0.0, 1.0 - cosTheta * cosTheta));
  vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  vec3 tx = normalize(cross(up, n));
  vec3 ty = cross(n, tx);
  return normalize(tx * (sinTheta * cos(phi)) + ty * (sinTheta * sin(phi)) + n * cosTheta);
}
`;

const equirectangularToCube = /* glsl */ `
uniform sampler2D uEquirectangular;
uniform float uLod;
void main() {
  vec3 d = faceDirection(gl_FragCoord.xy, uFace, uSize);
  // Centre column along -Z, +X to its right, top row up (see EquirectangularImage).
  vec2 uv = vec2(0.5 + atan(d.x, -d.z) / (2.0 * PI), acos(clamp(d.y, -1.0, 1.0)) / PI);
  // An explicit level: the derivatives jump at the seam of the longitude.
  fragColor = vec4(textureLod(uEquirectangular, uv, uLod).rgb, 1.0);
}
`;

// A cube captured from the scene, copied texel for texel into the mipmapped radiance cube.
const cubeCopy = /* glsl */ `
uniform samplerCube uCaptured;
void main() {
  fragColor = vec4(textureLod(uCaptured, faceDirection(gl_FragCoord.xy, uFace, uSize), 0.0).rgb, 1.0);
}
`;

const specular = /* glsl */ `
uniform samplerCube uRadiance;
uniform float uRoughness;
// Solid angle of one texel of the source cube's largest level.
uniform float uTexelSolidAngle;
uniform float uMaxSourceLevel;
void main() {
  vec3 n = faceDirection(gl_FragCoord.xy, uFace, uSize);
  float alpha = uRoughness * uRoughness;
  float a2 = alpha * alpha;
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  const uint count = ${SPECULAR_SAMPLES}u;
  for (uint i = 0u; i < count; i++) {
    vec3 h = ggxHalfVector(hammersley(i, count), alpha, n);
    float nh = dot(n, h);
    vec3 l = 2.0 * nh * h - n;
    float nl = dot(n, l);
    if (nl <= 0.0) continue;
    // Filtered importance sampling (Křivánek and Colbert 2008): a source level whose
    // texels cover the sample's share of the lobe, so few samples do not alias.
    float d = nh * nh * (a2 - 1.0) + 1.0;
    float pdf = a2 / (PI * d * d) / 4.0;
    float sampleSolidAngle = 1.0 / (float(count) * pdf + 1e-6);
    float level = clamp(0.5 * log2(sampleSolidAngle / uTexelSolidAngle) + 1.0, 0.0, uMaxSourceLevel);
    sum += textureLod(uRadiance, l, level).rgb * nl;
    weight += nl;
  }
  fragColor = vec4(sum / weight, 1.0);
}
`;

const irradiance = /* glsl */ `
uniform samplerCube uRadiance;
// The source level of IRRADIANCE_SIZE texels per side.
uniform float uSourceLevel;
void main() {
  vec3 n = faceDirection(gl_FragCoord.xy, uFace, uSize);
  vec3 sum = vec3(0.0);
  float weight = 0.0;
  const float side = ${IRRADIANCE_SIZE}.0;
  // Quadrature over every texel of a small level: each weighted by cos and its solid angle.
  for (int f = 0; f < 6; f++) {
    for (int y = 0; y < ${IRRADIANCE_SIZE}; y++) {
      for (int x = 0; x < ${IRRADIANCE_SIZE}; x++) {
        vec2 c = vec2(float(x) + 0.5, float(y) + 0.5);
        vec3 l = faceDirection(c, float(f), side);
        float nl = dot(n, l);
        if (nl <= 0.0) continue;
        vec2 uv = c / side * 2.0 - 1.0;
        float r2 = 1.0 + dot(uv, uv);
        float solidAngle = 4.0 / (side * side * r2 * sqrt(r2));
        sum += textureLod(uRadiance, l, uSourceLevel).rgb * (nl * solidAngle);
        weight += nl * solidAngle;
      }
    }
  }
  // Normalised by the weights' own sum (π up to the quadrature's error): a uniform environment stays exact.
  fragColor = vec4(sum / weight, 1.0);
}
`;

const brdfTable = /* glsl */ `
void main() {
  // Texel (i, j): cos(n, v) = i / (size - 1), perceptual roughness j / (size - 1).
  vec2 at = floor(gl_FragCoord.xy) / (uSize - 1.0);
  float nv = max(at.x, 1e-3);
  float roughness = max(at.y, 0.045);
  float alpha = roughness * roughness;
  float a2 = alpha * alpha;
  vec3 n = vec3(0.0, 0.0, 1.0);
  vec3 v = vec3(sqrt(1.0 - nv * nv), 0.0, nv);
  float scale = 0.0;
  float bias = 0.0;
  const uint count = ${BRDF_TABLE_SAMPLES}u;
  for (uint i = 0u; i < count; i++) {
    vec3 h = ggxHalfVector(hammersley(i, count), alpha, n);
    float vh = dot(v, h);
    vec3 l = 2.0 * vh * h - v;
    float nl = l.z;
    float nh = h.z;
    if (nl <= 0.0 || vh <= 0.0) continue;
    float visibility = 0.5 / (nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2));
    // BRDF · cos / pdf with pdf = D · (n·h) / (4 v·h): D cancels.
    float g = visibility * 4.0 * vh * nl / nh;
    float fresnel = pow(1.0 - vh, 5.0);
    scale += (1.0 - fresnel) * g;
    bias += fresnel * g;
  }
  fragColor = vec4(scale / float(count), bias / float(count), 0.0, 1.0);
}
`;

const sources: Record<PrefilterStep, string> = {
  'equirectangular-to-cube': equirectangularToCube,
  'cube-copy': cubeCopy,
  specular,
  irradiance,
  'brdf-table': brdfTable,
};

/** The cache key of a prefilter program. */
export function prefilterProgramKey(step: PrefilterStep): string {
  return `environment-prefilter:${step}`;
}

/** Composes the program of one prefilter step. */
export function composePrefilterProgram(step: PrefilterStep): ComposedProgram {
  return composeProgram(
    prefilterProgramKey(step),
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    {
      chunks: [
        { name: 'environment-prefilter-common', source: common },
        { name: `environment-prefilter-${step}`, source: sources[step] },
      ],
    },
  );
}
