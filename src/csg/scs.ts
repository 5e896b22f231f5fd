import { potentiallyVisibleCull, primitiveId, type CSGFrame } from './csg-frame.js';
import { maxOverRect } from './depth-complexity.js';
import type { FragmentProbe, QueryPipeline } from './occlusion-probe.js';
import { boxesMayMeet, boxInSpace } from './box-overlap.js';
import type { LaggedIdReadbacks } from './lagged-readbacks.js';
import { footprintDepth, footprintOptimisations, primitiveBatches, type PrimitiveBatch } from './primitive-batches.js';
import type { Primitive } from './primitive.js';
import { intersectRects, rectsOverlap, type Rect } from './screen-bounds.js';

/** What one SCS run did. */
export interface SCSStats {
  /** Subtractions performed (length of the subtraction sequence actually run; one batch each). */
  readonly subtractions: number;
  /** Length of the planned subtraction sequence. */
  readonly sequenceLength: number;
  /** Batches of subtracted primitives with disjoint footprints. */
  readonly batches: number;
  /** The depth complexity the sequence was planned for: measured, or the footprints' bound. */
  readonly plannedDepthComplexity: number;
  /** Visibility transfers (always 1: one ID texture holds the whole product). */
  readonly transfers: number;
  /** Where the transfer's per-primitive boxes came from (CSGReport.transferBoxes). */
  readonly transferBoxes?: 'read-back' | 'earlier-frame' | 'none';
}

/**
 * The subtraction sequence: `(P1 … Pn)` repeated, then `P1`. Without
 * knowledge of depth complexity it is repeated n − 1 times, which orders every
 * chain of dependent subtractions; with depth complexity k of the subtracted
 * primitives, k repetitions contain every chain of length ≤ k and suffice (k ≥ n: the
 * full sequence).
 */
export function subtractionSequence<T>(subtracted: readonly T[], depthComplexity?: number): T[] {
  const n = subtracted.length;
  if (n <= 1) return [...subtracted];
  const full = n - 1;
  const repeats = depthComplexity === undefined ? full : Math.max(1, Math.min(full, depthComplexity));
  const sequence: T[] = [];
  for (let r = 0; r < repeats; r++) sequence.push(...subtracted);
  // n − 1 rounds contain every chain of n − 1 distinct primitives; a chain of all n needs P1 once more.
  if (depthComplexity === undefined || depthComplexity >= n) sequence.push(subtracted[0]!);
  return sequence;
}

/**
 * Where readbacks are round trips (browsers), from this many subtracted primitives on
 * the ID texture is read back before the transfer: about as costly as a few screen
 * passes, a transfer draw of a primitive that shows nowhere its whole footprint.
 */
const presentIdsReadFrom = 16;

/**
 * Same-frame queries pending before the sequence waits for the oldest: the rasteriser
 * works on these while the next subtractions are issued, and at most this many run
 * past the point where the queries would have ended the sequence (changing nothing).
 */
const queryLag = 2;

// Stencil counts to 255; more intersected primitives are counted in batches.
const countLimit = 255;

/**
 * The subtracted primitives of a product as SCS sees them: batches of disjoint
 * footprints inside the product's area and the depth complexity bound of
 * the footprints, known before drawing anything.
 */
export function scsBatches(
  frame: CSGFrame,
  primitives: readonly Primitive[],
): { batches: PrimitiveBatch[]; footprintDepth: number; productRect: readonly [number, number, number, number] } {
  const intersected = primitives.filter((p) => p.operation === 'intersection');
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  const productRect = intersectRects(intersected.map(rectOf), frame.viewport[2], frame.viewport[3]);
  if (intersected.length === 0) return { batches: [], footprintDepth: 0, productRect: [0, 0, 0, 0] };
  const batches = primitiveBatches(
    primitives.filter((p) => p.operation === 'subtraction'),
    rectOf,
    productRect,
  );
  return { batches, footprintDepth: chainBound(frame, batches), productRect };
}

