/**
 * The depth-only program of shadow-map passes: positions only, no colour output
 * (§6.5, adaptive vertex data). The light's model-view-projection arrives composed in
 * float64 on the CPU and rounded once.
 */
import { composeProgram, type ComposedProgram } from './composer.js';

const vertex = /* glsl */ `
layout(location = 0) in vec3 position;
uniform mat4 uLightModelViewProjection;

void main() {
  gl_Position = uLightModelViewProjection * vec4(position, 1.0);
}
`;

const fragment = /* glsl */ `
void main() {}
`;

/** The cache key of the shadow depth program. */
export const shadowDepthProgramKey = 'shadow-depth';

/** Composes the shadow depth program. */
export function composeShadowDepthProgram(): ComposedProgram {
  return composeProgram(shadowDepthProgramKey, { chunks: [{ name: 'shadow-depth-vertex', source: vertex }] }, { chunks: [{ name: 'shadow-depth-fragment', source: fragment }] });
}
