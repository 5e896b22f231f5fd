/**
 * The pixels a box can cover on screen, for scissoring the passes that draw it: the
 * rectangle of its eight projected corners, one pixel wider for rounding.
 */

/** Where a box lies on screen: see {@link projectBox}. */
export interface ProjectedBox {
  /** Pixels `[x, y, width, height]` of the viewport the box may cover; the whole viewport when a corner lies at or behind the eye. */
  readonly rect: readonly [number, number, number, number];
  /** Some corner lies at or behind the eye. */
  readonly behindEye: boolean;
  /** The corners' least and greatest normalised depth (over the corners in front of the eye). */
  readonly depthRange: readonly [number, number];
}

/**
 * Projects the box `min`–`max` by `clipFromBox` (column-major, box space to clip space)
 * into a `width` × `height` viewport. The rectangle's start is not clamped to the far
 * edges, and its size is never negative, so a box beside the viewport gives an empty one.
 */
export function projectBox(
  min: ArrayLike<number>,
  max: ArrayLike<number>,
  clipFromBox: ArrayLike<number>,
  width: number,
  height: number,
): ProjectedBox {
  const m = clipFromBox;
  let x0 = Infinity,
    y0 = Infinity,
    x1 = -Infinity,
    y1 = -Infinity,
    z0 = Infinity,
    z1 = -Infinity;
  let behindEye = false;
  for (let c = 0; c < 8; c++) {
    const x = c & 1 ? max[0]! : min[0]!;
    const y = c & 2 ? max[1]! : min[1]!;
    const z = c & 4 ? max[2]! : min[2]!;
    const cw = m[3]! * x + m[7]! * y + m[11]! * z + m[15]!;
    if (!(cw > 1e-9)) {
      behindEye = true;
      continue;
    }
    const nx = (m[0]! * x + m[4]! * y + m[8]! * z + m[12]!) / cw;
    const ny = (m[1]! * x + m[5]! * y + m[9]! * z + m[13]!) / cw;
    const nz = (m[2]! * x + m[6]! * y + m[10]! * z + m[14]!) / cw;
    x0 = Math.min(x0, nx);
    x1 = Math.max(x1, nx);
    y0 = Math.min(y0, ny);
    y1 = Math.max(y1, ny);
    z0 = Math.min(z0, nz);
    z1 = Math.max(z1, nz);
  }
  if (behindEye) return { rect: [0, 0, width, height], behindEye, depthRange: [z0, z1] };
  // One pixel of margin: rasterisation covers pixel centres the rounded box might miss.
  const px0 = Math.max(0, Math.floor((x0 * 0.5 + 0.5) * width) - 1);
  const py0 = Math.max(0, Math.floor((y0 * 0.5 + 0.5) * height) - 1);
  const px1 = Math.min(width, Math.ceil((x1 * 0.5 + 0.5) * width) + 1);
  const py1 = Math.min(height, Math.ceil((y1 * 0.5 + 0.5) * height) + 1);
  return {
    rect: [px0, py0, Math.max(0, px1 - px0), Math.max(0, py1 - py0)],
    behindEye,
    depthRange: [z0, z1],
  };
}
