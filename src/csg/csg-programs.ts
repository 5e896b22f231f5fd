import { GpuProgram } from '../gl/program.js';
import type { ResourceOwner } from '../gl/resources.js';
import { composeProgram } from '../shaders/composer.js';

/**
 * The library's programs. Primitives are drawn with `surface` (a flat colour:
 * an ID, a visibility bit or nothing), screen-wide passes with `quad`, and the
 * visibility transfer with `transfer`, which discards where the ID texture does not
 * name the primitive.
 *
 * With `clampDepth` the vertex stage keeps every vertex inside the near/far planes
 * and the fragment stage writes the true depth clamped to the depth range: the
 * emulation of EXT_depth_clamp, so primitives cut by the near or far plane stay
 * closed for parity counting.
 */
export interface CSGPrograms {
  readonly surface: GpuProgram;
  readonly quad: GpuProgram;
  readonly transfer: GpuProgram;
  /**
   * `transfer` that also keeps only fragments at the ID texture's layer depth (layered
   * Goldfeather: of a concave primitive's several faces at a pixel, the tested one).
   */
  readonly transferLayer: GpuProgram;
  /**
   * The transfer's second pass under native EXT_depth_clamp: unclamped geometry, but
   * only fragments the near/far plane would have clipped (the caps), so the first,
   * unclamped pass's depth stays bit-identical to the caller's own rasterisation.
   */
  readonly transferOutside: GpuProgram;
  /** `transferOutside` with the layer-depth test of {@link transferLayer}. */
  readonly transferOutsideLayer: GpuProgram;
  /**
   * `surface` for inner depth layers: discards fragments not behind the depth
   * texture `uBehind` (the previous layer), so only surfaces behind it are candidates.
   */
  readonly surfaceBehind: GpuProgram;
  /**
   * A screen pass keeping, per pixel, the nearest of the layers tested so far: the ID
   * texture's ID with the layer's depth (written as fragment depth, so a less-than test
   * keeps the nearest), where the ID texture names a primitive.
   */
  readonly accumulate: GpuProgram;
  /** Max-reduces a counts texture into one pixel by depth test (depth complexity). */
  readonly reduce: GpuProgram;
  /** Max over 16×16 texel blocks, so the point reduction draws 256× fewer points. */
  readonly blockMax: GpuProgram;
}

const transformedPosition = `
layout(location = 0) in vec4 position;
uniform mat4 uTransform;
#if defined(CLAMP_DEPTH) || defined(CLIP_TEST)
out vec2 vClipZW;
#endif
void transformPosition() {
  vec4 clip = uTransform * vec4(position.xyz, 1.0);
#if defined(CLAMP_DEPTH) || defined(CLIP_TEST)
  vClipZW = clip.zw;
#endif
#ifdef CLAMP_DEPTH
  // z = 0 is inside the clip volume for any w > 0; the side planes still clip w <= 0.
  clip.z = 0.0;
#endif
  gl_Position = clip;
}`;

const clampedDepth = `
uniform vec2 uDepthRange;
#ifdef CLAMP_DEPTH
in vec2 vClipZW;
float fragmentDepth() {
  float ndc = clamp(vClipZW.x / vClipZW.y, -1.0, 1.0);
  return mix(uDepthRange.x, uDepthRange.y, ndc * 0.5 + 0.5);
}
void writeClampedDepth() { gl_FragDepth = fragmentDepth(); }
#else
#ifdef CLIP_TEST
in vec2 vClipZW;
#endif
float fragmentDepth() { return gl_FragCoord.z; }
void writeClampedDepth() {}
#endif`;

function surfaceSources(clamp: boolean, behind = false) {
  const defines = { CLAMP_DEPTH: clamp, BEHIND: behind };
  return composeProgram(
    `csg-surface${clamp ? '-clamp' : ''}${behind ? '-behind' : ''}`,
    { defines, chunks: [transformedPosition, 'void main() { transformPosition(); }'] },
    {
      defines,
      chunks: [
        clampedDepth,
        `
uniform vec4 uColor;
#ifdef BEHIND
uniform highp sampler2D uBehind;
// The caller's pixel of offscreen pixel (0, 0): the previous layer is in the caller's pixels.
uniform vec2 uOrigin;
uniform float uBehindTolerance;
#endif
out vec4 fragColor;
void main() {
#ifdef BEHIND
  float previous = texelFetch(uBehind, ivec2(gl_FragCoord.xy + uOrigin), 0).r;
  // The previous layer's own face, rasterised again, lies within the tolerance of it (its
  // stored depth is quantised). Where depth clamping is emulated the recorded depth came
  // from the other, exact program: there the face's depth step per pixel is allowed too.
#ifdef CLAMP_DEPTH
  float tolerance = uBehindTolerance + fwidth(fragmentDepth());
#else
  float tolerance = uBehindTolerance;
#endif
  if (fragmentDepth() <= previous + tolerance) discard;
#endif
  writeClampedDepth();
  fragColor = uColor;
}`,
      ],
    },
  );
}

