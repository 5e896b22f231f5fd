import type { RenderStateChange } from '../gl/render-state.js';
import { potentiallyVisibleCull, primitiveId, type CSGFrame } from './csg-frame.js';
import type { FragmentProbe } from './occlusion-probe.js';
import { countParityOnSurfaces, parityBits } from './parity.js';
import type { Primitive } from './primitive.js';
import { intersectRects, rectsOverlap } from './screen-bounds.js';

/**
 * Which faces can form an inner depth layer (§7.5). `all`: any face of any primitive,
 * needed where several products or other transparent geometry are peeled together.
 * A product peeled alone alternates along every ray between the faces where the ray
 * enters it (front faces of intersected, back faces of subtracted primitives: odd
 * layers) and those where it leaves (the others: even layers), so `entering` and
 * `leaving` test half the faces — the seed's speed-up for a single partial product.
 */
export type LayerSurfaces = 'all' | 'entering' | 'leaving';

/** What one inner-layer run did. */
export interface PeeledGoldfeatherStats {
  /** Fragment layers of the candidate faces tested. */
  readonly layers: number;
  readonly parityPasses: number;
  readonly transfers: number;
}

/** The faces of `p` that `surfaces` lets form the layer. */
export function layerCull(surfaces: LayerSurfaces): (p: Primitive) => RenderStateChange['cull'] {
  if (surfaces === 'all') return () => ({ enabled: false });
  if (surfaces === 'entering') return potentiallyVisibleCull;
  return (p) => ({ enabled: true, face: p.operation === 'intersection' ? 'front' : 'back' });
}

/**
 * The nearest surface of the product behind the depth texture `behind` (§7.5): layered
 * Goldfeather over the candidate faces that lie behind it — the l-th such fragment per
 * pixel, in drawing order, is tested at once for all primitives — with parity counted
 * so that a point on a primitive's own face counts as on its boundary
 * ({@link countParityOnSurfaces}), and the visible ones transferred with a less-than
 * test, so the nearest wins. `layers` bounds the fragment layers; with a probe the
 * loop stops at the first empty one.
 */
export function renderPeeledGoldfeather(
  frame: CSGFrame, primitives: readonly Primitive[], behind: WebGLTexture, surfaces: LayerSurfaces, layers: number, probe?: FragmentProbe,
): PeeledGoldfeatherStats {
  const intersected = primitives.filter((p) => p.operation === 'intersection');
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  const productRect = intersectRects(intersected.map(rectOf), frame.viewport[2], frame.viewport[3]);
  const stats = { layers: 0, parityPasses: 0, transfers: 0 };
  if (intersected.length === 0 || productRect[2] === 0 || productRect[3] === 0) return stats;
  const candidates = primitives.filter((p) => rectsOverlap(rectOf(p), productRect));
  const idOf = (p: Primitive) => primitiveId(primitives.indexOf(p));
  const cull = layerCull(surfaces);

  for (let layer = 0; layer < layers; layer++) {
    frame.bindOffscreen();
    frame.state.push(frame.offscreenState(productRect));
    frame.clearIds();
    frame.clearDepthStencil(1, 0);
    frame.state.push({
      depth: { test: true, func: 'always', write: true }, colorMask: [true, true, true, true],
      stencil: { test: true, func: ['equal', layer, 0xff], op: ['incr', 'incr', 'incr'], writeMask: 0xff },
    });
    const extract = () => {
      for (const p of candidates) {
        frame.state.push({ cull: cull(p) });
        frame.drawSurfaceBehind(p, idOf(p).map((b) => b / 255) as [number, number, number, number], behind);
        frame.state.pop();
      }
    };
    const empty = probe ? probe(extract) === false : (extract(), false);
    frame.state.pop();
    if (empty) { frame.state.pop(); break; }
    stats.layers++;

    for (let batch = 0; batch < primitives.length; batch += parityBits) {
      const qs = primitives.slice(batch, batch + parityBits);
      frame.clearStencil();
      const { expected, used } = countParityOnSurfaces(frame, qs, stats);
      frame.state.push({
        depth: { test: false }, colorMask: [true, true, true, true], cull: { enabled: false },
        stencil: { test: true, func: ['notequal', expected, used], op: ['keep', 'keep', 'keep'] },
      });
      frame.drawQuad([0, 0, 0, 0]);
      frame.state.pop();
    }
    frame.state.pop();
    frame.transfer(candidates.map((primitive) => ({ primitive, mask: [1, 1, 1, 0], match: idOf(primitive) })), true, cull);
    stats.transfers++;
  }
  return stats;
}
