import type { Primitive } from './primitive.js';

/**
 * Whether two primitives' bounding boxes may share a point in space. Subtracting one
 * convex primitive after another can only matter where they meet: the surface a
 * subtraction leaves lies on the subtracted primitive's back face, and a later
 * subtraction moves it only if that point lies inside the later primitive. So SCS needs
 * to order only chains of meeting primitives.
 *
 * b's box corners are taken into a's box space through clip space (a's inverse transform
 * after b's: the shared projection cancels), their bounding box tested against a's box,
 * and the same the other way round; either test failing proves the boxes disjoint. A
 * singular transform, or a primitive cut by the near or far plane (depth clamping moves its
 * faces onto the plane, where clamped faces of two disjoint primitives do meet), counts as
 * meeting everything.
 */
export function boxesMayMeet(a: BoxInSpace, b: BoxInSpace): boolean {
  if (!a.inverse || !b.inverse) return true;
  return (
    cornersMeetBox(a.inverse, b.clipCorners, a.primitive.bounds) &&
    cornersMeetBox(b.inverse, a.clipCorners, b.primitive.bounds)
  );
}

/** A primitive's box as {@link boxesMayMeet} tests it: its clip-space corners and its inverse transform. */
export interface BoxInSpace {
  readonly primitive: Primitive;
  /** The eight corners in clip space, x y z w each. */
  readonly clipCorners: Float64Array;
  /** Box space from clip space; undefined when the transform is singular or the primitive is cut by near or far. */
  readonly inverse?: Float64Array;
}

/** Prepares `p` for {@link boxesMayMeet}; `cut`: its box crosses the near or far plane. */
export function boxInSpace(p: Primitive, cut: boolean): BoxInSpace {
  const m = p.transform;
  const { min, max } = p.bounds;
  const clipCorners = new Float64Array(32);
  for (let c = 0; c < 8; c++) {
    const x = c & 1 ? max[0]! : min[0]!;
    const y = c & 2 ? max[1]! : min[1]!;
    const z = c & 4 ? max[2]! : min[2]!;
    for (let r = 0; r < 4; r++) clipCorners[c * 4 + r] = m[r]! * x + m[4 + r]! * y + m[8 + r]! * z + m[12 + r]!;
  }
  const inverse = cut ? undefined : invert(m);
  return { primitive: p, clipCorners, ...(inverse ? { inverse } : {}) };
}

function cornersMeetBox(
  inverse: Float64Array,
  clipCorners: Float64Array,
  box: { readonly min: ArrayLike<number>; readonly max: ArrayLike<number> },
): boolean {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let c = 0; c < 8; c++) {
    const [x, y, z, w] = [
      clipCorners[c * 4]!,
      clipCorners[c * 4 + 1]!,
      clipCorners[c * 4 + 2]!,
      clipCorners[c * 4 + 3]!,
    ];
    const hw = inverse[3]! * x + inverse[7]! * y + inverse[11]! * z + inverse[15]! * w;
    // Both transforms share the projection, so this is an affine map and w stays 1 up to rounding.
    if (!(Math.abs(hw) > 1e-12)) return true;
    for (let r = 0; r < 3; r++) {
      const v = (inverse[r]! * x + inverse[4 + r]! * y + inverse[8 + r]! * z + inverse[12 + r]! * w) / hw;
      lo[r] = Math.min(lo[r]!, v);
      hi[r] = Math.max(hi[r]!, v);
    }
  }
  for (let r = 0; r < 3; r++) {
    // A relative margin for the float32 matrices' rounding: boxes that touch count as meeting.
    const margin = 1e-4 * (box.max[r]! - box.min[r]! + hi[r]! - lo[r]!);
    if (hi[r]! < box.min[r]! - margin || lo[r]! > box.max[r]! + margin) return false;
  }
  return true;
}

