/**
 * The program that poses a deforming mesh once a frame: the deformation chunk every
 * mesh program shares, applied to each vertex once (drawn as points, rasterizing
 * nothing), its outputs captured by transform feedback into posed vertex buffers that
 * every pass of the frame then draws with its plain program. Normals and tangents are
 * written as deformed, not normalised, so that a plain program reading them computes
 * what the deforming program computes. The outputs are the columns of one varying
 * (position, normal, tangent, a vec4 each), so they land interleaved in one buffer.
 */
import { composeProgram, type ComposedProgram } from './composer.js';
import { type DeformFeatures, deformChunk, deformDefines, deformKey } from './chunks/deform-vertex.js';

const vertex = /* glsl */ `
layout(location = 0) in vec3 position;
#ifdef POSE_NORMALS
layout(location = 1) in vec3 normal;
#endif
#ifdef POSE_TANGENTS
layout(location = 3) in vec4 tangent;
out mat3x4 posedVertex;
#elif defined(POSE_NORMALS)
out mat2x4 posedVertex;
#else
out vec4 posedVertex;
#endif

void main() {
  beginDeform();
  vec4 p = vec4(deformPosition(position), 0.0);
#ifdef POSE_NORMALS
  vec4 n = vec4(deformNormal(normal), 0.0);
#else
  vec4 n = vec4(0.0);
#endif
#ifdef POSE_TANGENTS
  posedVertex = mat3x4(p, n, vec4(deformTangent(tangent.xyz), tangent.w));
#elif defined(POSE_NORMALS)
  posedVertex = mat2x4(p, n);
#else
  posedVertex = p;
#endif
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
`;

const fragment = /* glsl */ `
out vec4 fragColor;
void main() {
  fragColor = vec4(0.0);
}
`;

/** Which streams a posing program writes beside the positions. */
export interface PosedStreams {
  /** Whether it deforms and writes the normals. */
  readonly normals: boolean;
  /** Whether it deforms and writes the tangents (their handedness kept). */
  readonly tangents: boolean;
}

/** The name of the one varying a posing program captures. */
export const POSED_VARYING = 'posedVertex';

/** Bytes per vertex of a posed buffer: a vec4 for the position, and one each for the normal and the tangent where written. */
export function posedStride(streams: PosedStreams): number {
  return 16 * (streams.tangents ? 3 : streams.normals ? 2 : 1);
}

/** The cache key of the posing program of a deformation and the streams it writes. */
export function posedVertexProgramKey(deform: DeformFeatures, streams: PosedStreams): string {
  return `posed-vertex${deformKey(deform)}${streams.normals ? ':n' : ''}${streams.tangents ? ':t' : ''}`;
}

/** Composes the posing program of a deformation and the streams it writes. */
export function composePosedVertexProgram(deform: DeformFeatures, streams: PosedStreams): ComposedProgram {
  const defines = { POSE_NORMALS: streams.normals, POSE_TANGENTS: streams.tangents, ...deformDefines(deform) };
  return composeProgram(
    posedVertexProgramKey(deform, streams),
    { defines, chunks: [deformChunk(deform), { name: 'posed-vertex', source: vertex }] },
    { defines, chunks: [{ name: 'posed-vertex-fragment', source: fragment }] },
  );
}