/**
 * The longest chain of subtractions any pixel can need: the most footprints over one
 * pixel among subtracted primitives that meet in space, directly or through others
 * (connected by {@link boxesMayMeet}), since a later subtraction changes only a surface
 * an earlier one left on a primitive it meets. OpenCSG's Grid2D: 25 disjoint spheres, 1
 * instead of the footprints' 3 (rot0) or 6 (rot30).
 */
function chainBound(frame: CSGFrame, batches: readonly PrimitiveBatch[]): number {
  const rects = batches.flatMap((b) => b.rects);
  if (!footprintOptimisations.depthBound) return footprintDepth(rects);
  const members = batches.flatMap((b) => b.members);
  const boxes = members.map((p) => {
    const b = frame.bounds.get(p)!;
    return boxInSpace(p, b.crossesNear || b.crossesFar);
  });
  const parent = members.map((_, i) => i);
  const root = (i: number): number => {
    while (parent[i] !== i) i = parent[i] = parent[parent[i]!]!;
    return i;
  };
  for (let i = 0; i < members.length; i++)
    for (let j = i + 1; j < members.length; j++) {
      if (root(i) === root(j) || !rectsOverlap(rects[i]!, rects[j]!)) continue;
      if (boxesMayMeet(boxes[i]!, boxes[j]!)) parent[root(i)] = root(j);
    }
  const components = new Map<number, Rect[]>();
  for (let i = 0; i < rects.length; i++) {
    const key = root(i);
    components.set(key, [...(components.get(key) ?? []), rects[i]!]);
  }
  let bound = 0;
  for (const c of components.values()) bound = Math.max(bound, footprintDepth(c));
  return bound;
}

/**
 * The SCS algorithm for convex primitives on the offscreen target:
 * (a) the farthest front face of the intersected primitives, (b) the subtraction
 * sequence, (c) a count of intersected back faces behind the result, which must
 * equal the number of intersected primitives (counted in the ID texture's alpha byte, which the transfer
 * matches; in the stencil, with a kill pass, from 256 on). IDs record which primitive wrote each
 * pixel for the single visibility transfer.
 *
 * Subtraction tests "is the current surface inside P" as "P's back face behind it and
 * P's front face not behind it": one pass marks where a front face lies behind the
 * surface, the back-face pass pushes the surface back where no mark is set. A
 * subtracted primitive around the camera, whose front faces are behind the eye (or
 * clamped onto the near plane), marks nothing and still subtracts.
 *
 * The sequence runs over batches of subtracted primitives with disjoint footprints:
 * at any pixel at most one member of a batch is present, so a batch
 * subtracts like one primitive, and the sequence has b(b − 1) + 1 entries for b
 * batches instead of n(n − 1) + 1. Its repetitions are bounded by the depth
 * complexity: the measured one, else the most footprints over one pixel (a
 * convex primitive covers a pixel only inside its footprint, with one front face).
 * `prefix`, when given, is the number of subtractions to run (a schedule measured by
 * occlusion queries on identical input in an earlier frame). `endByReadback` ends the
 * sequence after the first whole round of batches that wrote no depth, seen by a
 * 1-pixel readback per round (a round that changes nothing is a fixed point of every
 * batch): for a depth complexity too large to count (stencil saturates at 255) where
 * no same-frame query answers. `lagged`, where a readback stalls the pipeline, holds this call's
 * frame-lagged readbacks of the ID texture (lagged-readbacks.ts).
 */