/** The inverse of a column-major 4×4 matrix, undefined when it is (nearly) singular. */
function invert(m: ArrayLike<number>): Float64Array | undefined {
  const a = Array.from({ length: 16 }, (_, i) => m[i]!);
  const inv = new Float64Array(16);
  inv[0] =
    a[5]! * a[10]! * a[15]! -
    a[5]! * a[11]! * a[14]! -
    a[9]! * a[6]! * a[15]! +
    a[9]! * a[7]! * a[14]! +
    a[13]! * a[6]! * a[11]! -
    a[13]! * a[7]! * a[10]!;
  inv[4] =
    -a[4]! * a[10]! * a[15]! +
    a[4]! * a[11]! * a[14]! +
    a[8]! * a[6]! * a[15]! -
    a[8]! * a[7]! * a[14]! -
    a[12]! * a[6]! * a[11]! +
    a[12]! * a[7]! * a[10]!;
  inv[8] =
    a[4]! * a[9]! * a[15]! -
    a[4]! * a[11]! * a[13]! -
    a[8]! * a[5]! * a[15]! +
    a[8]! * a[7]! * a[13]! +
    a[12]! * a[5]! * a[11]! -
    a[12]! * a[7]! * a[9]!;
  inv[12] =
    -a[4]! * a[9]! * a[14]! +
    a[4]! * a[10]! * a[13]! +
    a[8]! * a[5]! * a[14]! -
    a[8]! * a[6]! * a[13]! -
    a[12]! * a[5]! * a[10]! +
    a[12]! * a[6]! * a[9]!;
  inv[1] =
    -a[1]! * a[10]! * a[15]! +
    a[1]! * a[11]! * a[14]! +
    a[9]! * a[2]! * a[15]! -
    a[9]! * a[3]! * a[14]! -
    a[13]! * a[2]! * a[11]! +
    a[13]! * a[3]! * a[10]!;
  inv[5] =
    a[0]! * a[10]! * a[15]! -
    a[0]! * a[11]! * a[14]! -
    a[8]! * a[2]! * a[15]! +
    a[8]! * a[3]! * a[14]! +
    a[12]! * a[2]! * a[11]! -
    a[12]! * a[3]! * a[10]!;
  inv[9] =
    -a[0]! * a[9]! * a[15]! +
    a[0]! * a[11]! * a[13]! +
    a[8]! * a[1]! * a[15]! -
    a[8]! * a[3]! * a[13]! -
    a[12]! * a[1]! * a[11]! +
    a[12]! * a[3]! * a[9]!;
  inv[13] =
    a[0]! * a[9]! * a[14]! -
    a[0]! * a[10]! * a[13]! -
    a[8]! * a[1]! * a[14]! +
    a[8]! * a[2]! * a[13]! +
    a[12]! * a[1]! * a[10]! -
    a[12]! * a[2]! * a[9]!;
  inv[2] =
    a[1]! * a[6]! * a[15]! -
    a[1]! * a[7]! * a[14]! -
    a[5]! * a[2]! * a[15]! +
    a[5]! * a[3]! * a[14]! +
    a[13]! * a[2]! * a[7]! -
    a[13]! * a[3]! * a[6]!;
  inv[6] =
    -a[0]! * a[6]! * a[15]! +
    a[0]! * a[7]! * a[14]! +
    a[4]! * a[2]! * a[15]! -
    a[4]! * a[3]! * a[14]! -
    a[12]! * a[2]! * a[7]! +
    a[12]! * a[3]! * a[6]!;
  inv[10] =
    a[0]! * a[5]! * a[15]! -
    a[0]! * a[7]! * a[13]! -
    a[4]! * a[1]! * a[15]! +
    a[4]! * a[3]! * a[13]! +
    a[12]! * a[1]! * a[7]! -
    a[12]! * a[3]! * a[5]!;
  inv[14] =
    -a[0]! * a[5]! * a[14]! +
    a[0]! * a[6]! * a[13]! +
    a[4]! * a[1]! * a[14]! -
    a[4]! * a[2]! * a[13]! -
    a[12]! * a[1]! * a[6]! +
    a[12]! * a[2]! * a[5]!;
  inv[3] =
    -a[1]! * a[6]! * a[11]! +
    a[1]! * a[7]! * a[10]! +
    a[5]! * a[2]! * a[11]! -
    a[5]! * a[3]! * a[10]! -
    a[9]! * a[2]! * a[7]! +
    a[9]! * a[3]! * a[6]!;
  inv[7] =
    a[0]! * a[6]! * a[11]! -
    a[0]! * a[7]! * a[10]! -
    a[4]! * a[2]! * a[11]! +
    a[4]! * a[3]! * a[10]! +
    a[8]! * a[2]! * a[7]! -
    a[8]! * a[3]! * a[6]!;
  inv[11] =
    -a[0]! * a[5]! * a[11]! +
    a[0]! * a[7]! * a[9]! +
    a[4]! * a[1]! * a[11]! -
    a[4]! * a[3]! * a[9]! -
    a[8]! * a[1]! * a[7]! +
    a[8]! * a[3]! * a[5]!;
  inv[15] =
    a[0]! * a[5]! * a[10]! -
    a[0]! * a[6]! * a[9]! -
    a[4]! * a[1]! * a[10]! +
    a[4]! * a[2]! * a[9]! +
    a[8]! * a[1]! * a[6]! -
    a[8]! * a[2]! * a[5]!;
  const det = a[0]! * inv[0]! + a[1]! * inv[4]! + a[2]! * inv[8]! + a[3]! * inv[12]!;
  if (!Number.isFinite(det) || Math.abs(det) < 1e-30) return undefined;
  for (let i = 0; i < 16; i++) inv[i] = inv[i]! / det;
  return inv;
}
