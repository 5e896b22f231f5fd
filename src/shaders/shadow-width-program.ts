/**
 * The shadow-width map of single-sample soft shadows (a hardware
 * variant): for every map texel covered by a caster, its distance to the
 * nearest uncovered texel, as a fraction of `uMaxWidth` texels. The first pass marks
 * coverage (0 outside, 1 inside), sampling the map at the width map's own, possibly
 * coarser, resolution; each further pass takes the minimum of the texel
 * and its eight neighbours `uStep` texels away plus `uStep / uMaxWidth`, doubling the
 * step until it reaches the maximum width — a distance transform in log₂(width) passes.
 */
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const fragment = /* glsl */ `
uniform highp sampler2D uSource;
uniform int uStep;
// Shadow-map texels per width-map texel (the width map may be coarser than the map).
uniform int uScale;
uniform float uMaxWidth;
out vec4 fragColor;

void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
#ifdef SHADOW_WIDTH_INIT
  // The caster-distance map holds a huge value where no caster was drawn.
  fragColor = vec4(texelFetch(uSource, texel * uScale + uScale / 2, 0).r < 1e29 ? 1.0 : 0.0, 0.0, 0.0, 1.0);
#else
  ivec2 size = textureSize(uSource, 0);
  float step_ = float(uStep) / uMaxWidth;
  float width = texelFetch(uSource, texel, 0).r;
  for (int j = -1; j <= 1; j++) {
    for (int i = -1; i <= 1; i++) {
      if (i == 0 && j == 0) continue;
      ivec2 at = clamp(texel + ivec2(i, j) * uStep, ivec2(0), size - 1);
      width = min(width, texelFetch(uSource, at, 0).r + step_);
    }
  }
  fragColor = vec4(width, 0.0, 0.0, 1.0);
#endif
}
`;

/** The cache key of the init or the iteration pass. */
export function shadowWidthProgramKey(init: boolean): string {
  return `shadow-width:${init ? 'init' : 'step'}`;
}

/** Composes the init or iteration program. */
export function composeShadowWidthProgram(init: boolean): ComposedProgram {
  return composeProgram(
    shadowWidthProgramKey(init),
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    { defines: { SHADOW_WIDTH_INIT: init }, chunks: [{ name: 'shadow-width-fragment', source: fragment }] },
  );
}
