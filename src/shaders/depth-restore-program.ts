/**
 * Writes a saved depth texture back into the depth buffer where the stencil test lets
 * it through: the opaque depth under an alternative after its front layer was found
 * there, so later passes test against the opaque scene again.
 */
import { fullscreenTriangleChunk } from './chunks/fullscreen-triangle.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const fragment = /* glsl */ `
uniform highp sampler2D uSavedDepth;
out vec4 fragColor;

void main() {
  gl_FragDepth = texelFetch(uSavedDepth, ivec2(gl_FragCoord.xy), 0).r;
  fragColor = vec4(0.0);
}
`;

/** The cache key of the depth-restore program. */
export const depthRestoreProgramKey = 'depth-restore';

/** Composes the depth-restore program. */
export function composeDepthRestoreProgram(): ComposedProgram {
  return composeProgram(
    depthRestoreProgramKey,
    { chunks: [{ name: 'fullscreen-triangle', source: fullscreenTriangleChunk }] },
    { chunks: [{ name: 'depth-restore-fragment', source: fragment }] },
  );
}