export function renderSCS(
  frame: CSGFrame,
  primitives: readonly Primitive[],
  depthComplexity: number | undefined,
  probe?: FragmentProbe | QueryPipeline,
  prefix?: number,
  endByReadback = false,
  lagged?: LaggedIdReadbacks,
): SCSStats {
  const intersected = primitives.filter((p) => p.operation === 'intersection');
  const { batches, footprintDepth: bound, productRect } = scsBatches(frame, primitives);
  const planned = Math.min(depthComplexity ?? bound, bound);
  if (intersected.length === 0 || productRect[2] === 0 || productRect[3] === 0) {
    return { subtractions: 0, sequenceLength: 0, batches: 0, plannedDepthComplexity: 0, transfers: 0 };
  }
  const subtracted = batches.flatMap((b) => b.members);
  const idOf = new Map(
    primitives.map((p, i) => [p, primitiveId(i).map((b) => b / 255) as [number, number, number, number]]),
  );

  frame.bindOffscreen();
  frame.state.push(frame.offscreenState(productRect));
  frame.clearIds();
  frame.clearDepthStencil(0, 0);

  // (a) Front of the intersection: the farthest front face (convexity). Greater-or-equal,
  // so front faces clamped onto the near plane (depth 0 = the cleared value) still count.
  frame.state.push({
    depth: { test: true, func: 'gequal', write: true },
    cull: { enabled: true, face: 'back' },
    colorMask: [true, true, true, true],
    stencil: { test: false },
  });
  for (const q of intersected) frame.drawSurface(q, idOf.get(q)!);
  frame.state.pop();

  // (b) Subtraction sequence; a probe may end it after b unchanged subtractions in a row.
  const sequence = subtractionSequence(batches, planned);
  const run = prefix === undefined ? sequence : sequence.slice(0, prefix);
  // The ID's alpha byte is no part of the ID (transfers match RGB): set by every depth write, it marks the round's changes.
  const subtractIds = endByReadback
    ? new Map([...idOf].map(([p, id]) => [p, [id[0], id[1], id[2], 1] as [number, number, number, number]]))
    : idOf;
  const fragmentProbe = typeof probe === 'function' ? probe : undefined;
  const pipeline = typeof probe === 'object' ? probe : undefined;
  let subtractions = 0;
  let unchanged = 0;
  for (const batch of run) {
    // Each subtraction marks in a stencil bit of its own; all eight are cleared together before one is used again
    // (a clear per subtraction cost the Cuberack's 600 small ones 1.11x of this).
    const bit = subtractions % 8;
    if (bit === 0 && subtractions > 0) frame.clearStencil();
    const draw = subtract(frame, batch, bit, subtractIds);
    if (pipeline) pipeline.run(draw);
    else if (fragmentProbe) unchanged = fragmentProbe(draw) === false ? unchanged + 1 : 0;
    else draw();
    frame.state.pop();
    subtractions++;
    if (pipeline) for (const changed of pipeline.answers(queryLag)) unchanged = changed ? 0 : unchanged + 1;
    if (probe && unchanged >= batches.length) break;
    if (endByReadback && subtractions % batches.length === 0 && subtractions < run.length) {
      const changed = maxOverRect(frame, productRect, 'alpha') > 0;
      frame.bindOffscreen();
      if (!changed) break;
      frame.state.push({ colorMask: [false, false, false, true] });
      frame.gl.clearBufferfv(frame.gl.COLOR, 0, new Float32Array([0, 0, 0, 0]));
      frame.state.pop();
    }
  }

  pipeline?.dispose();

  // (c) Clip to the back faces: every intersected primitive must have its back face behind.
  const countInAlpha = intersected.length <= countLimit;
  if (countInAlpha) {
    // Counted in the ID's alpha byte, which the transfer then matches: no stencil clear and no kill pass.
    if (endByReadback) {
      frame.state.push({ colorMask: [false, false, false, true] });
      frame.gl.clearBufferfv(frame.gl.COLOR, 0, new Float32Array([0, 0, 0, 0]));
      frame.state.pop();
    }
    frame.state.push({
      depth: { test: true, func: 'greater', write: false },
      colorMask: [false, false, false, true],
      cull: { enabled: true, face: 'front' },
      stencil: { test: false },
      blend: { enabled: true, equation: ['add', 'add'], func: ['one', 'one', 'one', 'one'] },
    });
    for (const q of intersected) frame.drawSurface(q, [0, 0, 0, 1 / 255]);
    frame.state.pop();
  }
  for (let batch = 0; !countInAlpha && batch < intersected.length; batch += countLimit) {
    const qs = intersected.slice(batch, batch + countLimit);
    // Counts start at zero (the last subtraction leaves its marks, an earlier batch of counts its counts).
    frame.clearStencil();
    frame.state.push({
      depth: { test: true, func: 'greater', write: false },
      colorMask: [false, false, false, false],
      cull: { enabled: true, face: 'front' },
      stencil: { test: true, func: ['always', 0, 0xff], op: ['keep', 'keep', 'incr'], writeMask: 0xff },
    });
    for (const q of qs) frame.drawSurface(q, [0, 0, 0, 0]);
    frame.state.pop();
    frame.state.push({
      depth: { test: false },
      cull: { enabled: false },
      colorMask: [true, true, true, true],
      stencil: { test: true, func: ['notequal', qs.length, 0xff], op: ['keep', 'keep', 'keep'] },
    });
    frame.drawQuad([0, 0, 0, 0]);
    frame.state.pop();
  }
  frame.state.pop();

  // The ID texture is read back before the transfer: it draws only the primitives named there (OpenCSG's Cuberack: 35
  // of 344), each inside the box of its texels (Basic, Widget, Pipe: 0.85-0.92x the CPU time of drawing each over its
  // whole footprint). Where a readback stalls nothing a same-frame query would not (headless-gl) for every product;
  // elsewhere, a round trip to the GPU process, only for many subtracted primitives.
  // With `lagged` (browsers) the IDs come from an earlier identical call's copy, read without a stall; until it has
  // arrived, this call transfers as without it and copies the texture (or files its synchronous readback).
  const count = countInAlpha ? intersected.length : 0;
  const readBack = frame.capabilities.synchronousOcclusionQueries || subtracted.length >= presentIdsReadFrom;
  const readback = lagged?.earlier?.[0] ?? (readBack ? frame.idsIn(productRect, count) : undefined);
  const present = readback?.ids;
  if (lagged && !lagged.earlier) {
    if (readback) lagged.keep([readback]);
    else lagged.copy?.(productRect, count);
    lagged.file();
  }
  frame.transfer(
    [...intersected, ...subtracted].flatMap((primitive) => {
      const id = primitiveId(primitives.indexOf(primitive));
      const item = { primitive, mask: [1, 1, 1, 1], match: [...id.slice(0, 3), count] };
      if (!present) return [item];
      const box = present.get(primitives.indexOf(primitive) + 1);
      return box ? [{ ...item, box }] : [];
    }),
  );
  return {
    subtractions,
    sequenceLength: sequence.length,
    batches: batches.length,
    plannedDepthComplexity: planned,
    transfers: 1,
    transferBoxes: lagged?.earlier ? 'earlier-frame' : present ? 'read-back' : 'none',
  };
}

