import { potentiallyVisibleCull, primitiveId, type CSGFrame } from './csg-frame.js';
import type { FragmentProbe } from './occlusion-probe.js';
import type { Primitive } from './primitive.js';
import { intersectRects, rectsOverlap } from './screen-bounds.js';

/** What one SCS run did. */
export interface SCSStats {
  /** Subtractions performed (length of the subtraction sequence actually run). */
  readonly subtractions: number;
  /** Length of the planned subtraction sequence. */
  readonly sequenceLength: number;
  /** Visibility transfers (always 1: one ID texture holds the whole product). */
  readonly transfers: number;
}

/**
 * The subtraction sequence of §7.2.2: `(P1 … Pn)` repeated, then `P1`. Without
 * knowledge of depth complexity it is repeated n − 1 times, which orders every
 * chain of dependent subtractions; with depth complexity k of the subtracted
 * primitives, k repetitions contain every chain of length ≤ k and suffice.
 */
export function subtractionSequence<T>(subtracted: readonly T[], depthComplexity?: number): T[] {
  const n = subtracted.length;
  if (n <= 1) return [...subtracted];
  const full = n - 1;
  const repeats = depthComplexity === undefined ? full : Math.max(1, Math.min(full, depthComplexity));
  const sequence: T[] = [];
  for (let r = 0; r < repeats; r++) sequence.push(...subtracted);
  if (depthComplexity === undefined || repeats === full) sequence.push(subtracted[0]!);
  return sequence;
}

// Stencil counts to 255; more intersected primitives are counted in batches.
const countLimit = 255;

/**
 * The SCS algorithm for convex primitives (§7.1.2) on the offscreen target:
 * (a) the farthest front face of the intersected primitives, (b) the subtraction
 * sequence, (c) a count of intersected back faces behind the result, which must
 * equal the number of intersected primitives. IDs record which primitive wrote each
 * pixel for the single visibility transfer (§7.2.1).
 *
 * Subtraction tests "is the current surface inside P" by parity behind it (odd
 * number of P's faces farther away) rather than by "front face in front, back face
 * behind", so a subtracted primitive around the camera, whose front faces are
 * behind the eye, still subtracts.
 */
export function renderSCS(frame: CSGFrame, primitives: readonly Primitive[], depthComplexity: number | undefined, probe?: FragmentProbe): SCSStats {
  const intersected = primitives.filter((p) => p.operation === 'intersection');
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  const productRect = intersectRects(intersected.map(rectOf), frame.viewport[2], frame.viewport[3]);
  if (intersected.length === 0 || productRect[2] === 0 || productRect[3] === 0) return { subtractions: 0, sequenceLength: 0, transfers: 0 };
  const subtracted = primitives.filter((p) => p.operation === 'subtraction' && rectsOverlap(rectOf(p), productRect));
  const idOf = new Map(primitives.map((p, i) => [p, primitiveId(i).map((b) => b / 255) as [number, number, number, number]]));

  frame.bindOffscreen();
  frame.state.push(frame.offscreenState(productRect));
  frame.clearIds();
  frame.clearDepthStencil(0, 0);

  // (a) Front of the intersection: the farthest front face (convexity). Greater-or-equal,
  // so front faces clamped onto the near plane (depth 0 = the cleared value) still count.
  frame.state.push({ depth: { test: true, func: 'gequal', write: true }, cull: { enabled: true, face: 'back' }, colorMask: [true, true, true, true], stencil: { test: false } });
  for (const q of intersected) frame.drawSurface(q, idOf.get(q)!);
  frame.state.pop();

  // (b) Subtraction sequence; a probe may end it after n unchanged subtractions in a row.
  const sequence = subtractionSequence(subtracted, depthComplexity);
  let subtractions = 0;
  let unchanged = 0;
  for (const p of sequence) {
    subtract(frame, p, idOf.get(p)!, probe, (changed) => { unchanged = changed === false ? unchanged + 1 : 0; });
    subtractions++;
    if (probe && unchanged >= subtracted.length) break;
  }

  // (c) Clip to the back faces: every intersected primitive must have its back face behind.
  for (let batch = 0; batch < intersected.length; batch += countLimit) {
    const qs = intersected.slice(batch, batch + countLimit);
    // The last subtraction leaves its parity bits behind.
    frame.clearStencil();
    frame.state.push({
      depth: { test: true, func: 'greater', write: false }, colorMask: [false, false, false, false], cull: { enabled: true, face: 'front' },
      stencil: { test: true, func: ['always', 0, 0xff], op: ['keep', 'keep', 'incr'], writeMask: 0xff },
    });
    for (const q of qs) frame.drawSurface(q, [0, 0, 0, 0]);
    frame.state.pop();
    frame.state.push({ depth: { test: false }, cull: { enabled: false }, colorMask: [true, true, true, true], stencil: { test: true, func: ['notequal', qs.length, 0xff], op: ['keep', 'keep', 'keep'] } });
    frame.drawQuad([0, 0, 0, 0]);
    frame.state.pop();
  }
  frame.state.pop();

  frame.transfer([...intersected, ...subtracted].map((primitive) => ({
    primitive, mask: [1, 1, 1, 0], match: primitiveId(primitives.indexOf(primitive)),
  })));
  return { subtractions, sequenceLength: sequence.length, transfers: 1 };
}

function subtract(frame: CSGFrame, p: Primitive, id: readonly [number, number, number, number], probe: FragmentProbe | undefined, report: (changed: boolean | undefined) => void): void {
  frame.clearStencil();
  // Parity of p's faces behind the current surface: odd = the surface is inside p.
  frame.state.push({
    depth: { test: true, func: 'greater', write: false }, colorMask: [false, false, false, false], cull: { enabled: false },
    stencil: { test: true, func: ['always', 0, 0xff], op: ['keep', 'keep', 'invert'], writeMask: 1 },
  });
  frame.drawSurface(p, [0, 0, 0, 0]);
  frame.state.pop();
  // Push the surface back to p's back face there.
  frame.state.push({
    depth: { test: true, func: 'greater', write: true }, colorMask: [true, true, true, true], cull: potentiallyVisibleCull(p),
    stencil: { test: true, func: ['equal', 1, 1], op: ['keep', 'keep', 'keep'] },
  });
  const draw = () => frame.drawSurface(p, id);
  if (probe) report(probe(draw));
  else draw();
  frame.state.pop();
}
