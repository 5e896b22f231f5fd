/**
 * Parity counting, shared by both Goldfeather variants: for up to eight
 * primitives at once, each stencil bit is inverted by every surface of its primitive
 * behind the depth in the offscreen buffer, so an odd count means "inside".
 */
import type { CSGFrame } from './csg-frame.js';
import type { Primitive } from './primitive.js';

/** The stencil buffer holds eight parities at once; more need an intermediate kill. */
export const parityBits = 8;

/** What a batch's stencil bits read for a point inside the partial product: `(stencil & used) == expected`. */
export interface ParityBatch {
  /** The bits an intersection needs set (inside) and a subtraction clear (outside). */
  readonly expected: number;
  /** The bits this batch wrote. */
  readonly used: number;
}

/** Counts the parities of `batch` (at most {@link parityBits} primitives) into the stencil bits 0…n−1. */
export function countParity(
  frame: CSGFrame,
  batch: readonly Primitive[],
  stats: { parityPasses: number },
): ParityBatch {
  let expected = 0;
  batch.forEach((q, bit) => {
    frame.state.push({
      depth: { test: true, func: 'greater', write: false },
      colorMask: [false, false, false, false],
      cull: { enabled: false },
      stencil: { test: true, func: ['always', 0, 0xff], op: ['keep', 'keep', 'invert'], writeMask: 1 << bit },
    });
    frame.drawSurface(q, [0, 0, 0, 0]);
    frame.state.pop();
    stats.parityPasses++;
    // Odd parity behind the surface = inside q: required for intersected, forbidden for subtracted q.
    if (q.operation === 'intersection') expected |= 1 << bit;
  });
  return { expected, used: (1 << batch.length) - 1 };
}

/**
 * Parity for inner depth layers, whose surfaces may be any face of any
 * primitive, its own included. A point on a primitive's own surface must count as
 * inside an intersected primitive and outside a subtracted one (it lies on the
 * product's boundary exactly when the other primitives allow it), whichever way the
 * face points. So the face the point lies on is counted when it is an intersected
 * primitive's back face or a subtracted primitive's front face (depth test GEQUAL for
 * those faces, GREATER for the others): then the crossings counted behind the point
 * are odd for the intersected and even for the subtracted primitive. Other
 * primitives' faces meet the point's depth exactly only where surfaces coincide.
 */
export function countParityOnSurfaces(
  frame: CSGFrame,
  batch: readonly Primitive[],
  stats: { parityPasses: number },
): ParityBatch {
  let expected = 0;
  batch.forEach((q, bit) => {
    const intersected = q.operation === 'intersection';
    for (const face of ['front', 'back'] as const) {
      const ownCounts = intersected === (face === 'back');
      frame.state.push({
        depth: { test: true, func: ownCounts ? 'gequal' : 'greater', write: false },
        colorMask: [false, false, false, false],
        cull: { enabled: true, face: face === 'front' ? 'back' : 'front' },
        stencil: { test: true, func: ['always', 0, 0xff], op: ['keep', 'keep', 'invert'], writeMask: 1 << bit },
      });
      frame.drawSurface(q, [0, 0, 0, 0]);
      frame.state.pop();
    }
    stats.parityPasses++;
    if (intersected) expected |= 1 << bit;
  });
  return { expected, used: (1 << batch.length) - 1 };
}