/**
 * One subtraction of `batch`: marks where a member's front face lies behind the surface,
 * and returns the draw that pushes the surface back (run by the caller, inside a query
 * where one ends the sequence). Leaves the batch's scissor box pushed for that draw.
 */
function subtract(
  frame: CSGFrame,
  batch: PrimitiveBatch,
  bit: number,
  idOf: ReadonlyMap<Primitive, readonly [number, number, number, number]>,
): () => void {
  frame.state.push({ scissor: { box: batch.rect } });
  // A convex member holds the surface point where its back face lies behind it and its front face does not (a
  // front face behind the eye or clamped onto the near plane is never behind it, so a camera inside still works).
  // Mark where a front face lies behind, in `bit` (clear): one face per member instead of the parity of both. The
  // push keeps the marks: SwiftShader covers a few pixels twice with back faces, and a push that unmarked would let
  // the second one through (2 px, 0.012 %, of OpenCSG's exact Cuberack in Chromium).
  frame.state.push({
    depth: { test: true, func: 'greater', write: false },
    colorMask: [false, false, false, false],
    cull: { enabled: true, face: 'back' },
    stencil: { test: true, func: ['always', 0xff, 0xff], op: ['keep', 'keep', 'replace'], writeMask: 1 << bit },
  });
  for (const p of batch.members) frame.drawSurface(p, [0, 0, 0, 0]);
  frame.state.pop();
  // Push the surface back to the member's back face where it lies behind and no mark is set.
  return () => {
    for (const p of batch.members) {
      frame.state.push({
        depth: { test: true, func: 'greater', write: true },
        colorMask: [true, true, true, true],
        cull: potentiallyVisibleCull(p),
        stencil: { test: true, func: ['equal', 0, 1 << bit], op: ['keep', 'keep', 'keep'] },
      });
      frame.drawSurface(p, idOf.get(p)!);
      frame.state.pop();
    }
  };
}
