/**
 * Copies an image drawn apart — colour and depth — into the bound target where it is
 * nearer than what is there: a full-screen triangle that writes the image's depth as
 * gl_FragDepth under the ordinary depth test. CSG in reflected views is drawn this way
 * (isolated from the stencil the mirror techniques keep their regions in);
 * both images share one depth convention, so the depths compare as they are.
 */
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const fragment = /* glsl */ `
uniform highp sampler2D uColor;
uniform highp sampler2D uDepth;
uniform float uClearDepth;
out vec4 fragColor;

void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(uDepth, texel, 0).r;
  // Nothing was drawn here.
  if (depth == uClearDepth) discard;
  gl_FragDepth = depth;
  fragColor = texelFetch(uColor, texel, 0);
}
`;

/** The cache key of the depth-composite program. */
export const depthCompositeProgramKey = 'depth-composite';

/** Composes the depth-composite program. */
export function composeDepthCompositeProgram(): ComposedProgram {
  return composeProgram(
    depthCompositeProgramKey,
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    { chunks: [{ name: 'depth-composite-fragment', source: fragment }] },
  );
}
