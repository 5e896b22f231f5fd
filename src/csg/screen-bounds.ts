import { projectBox } from '../gl/scissor-box.js';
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
  const { rect, behindEye, depthRange } = projectBox(p.bounds.min, p.bounds.max, p.transform, width, height);
  return { rect, crossesNear: behindEye || depthRange[0] < -1, crossesFar: depthRange[1] > 1 };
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
