import { channelMask, potentiallyVisibleCull, type CSGFrame } from './csg-frame.js';
import { countParity, parityBits } from './parity.js';
import type { Primitive } from './primitive.js';
import { intersectRects, rectsOverlap } from './screen-bounds.js';

/** What one Goldfeather run did. */
export interface GoldfeatherStats {
  /** Primitives whose visibility was tested. */
  readonly tested: number;
  /** Parity passes (one draw of another primitive each). */
  readonly parityPasses: number;
  /** Visibility transfers into the caller's framebuffer (one per four primitives). */
  readonly transfers: number;
}

/**
 * Goldfeather's algorithm for convex primitives (§7.1.1): each primitive's potentially
 * visible faces go into the empty offscreen depth buffer, every other primitive
 * flips one stencil parity bit per face *behind* that surface, and where a parity
 * says "outside an intersected" or "inside a subtracted" primitive the visibility
 * bit is cleared. Counting behind the surface instead of in front makes parity
 * independent of the near plane and of a camera inside a primitive: a ray from the
 * surface to infinity crosses a closed solid an odd number of times exactly when the
 * surface point is inside it. Four primitives share one RGBA ID texture, one
 * channel each, so one transfer serves four (§7.2.1).
 */
export function renderGoldfeather(frame: CSGFrame, primitives: readonly Primitive[]): GoldfeatherStats {
  const intersected = primitives.filter((p) => p.operation === 'intersection');
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  // Visible parts lie where all intersected primitives overlap on screen (§7.2.3).
  const productRect = intersectRects(intersected.map(rectOf), frame.viewport[2], frame.viewport[3]);
  const stats = { tested: 0, parityPasses: 0, transfers: 0 };
  if (intersected.length === 0 || productRect[2] === 0 || productRect[3] === 0) return stats;

  const candidates = primitives.filter((p) => rectsOverlap(rectOf(p), productRect));
  for (let start = 0; start < candidates.length; start += 4) {
    const group = candidates.slice(start, start + 4);
    frame.bindOffscreen();
    frame.state.push(frame.offscreenState(productRect));
    frame.clearIds();
    group.forEach((p, channel) => {
      testVisibility(frame, p, channel, primitives, productRect, stats);
      stats.tested++;
    });
    frame.state.pop();
    frame.transfer(group.map((primitive, channel) => ({
      primitive,
      mask: channelMask(channel).map(Number),
      match: channelMask(channel).map((on) => (on ? 255 : 0)),
    })));
    stats.transfers++;
  }
  return stats;
}

function testVisibility(
  frame: CSGFrame, p: Primitive, channel: number, primitives: readonly Primitive[],
  productRect: readonly [number, number, number, number], stats: { parityPasses: number },
): void {
  const pRect = intersectRects([frame.bounds.get(p)!.rect, productRect], frame.viewport[2], frame.viewport[3]);
  frame.state.push({ scissor: { box: pRect } });
  frame.clearDepthStencil(1, 0);
  frame.state.push({
    depth: { test: true, func: 'less', write: true }, colorMask: channelMask(channel),
    cull: potentiallyVisibleCull(p), stencil: { test: false },
  });
  frame.drawSurface(p, [1, 1, 1, 1]);
  frame.state.pop();

  // Disjoint footprints (§7.2.3): a subtracted primitive elsewhere cannot hide p.
  const others = primitives.filter((q) => q !== p && (q.operation === 'intersection' || rectsOverlap(frame.bounds.get(q)!.rect, pRect)));
  for (let batch = 0; batch < others.length; batch += parityBits) {
    const qs = others.slice(batch, batch + parityBits);
    if (batch > 0) frame.clearStencil();
    const { expected, used } = countParity(frame, qs, stats);
    frame.state.push({
      depth: { test: false }, colorMask: channelMask(channel), cull: { enabled: false },
      stencil: { test: true, func: ['notequal', expected, used], op: ['keep', 'keep', 'keep'] },
    });
    frame.drawQuad([0, 0, 0, 0]);
    frame.state.pop();
  }
  frame.state.pop();
}
