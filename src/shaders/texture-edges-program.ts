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
import { solidImageChunk } from './solid-edges-program.js';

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
#ifdef SOLID_SURFACE
in float vEdgeDepth;
// Back from a texel to view space: any projection (a mirror's is oblique), so its inverse.
uniform mat4 uInverseProjection;
uniform vec2 uViewport;
uniform bool uSolidOrthographic;
// View depth of one pixel at view depth 1 (perspective) or anywhere (orthographic).
uniform float uPixelSize;
// How far (in pixels' worth of distance) the solid's surface may lie from the edge.
uniform float uSurfaceTolerance;

float viewDepthAt(ivec2 texel) {
  vec3 ndc = vec3((vec2(texel) + 0.5) / uViewport, solidDepth(texel)) * 2.0 - 1.0;
  vec4 p = uInverseProjection * vec4(ndc, 1.0);
  return -p.z / p.w;
}

// Whether the solid's surface passes through the edge point at c: among the solid's
// texels around it, one lies no farther than the edge and one no nearer, within the
// tolerance (a face seen edge-on changes depth fast across a texel).
bool onSolid(vec2 c) {
  ivec2 t = ivec2(floor(c));
  float slack = uSurfaceTolerance * uPixelSize * (uSolidOrthographic ? 1.0 : vEdgeDepth);
  bool nearer = false, farther = false;
  for (int dy = -1; dy <= 1; dy++) {
    for (int dx = -1; dx <= 1; dx++) {
      ivec2 q = t + ivec2(dx, dy);
      if (solidId(q) == 0) continue;
      float d = viewDepthAt(q);
      nearer = nearer || d <= vEdgeDepth + slack;
      farther = farther || d >= vEdgeDepth - slack;
    }
  }
  return nearer && farther;
}
#endif

// A stable pseudo-random value per integer cell (pencil grain).
float hash(vec2 cell) {
  return fract(sin(dot(cell, vec2(12.9898, 78.233))) * 43758.5453);
}

void main() {
  EdgePoint e = edgePoint();
#ifdef SOLID_SURFACE
  // The whole width of the stroke follows the point of the edge it is drawn for.
  vec2 dir = e.length > 1e-4 ? (vTo - vFrom) / e.length : vec2(1.0, 0.0);
  if (!onSolid(vFrom + dir * clamp(e.along, 0.0, e.length))) discard;
#endif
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
  /** Strokes a CSG primitive's edges only where they lie on its solid's visible surface (its depth image). */
  readonly solidSurface?: boolean;
}

/** The cache key of a texture-edges program. */
export function textureEdgesProgramKey(f: TextureEdgesProgramFeatures): string {
  return `texture-edges:${f.stroke}:${f.output}:fd-${f.fragmentDepth}${f.solidSurface ? ':solid' : ''}`;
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
    SOLID_SURFACE: f.solidSurface === true,
  };
  return composeProgram(
    textureEdgesProgramKey(f),
    {
      defines: { SOLID_SURFACE: f.solidSurface === true },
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
        ...(f.solidSurface ? [{ name: 'solid-image', source: solidImageChunk }] : []),
        { name: 'texture-edges-fragment', source: fragment },
      ],
    },
  );
}
