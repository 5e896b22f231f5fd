/** Reading glTF accessors into the float arrays meshes are made of. */
import type { Accessor } from '@gltf-transform/core';
import { GLTFImportError } from './gltf-errors.js';

/**
 * The elements of `accessor` as floats, `size` per element (normalised integers are
 * decoded by the reader); throws naming `subject` and `semantic` when the accessor's
 * elements have another size.
 */
export function accessorFloats(accessor: Accessor, size: number, subject: string, semantic: string): Float32Array {
  if (accessor.getElementSize() !== size)
    throw new GLTFImportError(
      subject,
      `attribute ${semantic} has ${accessor.getType()} elements; expected ${size} components`,
    );
  const count = accessor.getCount();
  const out = new Float32Array(count * size);
  const element: number[] = new Array(size).fill(0);
  for (let i = 0; i < count; i++) out.set(accessor.getElement(i, element), i * size);
  return out;
}
