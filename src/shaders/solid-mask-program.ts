/**
 * Highlighting of CSG solids from their depth image: a solid is no mesh whose
 * faces could be drawn widened, so its outline, glow and stencil mark are read from
 * the depth image `renderCSG` leaves for it alone — a texel is the solid's where that
 * depth is not the clear value. Three full-screen programs: `mark` keeps the solid's
 * pixels (for the stencil), `outline` the pixels within the width of one of them (the
 * silhouette's band, once the mark is excluded), `glow` the halo's fall-off with the
 * distance to the nearest of them, written as depth as the halo's edge quads write it.
 */
import { colorSpaceChunk } from './chunks/color-space.js';
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const coverageChunk = /* glsl */ `
uniform highp sampler2D uDepth;
uniform float uClearDepth;

bool covered(ivec2 texel) {
  ivec2 size = textureSize(uDepth, 0);
  if (any(lessThan(texel, ivec2(0))) || any(greaterThanEqual(texel, size))) return false;
  return texelFetch(uDepth, texel, 0).r != uClearDepth;
}

// Distance in pixels from this pixel's centre to the nearest covered texel's centre
// within reach (reach + 1 when there is none): a search of the square around it.
float distanceToCoverage(float reach) {
  ivec2 here = ivec2(gl_FragCoord.xy);
  int r = int(ceil(reach));
  float best = reach + 1.0;
  for (int dy = -r; dy <= r; dy++) {
    for (int dx = -r; dx <= r; dx++) {
      float d = length(vec2(dx, dy));
      if (d < best && covered(here + ivec2(dx, dy))) best = d;
    }
  }
  return best;
}
`;

const markFragment = /* glsl */ `
out vec4 fragColor;

void main() {
  if (!covered(ivec2(gl_FragCoord.xy))) discard;
  fragColor = vec4(0.0);
}
`;

const outlineFragment = /* glsl */ `
uniform vec3 uColor;
uniform float uWidth;
out vec4 fragColor;

void main() {
  if (distanceToCoverage(uWidth) > uWidth) discard;
#ifdef OUTPUT_SRGB
  fragColor = vec4(linearToSrgb(uColor), 1.0);
#else
  fragColor = vec4(uColor, 1.0);
#endif
}
`;

const glowFragment = /* glsl */ `
uniform vec3 uColor;
uniform float uOpacity;
uniform float uWidth;
out vec4 fragColor;

void main() {
  // Texel centres lie half a pixel inside the solid's outline, on average.
  float t = max(distanceToCoverage(uWidth + 1.0) - 0.5, 0.0) / uWidth;
  if (t > 1.0) discard;
  // As the halo's edge quads: the nearest edge wins the depth test, quadratic fall-off.
  gl_FragDepth = t;
  float alpha = uOpacity * (1.0 - t) * (1.0 - t);
  fragColor = vec4(uColor * alpha, alpha);
}
`;

/** Which of the three programs. */
export type SolidMaskKind = 'mark' | 'outline' | 'glow';

/** The cache key of a solid-mask program for an output encoding. */
export function solidMaskProgramKey(kind: SolidMaskKind, output: 'srgb' | 'linear'): string {
  return `solid-mask:${kind}${kind === 'outline' ? `:${output}` : ''}`;
}

/** Composes a solid-mask program. */
export function composeSolidMaskProgram(kind: SolidMaskKind, output: 'srgb' | 'linear'): ComposedProgram {
  const fragment = kind === 'mark' ? markFragment : kind === 'outline' ? outlineFragment : glowFragment;
  return composeProgram(
    solidMaskProgramKey(kind, output),
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    {
      defines: { OUTPUT_SRGB: kind === 'outline' && output === 'srgb' },
      chunks: [
        { name: 'color-space', source: colorSpaceChunk },
        { name: 'solid-coverage', source: coverageChunk },
        { name: `solid-mask-${kind}-fragment`, source: fragment },
      ],
    },
  );
}
