/**
 * The silhouette outline program: the shape pushed outwards along its smoothed
 * normals by a constant width in pixels, in a flat signal colour (highlighting is
 * not lit, §5.3). Width 0 draws the shape itself, for marking it in the stencil.
 */
import { colorSpaceChunk } from './chunks/color-space.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const vertex = /* glsl */ `
layout(location = 0) in vec3 position;
// Normals averaged over every vertex at the same position, so hard edges do not tear the outline.
layout(location = 1) in vec3 normal;
uniform mat4 uModelView;
uniform mat3 uNormalMatrix;
uniform mat4 uProjection;
uniform vec2 uViewport;
uniform float uWidth;

void main() {
  vec4 view = uModelView * vec4(position, 1.0);
  vec4 clip = uProjection * view;
  vec2 direction = (uProjection * vec4(uNormalMatrix * normal, 0.0)).xy;
  float len = length(direction);
  // Offsetting in clip space by w keeps the width constant in pixels at any distance.
  if (len > 1e-8 && uWidth > 0.0) clip.xy += direction / len * uWidth * 2.0 / uViewport * clip.w;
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

/** The cache key of the outline program for an output encoding. */
export function silhouetteProgramKey(output: 'srgb' | 'linear'): string {
  return `silhouette:${output}`;
}

/** Composes the outline program. */
export function composeSilhouetteProgram(output: 'srgb' | 'linear'): ComposedProgram {
  const defines = { OUTPUT_SRGB: output === 'srgb' };
  return composeProgram(
    silhouetteProgramKey(output),
    { defines, chunks: [{ name: 'silhouette-vertex', source: vertex }] },
    { defines, chunks: [{ name: 'color-space', source: colorSpaceChunk }, { name: 'silhouette-fragment', source: fragment }] },
  );
}
