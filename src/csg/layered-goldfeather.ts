import { potentiallyVisibleCull, primitiveId, type CSGFrame } from './csg-frame.js';
import type { LaggedIdReadbacks } from './lagged-readbacks.js';
import type { FragmentProbe } from './occlusion-probe.js';
import { countParity, countParityOnSurfaces, parityBits } from './parity.js';
import { layerCull, type LayerSurfaces } from './layer-surfaces.js';
import type { Primitive } from './primitive.js';
import { intersectRects, rectsOverlap, type Rect } from './screen-bounds.js';

/** What one layered Goldfeather run did. */
export interface LayeredGoldfeatherStats {
  /** Depth layers tested. */
  readonly layers: number;
  /** Parity passes (one primitive draw each). */
  readonly parityPasses: number;
  /** Visibility transfers into the caller's framebuffer (one, of the nearest visible fragments of all layers). */
  readonly transfers: number;
  /** Where the layers' readbacks (the transfer's boxes) came from (CSGReport.transferBoxes). */
  readonly transferBoxes: 'read-back' | 'earlier-frame' | 'none';
}

/**
 * Layered Goldfeather ("Ausnutzung der Tiefenkomplexität"): instead of one
 * primitive at a time, the l-th fragment of all potentially visible faces at each
 * pixel (stencil-counted, in drawing order — layers need not be sorted) is tested at
 * once, so k layers cost O(n·k) draws instead of O(n²). The ID texture records which
 * primitive each layer fragment came from; parity behind the surface, against every
 * primitive including its own, decides visibility as in {@link renderGoldfeather}.
 *
 * `layers` is the depth complexity (from stencil counting); with a probe the loop
 * instead runs until a layer has no fragments, capped at `layers`; with
 * `readBackAlways` (or where queries answer at once) each layer's ID texture is read
 * back and the loop ends at the first layer no pixel has a next one for. `lagged`, where a
 * readback stalls the pipeline, holds this call's frame-lagged readbacks (lagged-readbacks.ts):
 * the same schedule from an earlier identical call's copies, without the stalls.
 *
 * With `behind`, the nearest surface behind the depth texture `behind.depth` (an inner
 * depth layer): the candidates are the faces `behind.surfaces` picks that lie
 * behind it, and parity counts a point's own face where it must
 * ({@link countParityOnSurfaces}); the transfer with its less-than test keeps the nearest.
 */
