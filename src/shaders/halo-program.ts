/**
 * The halo programs: `accumulate` draws the silhouette and border edges of a
 * shape as quads reaching `width` pixels past each edge, each fragment taking the
 * glow of its distance to the edge and writing that distance (over the width) as its
 * depth; with the depth test LESS in an offscreen target every pixel keeps the glow of
 * its nearest edge, which outside the shape is its distance to the outline. (MAX
 * blending would do the same, but headless-gl rejects GL_MAX.) `composite` lays that
 * target over the frame where the shape's stencil mark is not set.
 */
import { colorSpaceChunk } from './chunks/color-space.js';
import { edgeFragmentChunk, edgeQuadChunk } from './chunks/edge-quad.js';
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const accumulateVertex = /* glsl */ `
void main() {
  edgeQuad();
}
`;

const accumulateFragment = /* glsl */ `
uniform vec3 uColor;
uniform float uOpacity;
uniform float uWidth;
out vec4 fragColor;

void main() {
  float t = edgePoint().distance / uWidth;
  if (t > 1.0) discard;
  // The nearest edge wins the depth test.
  gl_FragDepth = t;
  // Quadratic fall-off: full strength at the outline, none at the width.
  float alpha = uOpacity * (1.0 - t) * (1.0 - t);
  fragColor = vec4(uColor * alpha, alpha);
}
`;

const compositeFragment = /* glsl */ `
uniform sampler2D uGlow;
// The share of the glow shown: the mirror's brightness in a reflection, else 1.
uniform float uStrength;
out vec4 fragColor;

void main() {
  vec4 glow = texelFetch(uGlow, ivec2(gl_FragCoord.xy), 0) * uStrength;
#ifdef OUTPUT_SRGB
  vec3 colour = glow.a > 0.0 ? glow.rgb / glow.a : vec3(0.0);
  fragColor = vec4(linearToSrgb(colour) * glow.a, glow.a);
#else
  fragColor = glow;
#endif
}
`;

/** The cache key of the halo accumulation program. */
export const haloAccumulateProgramKey = 'halo:accumulate';

/** The cache key of the halo composite program for an output encoding. */
export function haloCompositeProgramKey(output: 'srgb' | 'linear'): string {
  return `halo:composite:${output}`;
}

/** Composes the accumulation program. */
export function composeHaloAccumulateProgram(): ComposedProgram {
  return composeProgram(
    haloAccumulateProgramKey,
    {
      chunks: [
        { name: 'edge-quad', source: edgeQuadChunk },
        { name: 'halo-accumulate-vertex', source: accumulateVertex },
      ],
    },
    {
      chunks: [
        { name: 'edge-fragment', source: edgeFragmentChunk },
        { name: 'halo-accumulate-fragment', source: accumulateFragment },
      ],
    },
  );
}

/** Composes the composite program. */
export function composeHaloCompositeProgram(output: 'srgb' | 'linear'): ComposedProgram {
  const defines = { OUTPUT_SRGB: output === 'srgb' };
  return composeProgram(
    haloCompositeProgramKey(output),
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    {
      defines,
      chunks: [
        { name: 'color-space', source: colorSpaceChunk },
        { name: 'halo-composite-fragment', source: compositeFragment },
      ],
    },
  );
}
