import type { Primitive } from './primitive.js';
import { intersectRects, rectsOverlap, type Rect } from './screen-bounds.js';

/**
 * A primitive batch ("Primitivgruppen"): primitives whose footprints inside
 * the product's area do not overlap on screen, so none can influence another's
 * visibility and at every pixel at most one of them is present. Goldfeather tests a
 * batch's visibility like one primitive's (one parity pass per other primitive, one
 * ID channel), SCS subtracts a batch like one primitive.
 */
export interface PrimitiveBatch {
  readonly members: readonly Primitive[];
  /** The members' footprints clipped to the area, pairwise disjoint. */
  readonly rects: readonly Rect[];
  /** Bounding rectangle of the members' footprints: the scissor for the batch's passes. */
  readonly rect: Rect;
}

/**
 * The footprint optimisations that change schedules: primitive batches and
 * the footprints' depth-complexity bound. Always on; switched off only by
 * bench/csg-bench.ts to measure what they gain.
 */
export const footprintOptimisations = { batches: true, depthBound: true };

/**
 * Groups `primitives` into batches of non-overlapping footprints inside `area`:
 * first fit, largest footprint first (large footprints constrain most). Primitives
 * whose footprint misses the area are left out.
 */
export function primitiveBatches(
  primitives: readonly Primitive[],
  footprint: (p: Primitive) => Rect,
  area: Rect,
): PrimitiveBatch[] {
  const items = primitives
    .map((p, order) => ({ p, order, rect: intersectRects([footprint(p), area], area[0] + area[2], area[1] + area[3]) }))
    .filter((i) => i.rect[2] > 0 && i.rect[3] > 0)
    .sort((a, b) => b.rect[2] * b.rect[3] - a.rect[2] * a.rect[3] || a.order - b.order);
  const batches: { members: Primitive[]; rects: Rect[] }[] = [];
  for (const item of items) {
    const batch = footprintOptimisations.batches
      ? batches.find((b) => !b.rects.some((r) => rectsOverlap(r, item.rect)))
      : undefined;
    if (batch) {
      batch.members.push(item.p);
      batch.rects.push(item.rect);
    } else batches.push({ members: [item.p], rects: [item.rect] });
  }
  return batches.map((b) => ({ ...b, rect: boundingRect(b.rects) }));
}

/** The smallest rectangle holding all of `rects`. */
export function boundingRect(rects: readonly Rect[]): Rect {
  let x0 = Infinity,
    y0 = Infinity,
    x1 = -Infinity,
    y1 = -Infinity;
  for (const [x, y, w, h] of rects) {
    x0 = Math.min(x0, x);
    y0 = Math.min(y0, y);
    x1 = Math.max(x1, x + w);
    y1 = Math.max(y1, y + h);
  }
  return x1 > x0 && y1 > y0 ? [x0, y0, x1 - x0, y1 - y0] : [0, 0, 0, 0];
}

/**
 * The most footprints covering one pixel, each counted `weight` times (default 1): an
 * upper bound of the depth complexity, known before any drawing — a primitive of
 * convexity c has at most c potentially visible faces over a pixel, and only inside
 * its footprint. Sweep over left edges.
 */
export function footprintDepth(rects: readonly Rect[], weights?: readonly number[]): number {
  if (!footprintOptimisations.depthBound) return rects.reduce((n, _, i) => n + (weights?.[i] ?? 1), 0);
  let best = 0;
  for (const [x] of rects) {
    const events: [number, number][] = [];
    rects.forEach((r, i) => {
      if (r[0] <= x && x < r[0] + r[2] && r[2] > 0 && r[3] > 0)
        events.push([r[1], weights?.[i] ?? 1], [r[1] + r[3], -(weights?.[i] ?? 1)]);
    });
    events.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
    let depth = 0;
    for (const [, d] of events) {
      depth += d;
      best = Math.max(best, depth);
    }
  }
  return best;
}
