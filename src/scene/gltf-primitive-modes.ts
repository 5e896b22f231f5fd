/**
 * glTF primitive modes as effectgraph meshes, exactly. Triangle strips and fans become
 * triangle lists: the triangles the specification's formulas give (glTF 2.0, section
 * 3.7.2.1), in the winding it defines, without the degenerate ones strips use to
 * restart (they draw nothing). Line strips and loops become segment lists of the same
 * segments; points and line lists stay as they are.
 */
import { GLTFImportError } from './gltf-errors.js';
import type { MeshPrimitive } from './mesh.js';

/** glTF primitive modes by number, for messages. */
const MODE_NAMES = ['POINTS', 'LINES', 'LINE_LOOP', 'LINE_STRIP', 'TRIANGLES', 'TRIANGLE_STRIP', 'TRIANGLE_FAN'];
const POINTS = 0;
const LINES = 1;
const LINE_LOOP = 2;
const LINE_STRIP = 3;
/** The modes that draw triangles. */
export const TRIANGLES = 4;
const TRIANGLE_STRIP = 5;
const TRIANGLE_FAN = 6;

/** What a mesh of glTF `mode` draws; an unknown mode is refused naming the primitive. */
export function primitiveOfMode(mode: number, subject: string): MeshPrimitive {
  if (mode === TRIANGLES || mode === TRIANGLE_STRIP || mode === TRIANGLE_FAN) return 'triangles';
  if (mode === LINES || mode === LINE_LOOP || mode === LINE_STRIP) return 'lines';
  if (mode === POINTS) return 'points';
  throw new GLTFImportError(subject, `has mode ${mode}; glTF 2.0 defines modes 0 to 6 (${MODE_NAMES.join(', ')})`);
}

/** The name of glTF `mode`, for messages. */
export function modeName(mode: number): string {
  return MODE_NAMES[mode] ?? `mode ${mode}`;
}

/**
 * The list indices (triangles, segments or points) of a primitive of `mode` whose
 * vertices are taken in the order of `indices` (or 0, 1, 2… without). A list comes back
 * as it is.
 */
export function listIndices(
  mode: number,
  indices: Uint16Array | Uint32Array | undefined,
  vertexCount: number,
): Uint16Array | Uint32Array | undefined {
  if (mode === TRIANGLES || mode === LINES || mode === POINTS) return indices;
  const n = indices ? indices.length : vertexCount;
  const at = (i: number) => (indices ? indices[i]! : i);
  const out: number[] = [];
  if (mode === LINE_STRIP || mode === LINE_LOOP) {
    for (let i = 0; i + 1 < n; i++) out.push(at(i), at(i + 1));
    // A loop's closing segment, from the last vertex back to the first.
    if (mode === LINE_LOOP && n > 2) out.push(at(n - 1), at(0));
  } else {
    const push = (a: number, b: number, c: number) => {
      if (a !== b && b !== c && a !== c) out.push(a, b, c);
    };
    for (let i = 0; i + 2 < n; i++) {
      if (mode === TRIANGLE_STRIP) push(at(i), at(i + 1 + (i % 2)), at(i + 2 - (i % 2)));
      else push(at(i + 1), at(i + 2), at(0));
    }
  }
  return vertexCount > 0xffff ? Uint32Array.from(out) : Uint16Array.from(out);
}
