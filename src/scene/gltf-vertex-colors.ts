/**
 * glTF vertex colours (COLOR_0): linear RGB or RGBA, floats or normalised integers,
 * as effectgraph's linear RGBA per vertex, which multiplies the base colour as glTF says.
 */
import type { Accessor } from '@gltf-transform/core';
import { GLTFImportError } from './gltf-errors.js';

/** COLOR_0 as 4 floats per vertex (alpha 1 where the file gives RGB). */
export function vertexColors(accessor: Accessor, subject: string): Float32Array {
  const size = accessor.getElementSize();
  if (size !== 3 && size !== 4)
    throw new GLTFImportError(subject, `attribute COLOR_0 has ${accessor.getType()} elements; expected VEC3 or VEC4`);
  const count = accessor.getCount();
  const out = new Float32Array(count * 4);
  const element: number[] = new Array(size).fill(0);
  for (let i = 0; i < count; i++) {
    // The reader decodes normalised integers into [0, 1].
    accessor.getElement(i, element);
    out[4 * i] = element[0]!;
    out[4 * i + 1] = element[1]!;
    out[4 * i + 2] = element[2]!;
    out[4 * i + 3] = size === 4 ? element[3]! : 1;
  }
  return out;
}
