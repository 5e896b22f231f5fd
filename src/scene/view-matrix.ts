/**
 * View matrices from an eye and a direction, in float64 at any scale. gl-matrix's
 * `lookAt` takes a target point and returns the identity when the eye is within 1e-6
 * of it, so a scene a millionth of a unit across lost its camera, and a light placed
 * at 1e10 whose target was its position plus a unit direction (rounded in float32)
 * looked the wrong way.
 */
import { mat4, type ReadonlyVec3 } from 'gl-matrix';

/**
 * The world → view matrix of an eye at `eye` looking along `forward` (any non-zero
 * length) with `up` (not parallel to it) towards the top. View space is
 * right-handed, looking down −Z.
 */
export function viewMatrixAlong(eye: ReadonlyVec3, forward: ReadonlyVec3, up: ReadonlyVec3): mat4 {
  const back = unit(-forward[0]!, -forward[1]!, -forward[2]!);
  const side = unit(
    up[1]! * back[2] - up[2]! * back[1],
    up[2]! * back[0] - up[0]! * back[2],
    up[0]! * back[1] - up[1]! * back[0],
  );
  const top = [
    back[1] * side[2] - back[2] * side[1],
    back[2] * side[0] - back[0] * side[2],
    back[0] * side[1] - back[1] * side[0],
  ] as const;
  const along = (axis: readonly [number, number, number]) =>
    -(axis[0] * eye[0]! + axis[1] * eye[1]! + axis[2] * eye[2]!);
  // Column-major: the rotation's rows are the view's axes.
  return mat4.set(
    new Float64Array(16) as unknown as mat4,
    side[0],
    top[0],
    back[0],
    0,
    side[1],
    top[1],
    back[1],
    0,
    side[2],
    top[2],
    back[2],
    0,
    along(side),
    along(top),
    along(back),
    1,
  );
}

/** `(x, y, z)` scaled to length 1; `Math.hypot` neither overflows nor underflows where squaring would. */
function unit(x: number, y: number, z: number): [number, number, number] {
  const length = Math.hypot(x, y, z);
  return [x / length, y / length, z / length];
}