function transferSources(clamp: boolean, clipTest: boolean, layerDepth: boolean) {
  const defines = { CLAMP_DEPTH: clamp, CLIP_TEST: clipTest, LAYER_DEPTH: layerDepth };
  return composeProgram(
    `csg-transfer${clamp ? '-clamp' : ''}${clipTest ? '-outside' : ''}${layerDepth ? '-layer' : ''}`,
    { defines, chunks: [transformedPosition, 'void main() { transformPosition(); }'] },
    {
      defines,
      chunks: [
        clampedDepth,
        `
uniform sampler2D uIds;
uniform vec2 uOrigin;
uniform vec4 uMask;
uniform vec4 uMatch;
#ifdef LAYER_DEPTH
uniform sampler2D uLayerDepth;
uniform float uDepthTolerance;
#endif
#if defined(CLAMP_DEPTH) || defined(CLIP_TEST)
uniform bool uClampedOnly;
#endif
out vec4 fragColor;
void main() {
#ifdef LAYER_DEPTH
  // Before any discard: derivatives are undefined in non-uniform control flow.
  float depthStep = fwidth(fragmentDepth());
#endif
#if defined(CLAMP_DEPTH) || defined(CLIP_TEST)
  // Second pass for a cut primitive: only what the near/far plane would have clipped.
  if (uClampedOnly && abs(vClipZW.x) <= vClipZW.y) discard;
#endif
  ivec2 texel = ivec2(gl_FragCoord.xy - uOrigin);
  vec4 id = texelFetch(uIds, texel, 0) * 255.0;
  if (any(greaterThan(abs(id - uMatch) * uMask, vec4(0.5)))) discard;
#ifdef LAYER_DEPTH
  // Layered transfer: of a concave primitive's several faces at this pixel, keep the tested layer's.
  // The layer was recorded by the clamping program, this pass may be the exact one whose
  // geometry the near plane clipped: at grazing faces the two depths differ by far more
  // than 2^-20, so the tolerance grows with the face's depth step per pixel.
  // Clamped to the depth range: under native EXT_depth_clamp (Chromium) gl_FragCoord.z in
  // front of the near plane is not clamped, while the recorded layer depth is.
  float depth = clamp(fragmentDepth(), min(uDepthRange.x, uDepthRange.y), max(uDepthRange.x, uDepthRange.y));
  if (abs(depth - texelFetch(uLayerDepth, texel, 0).r) > uDepthTolerance + depthStep) discard;
#endif
  writeClampedDepth();
  fragColor = vec4(0.0);
}`,
      ],
    },
  );
}

const quadSources = composeProgram(
  'csg-quad',
  {
    chunks: [
      `
uniform float uDepth;
void main() {
  vec2 corner = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
  gl_Position = vec4(corner, uDepth, 1.0);
}`,
    ],
  },
  {
    chunks: [
      `
uniform vec4 uColor;
out vec4 fragColor;
void main() { fragColor = uColor; }`,
    ],
  },
);

// One point per texel of the counted rectangle, all landing on the one pixel of a 1×1
// target at depth 1 − count: the less-than depth test keeps the maximum.
const reduceSources = composeProgram(
  'csg-reduce',
  {
    chunks: [
      `
uniform sampler2D uCounts;
uniform vec4 uRect;
out float vCount;
void main() {
  ivec4 rect = ivec4(uRect);
  ivec2 texel = rect.xy + ivec2(gl_VertexID % rect.z, gl_VertexID / rect.z);
  vCount = texelFetch(uCounts, texel, 0).r;
  gl_Position = vec4(0.0, 0.0, 1.0 - 2.0 * vCount, 1.0);
  gl_PointSize = 1.0;
}`,
    ],
  },
  {
    chunks: [
      `
in float vCount;
out vec4 fragColor;
void main() { fragColor = vec4(vCount, 0.0, 0.0, 1.0); }`,
    ],
  },
);

