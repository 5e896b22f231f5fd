/**
 * The program that poses a deforming mesh once a frame: the deformation chunk every
 * mesh program shares, applied to each vertex once (drawn as points, rasterizing
 * nothing), its outputs captured by transform feedback into posed vertex buffers that
 * every pass of the frame then draws with its plain program. Normals and tangents are
 * written as deformed, not normalised, so that a plain program reading them computes
 * what the deforming program computes. The outputs are the columns of one varying
 * (position, normal, tangent, and for an outlined shape the welded normals its outlines
 * are pushed out along; a vec4 each), so they land interleaved in one buffer.
 */
import { composeProgram, type ComposedProgram } from './composer.js';
import { type DeformFeatures, deformChunk, deformDefines, deformKey } from './chunks/deform-vertex.js';

/** The columns a posing program writes, in order: position, normal, tangent, outline normal. */
function columnsOf(streams: PosedStreams): string[] {
  const columns = ['p'];
  // Tangents sit in the third column, so a mesh with tangents keeps the normal's column even without normals.
  if (streams.normals || streams.tangents) columns.push('n');
  if (streams.tangents) columns.push('t');
  if (streams.outlineNormals) columns.push('w');
  return columns;
}

function vertexSource(streams: PosedStreams): string {
  const columns = columnsOf(streams);
  const type = columns.length === 1 ? 'vec4' : `mat${columns.length}x4`;
  return /* glsl */ `
layout(location = 0) in vec3 position;
#ifdef POSE_NORMALS
layout(location = 1) in vec3 normal;
#endif
#ifdef POSE_TANGENTS
layout(location = 3) in vec4 tangent;
#endif
#ifdef POSE_OUTLINE_NORMALS
// The welded normals outlines are pushed out along (read at the uv location, which posing leaves free).
layout(location = 2) in vec3 outlineNormal;
#endif
out ${type} posedVertex;

void main() {
  beginDeform();
  vec4 p = vec4(deformPosition(position), 0.0);
#ifdef POSE_NORMALS
  vec4 n = vec4(deformNormal(normal), 0.0);
#else
  vec4 n = vec4(0.0);
#endif
#ifdef POSE_TANGENTS
  vec4 t = vec4(deformTangent(tangent.xyz), tangent.w);
#endif
#ifdef POSE_OUTLINE_NORMALS
  vec4 w = vec4(deformNormal(outlineNormal), 0.0);
#endif
  posedVertex = ${type}(${columns.join(', ')});
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
`;
}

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
  /** Whether it deforms and writes the welded normals of the shape's outlines, last. */
  readonly outlineNormals?: boolean;
}

/** The name of the one varying a posing program captures. */
export const POSED_VARYING = 'posedVertex';

/** Bytes per vertex of a posed buffer: a vec4 for the position, and one each for the normal, tangent and outline normal where written. */
export function posedStride(streams: PosedStreams): number {
  return 16 * columnsOf(streams).length;
}

/** Byte offset of the outline normals in a posed vertex that holds them: the last vec4. */
export function posedOutlineNormalOffset(streams: PosedStreams): number {
  return posedStride(streams) - 16;
}

/** The cache key of the posing program of a deformation and the streams it writes. */
export function posedVertexProgramKey(deform: DeformFeatures, streams: PosedStreams): string {
  return `posed-vertex${deformKey(deform)}${streams.normals ? ':n' : ''}${streams.tangents ? ':t' : ''}${streams.outlineNormals ? ':o' : ''}`;
}

/** Composes the posing program of a deformation and the streams it writes. */
export function composePosedVertexProgram(deform: DeformFeatures, streams: PosedStreams): ComposedProgram {
  const defines = {
    POSE_NORMALS: streams.normals,
    POSE_TANGENTS: streams.tangents,
    POSE_OUTLINE_NORMALS: streams.outlineNormals === true,
    ...deformDefines(deform),
  };
  return composeProgram(
    posedVertexProgramKey(deform, streams),
    { defines, chunks: [deformChunk(deform), { name: 'posed-vertex', source: vertexSource(streams) }] },
    { defines, chunks: [{ name: 'posed-vertex-fragment', source: fragment }] },
  );
}
