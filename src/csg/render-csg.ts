import { resolveContext, type CSGTarget } from './csg-context.js';
import { CSGFrame, type DepthClampMode } from './csg-frame.js';
import { csgPrograms } from './csg-programs.js';
import { CSGError } from './errors.js';
import { captureBindings, restoreBindings } from './gl-state-snapshot.js';
import { measureDepthComplexity } from './depth-complexity.js';
import { renderGoldfeather } from './goldfeather.js';
import { renderLayeredGoldfeather } from './layered-goldfeather.js';
import { occlusionProbe } from './occlusion-probe.js';
import { validatePrimitives, type Primitive } from './primitive.js';
import { renderSCS } from './scs.js';
import { intersectRects, screenBounds, type ScreenBounds } from './screen-bounds.js';

/** Which image-based CSG algorithm renders the partial product (§7.1). */
export type CSGAlgorithm = 'auto' | 'goldfeather' | 'scs';

/** How depth complexity is measured to shorten the algorithms (§7.2.2). */
export type DepthComplexityStrategy = 'none' | 'stencil' | 'occlusion-query';

/** Options of {@link renderCSG}. */
export interface CSGOptions {
  /** Default 'auto': SCS when every primitive is convex, else Goldfeather. */
  algorithm?: CSGAlgorithm;
  /** Default 'none'. */
  depthComplexity?: DepthComplexityStrategy;
}

/** What {@link renderCSG} did, for logs, benchmarks and `auto`'s explanation. */
export interface CSGReport {
  /** The algorithm that ran ('none' when nothing could be visible or the context is lost). */
  readonly algorithm: 'goldfeather' | 'scs' | 'none';
  /** Why: the `auto` choice, or why nothing was drawn. */
  readonly reason: string;
  /** The strategy that ran: 'occlusion-query' falls back to 'stencil' where queries answer frames late. */
  readonly depthComplexity: DepthComplexityStrategy;
  /** Depth complexity measured by stencil counting, when it was. */
  readonly measuredDepthComplexity?: number;
  /** Goldfeather: 'per-primitive' (convex, no depth complexity) or 'layered' (O(n·k), also concave). */
  readonly variant?: 'per-primitive' | 'layered';
  /** Layered Goldfeather: depth layers tested. */
  readonly layers?: number;
  /** Occlusion queries issued. */
  readonly queries: number;
  /** How near/far clipping was kept from breaking parity. */
  readonly depthClamp: DepthClampMode;
  /** GL draw calls issued. */
  readonly draws: number;
  /** Visibility transfers into the caller's framebuffer. */
  readonly transfers: number;
  /** SCS: subtractions run. Goldfeather: parity passes. */
  readonly passes: number;
}

/**
 * Writes the depth of one partial product (an intersection of primitives and
 * complements of primitives, §7.1) into the framebuffer bound now, inside the
 * current viewport, where it is nearer than the depth already there (less-than
 * test). Colour and stencil of that framebuffer are left untouched; all CSG work
 * happens in an offscreen target, and every GL state and binding the call changes is
 * restored. Shade afterwards with depth test EQUAL ({@link shadeCSG}).
 *
 * Not touched by the call: the caller's colour, stencil, scissor box, depth range
 * and polygon offset (the latter two are honoured, so shading matches exactly).
 */
