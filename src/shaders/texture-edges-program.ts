/**
 * The texture-edges program (stroke textures after seed [19]): each shown edge
 * is a quad of the stroke width in pixels; the stroke pattern is laid along the edge
 * in pixels, one period per `uPeriod` pixels, so strokes never stretch with an edge's
 * length on screen. A pattern is a compile-time feature: a scene compiles the ones it
 * uses. Output is premultiplied for blending over the frame.
 */
import type { StrokePattern } from '../scene/texture-edges.js';
import type { FragmentDepth } from '../techniques/core/depth-convention.js';
import { colorSpaceChunk } from './chunks/color-space.js';
import { edgeFragmentChunk, edgeQuadChunk } from './chunks/edge-quad.js';
import { fragmentDepthChunk } from './chunks/fragment-depth.js';
import { composeProgram, type ComposedProgram } from './composer.js';

const vertex = /* glsl */ `
void main() {
  edgeQuad();
}
`;

const fragment = /* glsl */ `
uniform vec3 uColor;
uniform float uHalfWidth;
uniform float uPeriod;
#ifdef STROKE_TEXTURE
uniform sampler2D uStroke;
#endif
out vec4 fragColor;

// A stable pseudo-random value per integer cell (pencil grain).
float hash(vec2 cell) {
  return fract(sin(dot(cell, vec2(12.9898, 78.233))) * 43758.5453);
}

void main() {
  EdgePoint e = edgePoint();
  float halfWidth = uHalfWidth;
  float u = e.along / uPeriod;
  vec3 colour = uColor;
#ifdef STROKE_INK
  // A brush stroke: full width in the middle of the edge, tapering towards both ends.
  float t = clamp(e.along / max(e.length, 1.0), 0.0, 1.0);
  halfWidth *= 0.3 + 0.7 * sqrt(sin(3.14159265 * t));
#endif
#ifdef STROKE_PENCIL
  // A pencil wobbles a little in width along the line.
  halfWidth *= 0.8 + 0.2 * sin(6.2831853 * u * 0.37 + 1.7 * sin(6.2831853 * u * 0.11));
#endif
  // One pixel of anti-aliasing at the stroke's sides.
  float alpha = clamp(halfWidth - abs(e.across) + 0.5, 0.0, 1.0);
#ifdef STROKE_DASHED
  // Dashes over 55 % of each period, with anti-aliased ends.
  float phase = fract(u) * uPeriod;
  alpha *= clamp(0.55 * uPeriod - phase + 0.5, 0.0, 1.0) * clamp(phase + 0.5, 0.0, 1.0);
#endif
#ifdef STROKE_PENCIL
  // Graphite grain, fixed to the stroke (cells along and across it), not to the screen.
  alpha *= 0.5 + 0.5 * hash(vec2(floor(e.along * 0.7), floor(e.across + 16.0)));
#endif
#ifdef STROKE_TEXTURE
  vec4 s = texture(uStroke, vec2(u, 0.5 + 0.5 * e.across / max(uHalfWidth, 0.5)));
  colour *= s.rgb;
  alpha *= s.a;
#endif
  if (alpha <= 0.002) discard;
  // The depth convention's own depth, so strokes compare with the surfaces they lie on.
  writeFragmentDepth();
#ifdef OUTPUT_SRGB
  fragColor = vec4(linearToSrgb(colour) * alpha, alpha);
#else
  fragColor = vec4(colour * alpha, alpha);
#endif
}
`;

/** What selects a texture-edges program. */
export interface TextureEdgesProgramFeatures {
  readonly stroke: StrokePattern | 'texture';
  readonly output: 'srgb' | 'linear';
  /** How the frame's depth convention writes depth (depth-tested strokes must write it the same way). */
  readonly fragmentDepth: FragmentDepth;
}

/** The cache key of a texture-edges program. */
export function textureEdgesProgramKey(f: TextureEdgesProgramFeatures): string {
  return `texture-edges:${f.stroke}:${f.output}:fd-${f.fragmentDepth}`;
}

/** Composes a texture-edges program. */
export function composeTextureEdgesProgram(f: TextureEdgesProgramFeatures): ComposedProgram {
  const defines = {
    OUTPUT_SRGB: f.output === 'srgb',
    FRAGMENT_DEPTH_LINEAR_IN_W: f.fragmentDepth === 'linear-in-w',
    FRAGMENT_DEPTH_LOGARITHMIC: f.fragmentDepth === 'logarithmic',
    STROKE_INK: f.stroke === 'ink',
    STROKE_PENCIL: f.stroke === 'pencil',
    STROKE_DASHED: f.stroke === 'dashed',
    STROKE_TEXTURE: f.stroke === 'texture',
  };
  return composeProgram(
    textureEdgesProgramKey(f),
    {
      chunks: [
        { name: 'edge-quad', source: edgeQuadChunk },
        { name: 'texture-edges-vertex', source: vertex },
      ],
    },
    {
      defines,
      chunks: [
        { name: 'color-space', source: colorSpaceChunk },
        { name: 'fragment-depth', source: fragmentDepthChunk },
        { name: 'edge-fragment', source: edgeFragmentChunk },
        { name: 'texture-edges-fragment', source: fragment },
      ],
    },
  );
}
