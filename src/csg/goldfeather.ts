import { channelMask, potentiallyVisibleCull, type CSGFrame } from './csg-frame.js';
import { countParity, parityBits } from './parity.js';
import { primitiveBatches, type PrimitiveBatch } from './primitive-batches.js';
import type { Primitive } from './primitive.js';
import { intersectRects, rectsOverlap, type Rect } from './screen-bounds.js';

/** What one Goldfeather run did. */
export interface GoldfeatherStats {
  /** Primitives whose visibility was tested. */
  readonly tested: number;
  /** Primitive batches tested: primitives with disjoint footprints are tested together. */
  readonly batches: number;
  /** Parity passes (one draw of another primitive each). */
  readonly parityPasses: number;
  /** Visibility transfers into the caller's framebuffer (one per four batches). */
  readonly transfers: number;
}

/**
 * Goldfeather's algorithm for convex primitives: each primitive's potentially
 * visible faces go into the empty offscreen depth buffer, every other primitive
 * flips one stencil parity bit per face *behind* that surface, and where a parity
 * says "outside an intersected" or "inside a subtracted" primitive the visibility
 * bit is cleared. Counting behind the surface instead of in front makes parity
 * independent of the near plane and of a camera inside a primitive: a ray from the
 * surface to infinity crosses a closed solid an odd number of times exactly when the
 * surface point is inside it.
 *
 * Primitives whose footprints do not overlap are tested as one batch: none
 * can hide another, so their parities against each other are not needed, and the
 * others' parities are counted once for the whole batch. Four batches share one RGBA
 * ID texture, one channel each, so one transfer serves four.
 */
export function renderGoldfeather(frame: CSGFrame, primitives: readonly Primitive[]): GoldfeatherStats {
  const intersected = primitives.filter((p) => p.operation === 'intersection');
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  // Visible parts lie where all intersected primitives overlap on screen (§7.2.3).
  const productRect = intersectRects(intersected.map(rectOf), frame.viewport[2], frame.viewport[3]);
  const stats = { tested: 0, batches: 0, parityPasses: 0, transfers: 0 };
  if (intersected.length === 0 || productRect[2] === 0 || productRect[3] === 0) return stats;

  const batches = primitiveBatches(primitives, rectOf, productRect);
  for (let start = 0; start < batches.length; start += 4) {
    const group = batches.slice(start, start + 4);
    frame.bindOffscreen();
    frame.state.push(frame.offscreenState(productRect));
    frame.clearIds();
    group.forEach((batch, channel) => {
      testVisibility(frame, batch, channel, primitives, stats);
      stats.tested += batch.members.length;
      stats.batches++;
    });
    frame.state.pop();
    frame.transfer(
      group.flatMap((batch, channel) =>
        batch.members.map((primitive) => ({
          primitive,
          mask: channelMask(channel).map(Number),
          match: channelMask(channel).map((on) => (on ? 255 : 0)),
        })),
      ),
    );
    stats.transfers++;
  }
  return stats;
}

/**
 * Whether a batch member's parity against itself is counted too: an intersected
 * primitive cut by the near plane. Its front face clamped onto the near plane stands
 * for the near-plane point, which lies outside the primitive where its back face is in
 * front of the near plane too (layered Goldfeather counts every primitive anyway).
 * Without it, OpenCSG's Widget at near 4.9 showed 1 356 px of false cap at 512².
 */
export function countsOwnParity(frame: CSGFrame, p: Primitive): boolean {
  return p.operation === 'intersection' && frame.bounds.get(p)!.crossesNear;
}

function testVisibility(
  frame: CSGFrame,
  batch: PrimitiveBatch,
  channel: number,
  primitives: readonly Primitive[],
  stats: { parityPasses: number },
): void {
  // Parity only where the batch's faces are (§7.2.3, "Paritätsberechnung auf Primitivgruppe einschränken").
  frame.state.push({ scissor: { box: batch.rect } });
  frame.clearDepthStencil(1, 0);
  for (const p of batch.members) {
    frame.state.push({
      depth: { test: true, func: 'less', write: true },
      colorMask: channelMask(channel),
      cull: potentiallyVisibleCull(p),
      stencil: { test: false },
    });
    frame.drawSurface(p, [1, 1, 1, 1]);
    frame.state.pop();
  }

  // Disjoint footprints (§7.2.3): a subtracted primitive away from every member cannot hide the batch.
  const members = new Set(batch.members);
  const touches = (q: Primitive) => batch.rects.some((r: Rect) => rectsOverlap(frame.bounds.get(q)!.rect, r));
  const others = primitives.filter((q) => !members.has(q) && (q.operation === 'intersection' || touches(q)));
  others.push(...batch.members.filter((p) => countsOwnParity(frame, p)));
  for (let start = 0; start < others.length; start += parityBits) {
    const qs = others.slice(start, start + parityBits);
    if (start > 0) frame.clearStencil();
    const { expected, used } = countParity(frame, qs, stats);
    frame.state.push({
      depth: { test: false },
      colorMask: channelMask(channel),
      cull: { enabled: false },
      stencil: { test: true, func: ['notequal', expected, used], op: ['keep', 'keep', 'keep'] },
    });
    frame.drawQuad([0, 0, 0, 0]);
    frame.state.pop();
  }
  frame.state.pop();
}
