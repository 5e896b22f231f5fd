/**
 * The silhouette outline program: the shape pushed outwards along its smoothed
 * normals by a constant width in pixels, in a flat signal colour (highlighting is
 * not lit). Width 0 draws the shape itself, for marking it in the stencil.
 */
import { colorSpaceChunk } from './chunks/color-space.js';
import { composeProgram, type ComposedProgram } from './composer.js';
import { type DeformFeatures, deformChunk, deformDefines, deformKey } from './chunks/deform-vertex.js';

const vertex = /* glsl */ `
layout(location = 0) in vec3 position;
// Normals averaged over every vertex at the same position, so hard edges do not tear the outline.
layout(location = 1) in vec3 normal;
uniform mat4 uModelView;
uniform mat3 uNormalMatrix;
uniform mat4 uProjection;
uniform bool uOrthographic;
uniform vec2 uViewport;
uniform float uWidth;
// View-space centre of the shape's bounds.
uniform vec3 uCentre;
invariant gl_Position;

vec2 toPixels(vec4 clip) {
  return clip.xy / clip.w * uViewport * 0.5;
}

void main() {
  beginDeform();
  vec4 view = uModelView * vec4(deformPosition(position), 1.0);
  vec4 clip = uProjection * view;
  if (uWidth > 0.0) {
    vec3 n = normalize(uNormalMatrix * deformNormal(normal));
    vec3 viewDirection = uOrthographic ? vec3(0.0, 0.0, -1.0) : normalize(view.xyz);
    // On the silhouette the normal lies across the view and points outwards; where a
    // face is turned to the viewer (a flat facet, an open edge) the shape grows away
    // from its centre instead.
    vec3 outwards = abs(dot(n, viewDirection)) < 0.5 ? n : view.xyz - uCentre;
    float step = 1e-3 * max(length(view.xyz), 1e-6);
    vec2 direction = toPixels(uProjection * vec4(view.xyz + normalize(outwards) * step, 1.0)) - toPixels(clip);
    // Measured in pixels, so the band has the same width across and along the screen.
    if (length(direction) > 1e-6) clip.xy += normalize(direction) * uWidth * 2.0 / uViewport * clip.w;
  }
  gl_Position = clip;
}
`;

const fragment = /* glsl */ `
uniform vec3 uColor;
out vec4 fragColor;

void main() {
#ifdef OUTPUT_SRGB
  fragColor = vec4(linearToSrgb(uColor), 1.0);
#else
  fragColor = vec4(uColor, 1.0);
#endif
}
`;

/** The cache key of the outline program for an output encoding, of a shape deforming by `deform`. */
export function silhouetteProgramKey(output: 'srgb' | 'linear', deform?: DeformFeatures): string {
  return `silhouette:${output}${deformKey(deform)}`;
}

/** Composes the outline program. */
export function composeSilhouetteProgram(output: 'srgb' | 'linear', deform?: DeformFeatures): ComposedProgram {
  const defines = { OUTPUT_SRGB: output === 'srgb', ...deformDefines(deform) };
  return composeProgram(
    silhouetteProgramKey(output, deform),
    { defines, chunks: [deformChunk(deform), { name: 'silhouette-vertex', source: vertex }] },
    {
      defines,
      chunks: [
        { name: 'color-space', source: colorSpaceChunk },
        { name: 'silhouette-fragment', source: fragment },
      ],
    },
  );
}
