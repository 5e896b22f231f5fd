/**
 * Clears the pixels the stencil test lets through to a colour and a depth: the region
 * of one mirror before its reflection is drawn there. A full-screen triangle
 * that writes gl_FragDepth, so the cleared depth is exact under every depth convention.
 */
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const fragment = /* glsl */ `
uniform vec4 uColor;
uniform float uDepth;
out vec4 fragColor;

void main() {
  gl_FragDepth = uDepth;
  fragColor = uColor;
}
`;

/** The cache key of the region-clear program. */
export const regionClearProgramKey = 'region-clear';

/** Composes the region-clear program. */
export function composeRegionClearProgram(): ComposedProgram {
  return composeProgram(
    regionClearProgramKey,
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    { chunks: [{ name: 'region-clear-fragment', source: fragment }] },
  );
}