/** Side of the blocks {@link CSGPrograms.blockMax} reduces. */
export const reductionBlock = 16;

const blockMaxSources = composeProgram(
  'csg-block-max',
  {
    chunks: [
      `
void main() {
  gl_Position = vec4(vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0, 0.0, 1.0);
}`,
    ],
  },
  {
    chunks: [
      `
uniform sampler2D uCounts;
uniform vec4 uRect;
uniform vec4 uChannel;
out vec4 fragColor;
void main() {
  ivec4 rect = ivec4(uRect);
  ivec2 origin = rect.xy + ivec2(gl_FragCoord.xy) * ${reductionBlock};
  ivec2 end = min(origin + ${reductionBlock}, rect.xy + rect.zw);
  float m = 0.0;
  for (int y = origin.y; y < end.y; y++)
    for (int x = origin.x; x < end.x; x++) m = max(m, dot(texelFetch(uCounts, ivec2(x, y), 0), uChannel));
  fragColor = vec4(m, 0.0, 0.0, 1.0);
}`,
    ],
  },
);

const cache = new WeakMap<ResourceOwner, { epoch: number; byClamp: Map<boolean, CSGPrograms> }>();

const accumulateSources = composeProgram(
  'csg-accumulate',
  {
    chunks: [
      `
void main() {
  gl_Position = vec4(vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0, 0.0, 1.0);
}`,
    ],
  },
  {
    chunks: [
      `
uniform sampler2D uIds;
uniform sampler2D uLayerDepth;
out vec4 fragColor;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  vec4 id = texelFetch(uIds, texel, 0);
  if (all(lessThan(id.rgb, vec3(0.5 / 255.0)))) discard;
  gl_FragDepth = texelFetch(uLayerDepth, texel, 0).r;
  fragColor = vec4(id.rgb, 0.0);
}`,
    ],
  },
);

/** The programs for `owner`, compiled once per context and clamp mode. */
export function csgPrograms(owner: ResourceOwner, clampDepth: boolean): CSGPrograms {
  let entry = cache.get(owner);
  if (!entry || entry.epoch !== owner.epoch) {
    entry = { epoch: owner.epoch, byClamp: new Map() };
    cache.set(owner, entry);
  }
  let programs = entry.byClamp.get(clampDepth);
  if (!programs?.surface.alive) {
    const s = surfaceSources(clampDepth);
    const t = transferSources(clampDepth, false, false);
    // Compiled on first use: the layer-depth test only for layered Goldfeather, the outside pass only for
    // contexts with EXT_depth_clamp that see a cut primitive.
    const lazy = new Map<string, GpuProgram>();
    const transferVariant = (clipTest: boolean, layerDepth: boolean) => {
      const sources = transferSources(clampDepth && !clipTest, clipTest, layerDepth);
      let program = lazy.get(sources.key);
      if (!program?.alive) {
        program = new GpuProgram(owner, sources.vertex, sources.fragment, sources.key);
        lazy.set(sources.key, program);
      }
      return program;
    };
    let behind: GpuProgram | undefined;
    programs = {
      surface: new GpuProgram(owner, s.vertex, s.fragment, s.key),
      quad: new GpuProgram(owner, quadSources.vertex, quadSources.fragment, quadSources.key),
      transfer: new GpuProgram(owner, t.vertex, t.fragment, t.key),
      get transferLayer() {
        return transferVariant(false, true);
      },
      get transferOutside() {
        return transferVariant(true, false);
      },
      get transferOutsideLayer() {
        return transferVariant(true, true);
      },
      // Compiled on first use: only transparent CSG peels inner layers.
      get surfaceBehind() {
        if (!behind?.alive) {
          const b = surfaceSources(clampDepth, true);
          behind = new GpuProgram(owner, b.vertex, b.fragment, b.key);
        }
        return behind;
      },
      accumulate: new GpuProgram(owner, accumulateSources.vertex, accumulateSources.fragment, accumulateSources.key),
      reduce: new GpuProgram(owner, reduceSources.vertex, reduceSources.fragment, reduceSources.key),
      blockMax: new GpuProgram(owner, blockMaxSources.vertex, blockMaxSources.fragment, blockMaxSources.key),
    };
    entry.byClamp.set(clampDepth, programs);
  }
  return programs;
}
