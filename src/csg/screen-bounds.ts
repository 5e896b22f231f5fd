import type { Primitive } from './primitive.js';

/** A pixel rectangle `[x, y, width, height]` relative to the CSG viewport. */
export type Rect = readonly [number, number, number, number];

/** A primitive's footprint in the CSG viewport, from its bounding box. */
export interface ScreenBounds {
  /** Pixel rectangle `[x, y, width, height]` relative to the viewport; may be empty. */
  readonly rect: Rect;
  /** Some of the box lies in front of the near plane (or behind the eye). */
  readonly crossesNear: boolean;
  /** Some of the box lies beyond the far plane. */
  readonly crossesFar: boolean;
}

/** Projects the eight box corners; a corner at or behind the eye makes the footprint the whole viewport. */
export function screenBounds(p: Primitive, width: number, height: number): ScreenBounds {
  const m = p.transform;
  const { min, max } = p.bounds;
  let x0 = Infinity,
    y0 = Infinity,
    x1 = -Infinity,
    y1 = -Infinity,
    z0 = Infinity,
    z1 = -Infinity;
  let behindEye = false;
  for (let c = 0; c < 8; c++) {
    const x = c & 1 ? max[0] : min[0];
    const y = c & 2 ? max[1] : min[1];
    const z = c & 4 ? max[2] : min[2];
    const cw = m[3]! * x + m[7]! * y + m[11]! * z + m[15]!;
    if (cw <= 1e-9) {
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
  if (behindEye) return { rect: [0, 0, width, height], crossesNear: true, crossesFar: z1 > 1 };
  // One pixel of margin: rasterisation covers pixel centres the rounded box might miss.
  const px0 = Math.max(0, Math.floor((x0 * 0.5 + 0.5) * width) - 1);
  const py0 = Math.max(0, Math.floor((y0 * 0.5 + 0.5) * height) - 1);
  const px1 = Math.min(width, Math.ceil((x1 * 0.5 + 0.5) * width) + 1);
  const py1 = Math.min(height, Math.ceil((y1 * 0.5 + 0.5) * height) + 1);
  return {
    rect: [px0, py0, Math.max(0, px1 - px0), Math.max(0, py1 - py0)],
    crossesNear: z0 < -1,
    crossesFar: z1 > 1,
  };
}

/** The common area of rectangles (where an intersection can be visible at all). */
export function intersectRects(
  rects: readonly Rect[],
  width: number,
  height: number,
): [number, number, number, number] {
  let x0 = 0,
    y0 = 0,
    x1 = width,
    y1 = height;
  for (const [x, y, w, h] of rects) {
    x0 = Math.max(x0, x);
    y0 = Math.max(y0, y);
    x1 = Math.min(x1, x + w);
    y1 = Math.min(y1, y + h);
  }
  return [x0, y0, Math.max(0, x1 - x0), Math.max(0, y1 - y0)];
}

/** Whether two pixel rectangles share a pixel. */
export function rectsOverlap(a: Rect, b: Rect): boolean {
  return a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3];
}
