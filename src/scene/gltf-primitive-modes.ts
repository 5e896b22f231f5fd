/**
 * glTF triangle strips and fans as triangle lists, exactly: the triangles the
 * specification's formulas give (glTF 2.0, section 3.7.2.1), in the winding it defines,
 * without the degenerate ones strips use to restart (they draw nothing).
 */
import { GLTFImportError } from './gltf-errors.js';

/** glTF primitive modes by number, for messages. */
const MODE_NAMES = ['POINTS', 'LINES', 'LINE_LOOP', 'LINE_STRIP', 'TRIANGLES', 'TRIANGLE_STRIP', 'TRIANGLE_FAN'];
/** The modes that draw triangles. */
export const TRIANGLES = 4;
const TRIANGLE_STRIP = 5;
const TRIANGLE_FAN = 6;

/** Refuses a mode that draws no triangles, naming the primitive and the mode. */
export function assertTriangleMode(mode: number, subject: string): void {
  if (mode === TRIANGLES || mode === TRIANGLE_STRIP || mode === TRIANGLE_FAN) return;
  throw new GLTFImportError(
    subject,
    `has mode ${mode} (${MODE_NAMES[mode] ?? 'unknown'}); effectgraph draws triangles only (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN): its shapes are surfaces, which shadows, mirrors, transparency and CSG need (a point or a line has no side to light, reflect or cut); export points and lines as thin triangles, or leave them out`,
  );
}

/**
 * The triangle-list indices of a primitive of `mode` whose vertices are taken in the
 * order of `indices` (or 0, 1, 2… without). A list comes back as it is.
 */
export function triangleListIndices(
  mode: number,
  indices: Uint16Array | Uint32Array | undefined,
  vertexCount: number,
): Uint16Array | Uint32Array | undefined {
  if (mode === TRIANGLES) return indices;
  const n = indices ? indices.length : vertexCount;
  const at = (i: number) => (indices ? indices[i]! : i);
  const out: number[] = [];
  const push = (a: number, b: number, c: number) => {
    if (a !== b && b !== c && a !== c) out.push(a, b, c);
  };
  for (let i = 0; i + 2 < n; i++) {
    if (mode === TRIANGLE_STRIP) push(at(i), at(i + 1 + (i % 2)), at(i + 2 - (i % 2)));
    else push(at(i + 1), at(i + 2), at(0));
  }
  return vertexCount > 0xffff ? Uint32Array.from(out) : Uint16Array.from(out);
}
