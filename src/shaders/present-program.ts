/**
 * Full-screen copy of a frame texture to the next target, through an optional colour
 * matrix (the post-processing filters). The source is sRGB-encoded and sampled
 * as such, so the matrix works in linear light; the result is encoded for the target.
 */
import { colorSpaceChunk } from './chunks/color-space.js';
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const fragment = /* glsl */ `
uniform sampler2D uSource;
uniform mat3 uColorMatrix;
uniform float uAmount;
out vec4 fragColor;

void main() {
  // Frames hold linear colour premultiplied by alpha; a premultiplied colour never exceeds its alpha.
  vec4 c = texelFetch(uSource, ivec2(gl_FragCoord.xy), 0);
  vec3 rgb = mix(c.rgb, clamp(uColorMatrix * c.rgb, 0.0, c.a), uAmount);
#ifdef OUTPUT_SRGB
  // sRGB encodes the colour itself, not its product with alpha.
  rgb = c.a > 0.0 ? linearToSrgb(rgb / c.a) * c.a : vec3(0.0);
#endif
  fragColor = vec4(rgb, c.a);
}
`;

/** Output of a present pass: how it encodes (colour stays premultiplied by alpha either way). */
export interface PresentFeatures {
  readonly output: 'srgb' | 'linear';
}

/** The cache key of a present program. */
export function presentProgramKey(f: PresentFeatures): string {
  return `present:${f.output}`;
}

/** Composes the present program. */
export function composePresentProgram(f: PresentFeatures): ComposedProgram {
  const defines = { OUTPUT_SRGB: f.output === 'srgb' };
  return composeProgram(
    presentProgramKey(f),
    { defines, chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    {
      defines,
      chunks: [
        { name: 'color-space', source: colorSpaceChunk },
        { name: 'present-fragment', source: fragment },
      ],
    },
  );
}
