/**
 * The program of shadow-map passes: positions only (adaptive vertex data). The
 * light's model-view-projection arrives composed in float64 on the CPU and rounded
 * once. Hard shadow maps write depth only; the soft-shadow variant also writes each
 * caster texel's distance from the light (along the light's axis for orthographic
 * maps), from which the penumbra is scaled.
 */
import { composeProgram, type ComposedProgram } from './composer.js';
import { type DeformFeatures, deformChunk, deformDefines, deformKey } from './chunks/deform-vertex.js';

const vertex = /* glsl */ `
layout(location = 0) in vec3 position;
uniform mat4 uLightModelViewProjection;
#ifdef WRITE_DISTANCE
uniform mat4 uLightModelView;
out vec3 vLightView;
#endif

void main() {
  beginDeform();
  vec3 objectPosition = deformPosition(position);
#ifdef WRITE_DISTANCE
  vLightView = (uLightModelView * vec4(objectPosition, 1.0)).xyz;
#endif
  gl_Position = uLightModelViewProjection * vec4(objectPosition, 1.0);
}
`;

const fragment = /* glsl */ `
#ifdef WRITE_DISTANCE
uniform bool uPerspective;
in vec3 vLightView;
out vec4 fragColor;
#endif

void main() {
#ifdef WRITE_DISTANCE
  fragColor = vec4(uPerspective ? length(vLightView) : -vLightView.z, 0.0, 0.0, 1.0);
#endif
}
`;

/** The cache key of the depth-only or the depth-and-distance program, of a shape deforming by `deform`. */
export function shadowDepthProgramKey(writeDistance: boolean, deform?: DeformFeatures): string {
  return `${writeDistance ? 'shadow-depth:distance' : 'shadow-depth'}${deformKey(deform)}`;
}

/** Composes the shadow-map program. */
export function composeShadowDepthProgram(writeDistance: boolean, deform?: DeformFeatures): ComposedProgram {
  const defines = { WRITE_DISTANCE: writeDistance, ...deformDefines(deform) };
  return composeProgram(
    shadowDepthProgramKey(writeDistance, deform),
    { defines, chunks: [deformChunk(deform), { name: 'shadow-depth-vertex', source: vertex }] },
    { defines, chunks: [{ name: 'shadow-depth-fragment', source: fragment }] },
  );
}
