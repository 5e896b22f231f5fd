import { parityBits } from './parity.js';
import type { PrimitiveBatch } from './primitive-batches.js';
import type { Primitive } from './primitive.js';
import { rectsOverlap, type Rect } from './screen-bounds.js';
import { subtractionSequence } from './scs.js';

/**
 * Draw-call estimates of the algorithms for one product, from the footprints alone
 * (before anything is drawn): what `auto` weighs. Draws are the unit because on the
 * measured backends a primitive draw costs far more than its fill inside the small
 * scissor boxes (bench/csg-bench.ts prints estimate and measured time side by side).
 */

/**
 * Per-primitive Goldfeather over `batches` of all primitives: each batch drawn twice
 * (test and transfer), each other primitive once per batch (and a member whose own
 * parity counts, `ownParity`), a kill pass per eight.
 */
export function goldfeatherDraws(
  primitives: readonly Primitive[],
  batches: readonly PrimitiveBatch[],
  footprint: (p: Primitive) => Rect,
  ownParity: (p: Primitive) => boolean,
): number {
  let draws = 0;
  for (const batch of batches) {
    const members = new Set(batch.members);
    const others =
      primitives.filter(
        (q) =>
          !members.has(q) && (q.operation === 'intersection' || batch.rects.some((r) => rectsOverlap(footprint(q), r))),
      ).length + batch.members.filter(ownParity).length;
    draws += 2 * batch.members.length + others + Math.ceil(others / parityBits);
  }
  return draws;
}

/** Layered Goldfeather with `layers` layers: per layer every candidate twice (layer and transfer), every primitive once for parity, a kill pass per eight. */
export function layeredDraws(primitives: number, candidates: number, layers: number): number {
  return layers * (2 * candidates + primitives + Math.ceil(primitives / parityBits));
}

/** SCS with the sequence planned for depth complexity `k` over the subtracted `batches`: two draws per subtracted member per entry. */
export function scsDraws(intersected: number, batches: readonly PrimitiveBatch[], k: number): number {
  const subtracted = batches.reduce((n, b) => n + b.members.length, 0);
  const entries = subtractionSequence(batches, k).reduce((n, b) => n + b.members.length, 0);
  return 2 * intersected + 2 * entries + Math.ceil(intersected / 255) + intersected + subtracted;
}
