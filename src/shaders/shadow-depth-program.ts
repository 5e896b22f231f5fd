/**
 * The program of shadow-map passes: positions only (adaptive vertex data). The
 * light's model-view-projection arrives composed in float64 on the CPU and rounded
 * once. Hard shadow maps write depth only; the soft-shadow variant also writes each
 * caster texel's distance from the light (along the light's axis for orthographic
 * maps), from which the penumbra is scaled. A caster with an alpha cutoff (a masked
 * glTF material) also reads its uvs and base texture and drops what the cutoff drops,
 * as its shading does, so its cut-out parts cast no shadow.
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
#ifdef ALPHA_CUTOFF
layout(location = 2) in vec2 uv;
out vec2 vUv;
#endif

void main() {
  beginDeform();
  vec3 objectPosition = deformPosition(position);
#ifdef ALPHA_CUTOFF
  vUv = uv;
#endif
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
#ifdef ALPHA_CUTOFF
uniform sampler2D uDiffuseMap;
uniform float uAlpha;
uniform float uAlphaCutoff;
in vec2 vUv;
#endif

void main() {
#ifdef ALPHA_CUTOFF
  if (uAlpha * texture(uDiffuseMap, vUv).a < uAlphaCutoff) discard;
#endif
#ifdef WRITE_DISTANCE
  fragColor = vec4(uPerspective ? length(vLightView) : -vLightView.z, 0.0, 0.0, 1.0);
#endif
}
`;

/**
 * The cache key of the depth-only or the depth-and-distance program, of a shape deforming
 * by `deform`, with or without an alpha cutoff.
 */
export function shadowDepthProgramKey(writeDistance: boolean, deform?: DeformFeatures, alphaCutoff = false): string {
  return `${writeDistance ? 'shadow-depth:distance' : 'shadow-depth'}${deformKey(deform)}${alphaCutoff ? ':cutoff' : ''}`;
}

/** Composes the shadow-map program. */
export function composeShadowDepthProgram(
  writeDistance: boolean,
  deform?: DeformFeatures,
  alphaCutoff = false,
): ComposedProgram {
  const defines = { WRITE_DISTANCE: writeDistance, ALPHA_CUTOFF: alphaCutoff, ...deformDefines(deform) };
  return composeProgram(
    shadowDepthProgramKey(writeDistance, deform, alphaCutoff),
    { defines, chunks: [deformChunk(deform), { name: 'shadow-depth-vertex', source: vertex }] },
    { defines, chunks: [{ name: 'shadow-depth-fragment', source: fragment }] },
  );
}