export function renderCSG(target: CSGTarget, primitives: readonly Primitive[], options: CSGOptions = {}): CSGReport {
  validatePrimitives(primitives);
  const requestedComplexity = options.depthComplexity ?? 'none';
  if (!['none', 'stencil', 'occlusion-query'].includes(requestedComplexity)) {
    throw new CSGError(`depthComplexity must be 'none', 'stencil' or 'occlusion-query', got ${String(requestedComplexity)}`);
  }
  const nothing = (reason: string): CSGReport => ({ algorithm: 'none', reason, depthComplexity: requestedComplexity, depthClamp: 'off', draws: 0, transfers: 0, passes: 0, queries: 0 });
  const context = resolveContext(target);
  if (!context) return nothing('the WebGL context is lost');
  if (primitives.length === 0) return nothing('no primitives');
  const { algorithm, reason } = chooseAlgorithm(primitives, options.algorithm ?? 'auto');

  const { owner, state, capabilities } = context;
  const { gl } = owner;
  const viewport = state.current.viewport;
  const bounds = new Map<Primitive, ScreenBounds>(primitives.map((p) => [p, screenBounds(p, viewport[2], viewport[3])]));
  const clipped = [...bounds.values()].some((b) => b.crossesNear || b.crossesFar);
  const clamp: DepthClampMode = !clipped ? 'off' : capabilities.depthClamp ? 'native' : 'emulated';

  const bindings = captureBindings(gl, capabilities.depthClamp);
  const stackDepth = state.depth;
  try {
    const frame = new CSGFrame(owner, state, capabilities, csgPrograms(owner, clamp === 'emulated'), csgPrograms(owner, false), bindings.drawFramebuffer, viewport, clamp, bounds);
    // Same-frame queries only where results are ready in the same task (§7.2.2); elsewhere count layers by stencil.
    const depthComplexity: DepthComplexityStrategy = requestedComplexity === 'occlusion-query' && !capabilities.synchronousOcclusionQueries ? 'stencil' : requestedComplexity;
    const fallback = depthComplexity !== requestedComplexity ? '; occlusion queries answer frames late here, counted by stencil instead' : '';
    const probe = depthComplexity === 'occlusion-query' ? occlusionProbe(frame) : undefined;
    const productRect = intersectRects(primitives.filter((p) => p.operation === 'intersection').map((p) => bounds.get(p)!.rect), viewport[2], viewport[3]);
    const base = { algorithm, reason: reason + fallback, depthComplexity, depthClamp: clamp };
    if (algorithm === 'scs') {
      // k for SCS: how many subtracted primitives overlap at a pixel (their front faces, convexity 1).
      const k = depthComplexity === 'stencil'
        ? measureDepthComplexity(frame, primitives.filter((p) => p.operation === 'subtraction').map((primitive) => ({ primitive, cull: 'back' as const })), productRect)
        : undefined;
      const stats = renderSCS(frame, primitives, k, probe);
      return { ...base, measuredDepthComplexity: k, draws: frame.draws, transfers: stats.transfers, passes: stats.subtractions, queries: frame.queries };
    }
    const convex = primitives.every((p) => p.convexity === 1);
    if (depthComplexity === 'none' && convex) {
      const stats = renderGoldfeather(frame, primitives);
      return { ...base, variant: 'per-primitive', draws: frame.draws, transfers: stats.transfers, passes: stats.parityPasses, queries: frame.queries };
    }
    // Layers of potentially visible faces: at most the sum of convexities, exactly the stencil count.
    const bound = Math.min(255, primitives.reduce((sum, p) => sum + p.convexity, 0));
    const k = depthComplexity === 'stencil'
      ? measureDepthComplexity(frame, primitives.map((primitive) => ({ primitive, cull: primitive.operation === 'intersection' ? 'back' as const : 'front' as const })), productRect)
      : undefined;
    const stats = renderLayeredGoldfeather(frame, primitives, k ?? bound, probe);
    return { ...base, measuredDepthComplexity: k, variant: 'layered', layers: stats.layers, draws: frame.draws, transfers: stats.transfers, passes: stats.parityPasses, queries: frame.queries };
  } finally {
    restoreBindings(gl, bindings, capabilities.depthClamp);
    // Only an exception thrown mid-pass (e.g. by a draw callback) leaves pushes behind.
    while (state.depth > stackDepth) state.pop();
  }
}

/** The algorithm `requested` resolves to, with the reason `auto` reports. */
export function chooseAlgorithm(primitives: readonly Primitive[], requested: CSGAlgorithm): { algorithm: 'goldfeather' | 'scs'; reason: string } {
  const concave = primitives.filter((p) => p.convexity > 1).length;
  if (requested === 'scs') {
    if (concave > 0) throw new CSGError(`SCS handles convex primitives only, but ${concave} primitive(s) have convexity > 1; use 'goldfeather' or 'auto'`);
    return { algorithm: 'scs', reason: 'requested' };
  }
  if (requested === 'goldfeather') return { algorithm: 'goldfeather', reason: 'requested' };
  if (concave > 0) return { algorithm: 'goldfeather', reason: `goldfeather: ${concave} of ${primitives.length} primitives are concave, which SCS cannot render` };
  return { algorithm: 'scs', reason: `scs: all ${primitives.length} primitives are convex, and SCS needs one transfer instead of one per four primitives` };
}