export function renderLayeredGoldfeather(
  frame: CSGFrame,
  primitives: readonly Primitive[],
  layers: number,
  probe?: FragmentProbe,
  behind?: { readonly depth: WebGLTexture; readonly surfaces: LayerSurfaces },
  readBackAlways = false,
  lagged?: LaggedIdReadbacks,
): LayeredGoldfeatherStats {
  const intersected = primitives.filter((p) => p.operation === 'intersection');
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  const productRect = intersectRects(intersected.map(rectOf), frame.viewport[2], frame.viewport[3]);
  const stats = {
    layers: 0,
    parityPasses: 0,
    transfers: 0,
    transferBoxes: 'none' as LayeredGoldfeatherStats['transferBoxes'],
  };
  if (intersected.length === 0 || productRect[2] === 0 || productRect[3] === 0) return stats;
  const candidates = primitives.filter((p) => rectsOverlap(rectOf(p), productRect));
  const reach = layerReach(
    candidates.map((p) => intersectRects([rectOf(p), productRect], frame.viewport[2], frame.viewport[3])),
    candidates.map((p) => (behind?.surfaces === 'all' ? 2 : 1) * p.convexity),
  );
  const reachOf = new Map(candidates.map((p, i) => [p, reach[i]!]));
  const idOf = (p: Primitive) => primitiveId(primitives.indexOf(p));
  const cull = behind ? layerCull(behind.surfaces) : potentiallyVisibleCull;
  const parity = behind ? countParityOnSurfaces : countParity;

  // Where reading the ID texture back costs no more than a query's finish (a context that answers queries at once),
  // each layer is read once, after the kill: the transfer draws only the primitives still named, inside their box
  // (OpenCSG's Concave: 19 of 31 transfer draws), and the next layer keeps to the box of the pixels where one has
  // fragments (a pixel with l + 2 fragments has l + 1), or the loop ends without extracting an empty layer.
  // Also where the layers are planned for a bound no count confirmed (`readBackAlways`): the readback then ends them.
  const readBack = frame.capabilities.synchronousOcclusionQueries || readBackAlways;
  // With `lagged` (browsers) the layers' readbacks come from an earlier identical call's copies, read without a
  // stall, and this call runs the schedule they give; until they have arrived, this call runs without them and,
  // where copies are wanted, copies each layer's IDs (with the marks) for the next call.
  const earlier = readBack ? undefined : lagged?.earlier;
  const recorder = readBack ? undefined : lagged?.copy;
  const scheduled = readBack || earlier !== undefined;
  stats.transferBoxes = readBack ? 'read-back' : earlier ? 'earlier-frame' : 'none';
  // Each layer's visible fragments are kept in the nearest-fragments target, and one transfer at the end draws each
  // primitive once instead of once per layer (OpenCSG's Concave: 19 transfer draws into the caller's framebuffer → 7).
  // The first layer is drawn there itself, its hidden fragments' depth reset to far: no clear of that target and no
  // copy into it (Concave: two passes over the product's area fewer).
  frame.layerTarget = frame.nearestTarget;
  // Primitives to transfer, each with the box of its texels over the layers read back (undefined: not read back).
  const transferred = new Map<Primitive, Rect | undefined>();
  let kept: Rect | undefined;
  let region: Rect = productRect;
  for (let layer = 0; layer < layers; layer++) {
    const drawn = candidates.filter((p) => rectsOverlap(rectOf(p), region));
    if (layer === 1) frame.layerTarget = undefined;
    frame.bindOffscreen();
    frame.state.push(frame.offscreenState(region));
    // The first layer is drawn in the nearest-fragments target, so the second is the first in the offscreen target
    // and clears its IDs (their alpha bytes are the marks that end the loop). A later layer needs no ID clear: where
    // no fragment is extracted the depth stays 1, nothing lies behind it, so every parity is even and the kill (an
    // intersected primitive is always counted) zeroes the previous layer's ID; the mark there is already clear (the
    // previous layer marked only pixels with a fragment in this one).
    if (layer <= 1) frame.clearIds();
    frame.clearDepthStencil(1, 0);
    // The layer: the fragment that finds the stencil count equal to `layer` wins.
    frame.state.push({
      depth: { test: true, func: 'always', write: true },
      colorMask: [true, true, true, true],
      stencil: { test: true, func: ['equal', layer, 0xff], op: ['incr', 'incr', 'incr'], writeMask: 0xff },
    });
    let empty = false;
    const extract = () => {
      for (const p of drawn) {
        const id = idOf(p).map((b) => b / 255) as [number, number, number, number];
        frame.state.push({ cull: cull(p) });
        if (behind) frame.drawSurfaceBehind(p, id, behind.depth);
        else frame.drawSurface(p, id);
        frame.state.pop();
      }
    };
    // Where queries answer at once, every layer is read back, and a later layer runs only where the marks showed
    // one: its same-frame query could only answer yes, and its wait would drain the pipeline a second time per
    // layer. (Frame-lagged queries record every layer for the frames to come.)
    if (probe && !(frame.capabilities.synchronousOcclusionQueries && layer > 0)) empty = probe(extract) === false;
    else extract();
    frame.state.pop();
    if (empty) {
      frame.state.pop();
      break;
    }
    if (readBack || recorder) {
      // The extraction left each pixel's fragment count in the stencil: mark where a next layer has fragments.
      frame.state.push({
        depth: { test: false },
        colorMask: [false, false, false, true],
        cull: { enabled: false },
        stencil: { test: true, func: ['less', layer + 1, 0xff], op: ['keep', 'keep', 'keep'] },
      });
      frame.drawQuad([0, 0, 0, 1]);
      frame.state.pop();
    }
    stats.layers++;

    // A subtracted primitive away from the layer's pixels leaves its parity bit clear there, as required.
    const counted = scheduled
      ? primitives.filter((p) => p.operation === 'intersection' || rectsOverlap(rectOf(p), region))
      : primitives;
    for (let batch = 0; batch < counted.length; batch += parityBits) {
      const qs = counted.slice(batch, batch + parityBits);
      frame.clearStencil();
      const { expected, used } = parity(frame, qs, stats);
      // The kill keeps the alpha byte: the marks of the next layer. In the first layer, drawn into the
      // nearest-fragments target, a hidden fragment's depth goes back to the clear value 1 (whatever the caller's depth
      // range and polygon offset), so later layers are kept behind it.
      frame.state.push({
        ...(layer === 0 ? { polygonOffset: { enabled: false } } : {}),
        depth: layer === 0 ? { test: true, func: 'always', write: true, range: [0, 1] } : { test: false },
        colorMask: [true, true, true, false],
        cull: { enabled: false },
        stencil: { test: true, func: ['notequal', expected, used], op: ['keep', 'keep', 'keep'] },
      });
      frame.drawQuad([0, 0, 0, 0], 1);
      frame.state.pop();
    }
    frame.state.pop();
    const visible = readBack ? frame.idsIn(region) : earlier?.[layer];
    recorder?.(region);
    if (!visible || visible.box) {
      for (const p of drawn) {
        if (layer >= reachOf.get(p)!) continue;
        if (!visible) transferred.set(p, undefined);
        const own = visible?.ids.get(primitives.indexOf(p) + 1);
        if (own) {
          const before = transferred.get(p);
          transferred.set(p, before ? unionRect(before, own) : own);
        }
      }
      const box = visible?.box ?? region;
      if (layer > 0) frame.keepNearest(box);
      kept = kept ? unionRect(kept, box) : box;
    }
    if (visible) {
      if (!visible.marked) break;
      region = visible.marked;
    }
  }
  frame.layerTarget = undefined;
  if (recorder) lagged?.file();
  if (kept && transferred.size > 0) {
    frame.transfer(
      primitives
        .filter((p) => transferred.has(p))
        .map((primitive) => {
          const box = transferred.get(primitive);
          return { primitive, mask: [1, 1, 1, 0], match: idOf(primitive), ...(box ? { box } : {}) };
        }),
      true,
      cull,
      kept,
      frame.nearestTarget,
    );
    stats.transfers++;
  }
  return stats;
}

function unionRect(a: Rect, b: Rect): Rect {
  const x0 = Math.min(a[0], b[0]);
  const y0 = Math.min(a[1], b[1]);
  return [x0, y0, Math.max(a[0] + a[2], b[0] + b[2]) - x0, Math.max(a[1] + a[3], b[1] + b[3]) - y0];
}

/**
 * How many layers each candidate can reach, in drawing order: a fragment of candidate i is
 * the l-th at a pixel only if l earlier fragments lie there, which can come only from
 * earlier candidates whose footprints overlap i's and from i's own earlier faces, so
 * l < the faces (`faces[j]`: convexity, twice that where both kinds are drawn) of i and of
 * the earlier candidates overlapping it. A layer's transfer leaves out the candidates it
 * cannot hold: no texel of the ID texture names them.
 */
export function layerReach(rects: readonly Rect[], faces: readonly number[]): number[] {
  return rects.map((r, i) => {
    let reach = faces[i]!;
    for (let j = 0; j < i; j++) if (rectsOverlap(rects[j]!, r)) reach += faces[j]!;
    return reach;
  });
}
