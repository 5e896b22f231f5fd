import { resolveContext, type CSGTarget } from './csg-context.js';
import { CSGFrame, counterClockwiseFrontFaces, type DepthClampMode } from './csg-frame.js';
import { csgPrograms } from './csg-programs.js';
import { CSGError } from './errors.js';
import { goldfeatherDraws, layeredDraws, scsDraws } from './cost-model.js';
import { measureDepthComplexity } from './depth-complexity.js';
import { captureBindings, packTightly, restoreBindings } from './gl-state-snapshot.js';
import { countsOwnParity, renderGoldfeather } from './goldfeather.js';
import { laggedKey, laggedSchedule, recordingProbe, type LaggedPlan } from './lagged-queries.js';
import { laggedIdReadbacks, type LaggedIdReadbacks } from './lagged-readbacks.js';
import { renderLayeredGoldfeather } from './layered-goldfeather.js';
import type { LayerSurfaces } from './layer-surfaces.js';
import { occlusionProbe, queryPipeline, type FragmentProbe, type QueryPipeline } from './occlusion-probe.js';
import { footprintDepth, footprintOptimisations, primitiveBatches } from './primitive-batches.js';
import { validatePrimitives, type Primitive } from './primitive.js';
import { renderSCS, scsBatches } from './scs.js';
import { beginProduct } from './shading-area.js';
import { intersectRects, rectsOverlap, screenBounds, type ScreenBounds } from './screen-bounds.js';
import { csgVisibilityUnits, type CSGShade } from './visibility.js';

/** Which image-based CSG algorithm renders the partial product: Goldfeather's or the Sequenced Convex Subtraction (SCS). */
export type CSGAlgorithm = 'auto' | 'goldfeather' | 'scs';

/** How depth complexity (the most surfaces over one pixel) is measured to shorten the algorithms. */
export type DepthComplexityStrategy = 'none' | 'stencil' | 'occlusion-query';

/** Options of {@link renderCSG}. */
export interface CSGOptions<P extends Primitive = Primitive> {
  /** Default 'auto': Goldfeather for concave products, else whichever of SCS and Goldfeather needs fewer draws (see {@link CSGReport.estimates}). */
  algorithm?: CSGAlgorithm;
  /**
   * Unset (the default): 'none', except that `algorithm` 'auto' uses occlusion
   * queries where its cost model says they pay (long SCS sequences, e.g. OpenCSG's
   * Cuberack): same-frame where the context answers them in the same task
   * (headless-gl), frame-lagged elsewhere for all-convex products whose footprints
   * allow more than 3 rounds. Given explicitly, the strategy is used as asked, except
   * that 'stencil' counts nothing where the footprints allow 255 rounds or layers or
   * more (an 8-bit count may saturate there): the sequence or the layers then end by a
   * 1-pixel readback after the first round that writes no depth, or at the first layer
   * without a next one.
   */
  depthComplexity?: DepthComplexityStrategy;
  /**
   * Goldfeather's variant: per primitive batch (convex products only; O(n²) draws
   * where footprints overlap) or per depth layer (O(n·k)). Default 'auto': layered for
   * concave products, else whichever needs fewer draws for the depth complexity k —
   * measured where a strategy runs, else bounded by the footprints.
   */
  goldfeatherVariant?: 'auto' | 'per-primitive' | 'layered';
  /**
   * An inner depth layer (transparent CSG): only surfaces behind this layer
   * count, and the nearest visible one behind it is written. Always layered
   * Goldfeather (the algorithm options other than 'auto'/'goldfeather' are refused).
   */
  behind?: CSGLayerBehind;
  /**
   * Shades the product in the call instead of in a pass after it: the visibility
   * transfer, which draws each visible primitive into the framebuffer to write its
   * depth, draws it with this function's program instead, in colour, so no EQUAL pass
   * ({@link shadeCSG}) follows — a pass less over every primitive. The program tests
   * visibility itself ({@link csgVisibilityGLSL}, {@link CSGShade}). The depth
   * written is the same; the colour is the one an EQUAL pass gives, except where faces
   * of two primitives lie at exactly the same depth (there the transfer's nearest-first
   * test keeps the first drawn, the EQUAL pass the last). Near-plane caps are still
   * coloured by {@link shadeNearCaps}. Refused with `behind` and under the caller's
   * stencil test (the transfer writes depth whatever the stencil holds).
   */
  shade?: CSGShade<P>;
}

/** The previous depth layer an inner layer lies behind (transparent CSG, depth peeling). */
export interface CSGLayerBehind {
  /**
   * A depth texture the size of the caller's framebuffer (sampled with texelFetch in
   * the caller's pixels, conventional depth: larger is farther), e.g. the previous
   * layer's depth attachment. Not the framebuffer being drawn into.
   */
  readonly depth: WebGLTexture;
  /**
   * Which faces can form the layer (default 'all'). A partial product peeled on its
   * own may pass 'leaving' for even and 'entering' for odd inner layers: it
   * alternates along every ray, so half the faces need testing.
   */
  readonly surfaces?: LayerSurfaces;
}

/** What {@link renderCSG} did, for logs, benchmarks and `auto`'s explanation. */
export interface CSGReport {
  /** The algorithm that ran ('none' when nothing could be visible or the context is lost). */
  readonly algorithm: 'goldfeather' | 'scs' | 'none';
  /** Why: the `auto` choice, or why nothing was drawn. */
  readonly reason: string;
  /**
   * The strategy that ran. Where queries answer frames late (browsers),
   * 'occlusion-query' runs as 'stencil' until queries on identical input have
   * answered, then as 'occlusion-query' with their schedule ({@link queryResults}).
   */
  readonly depthComplexity: DepthComplexityStrategy;
  /**
   * The strategy asked for when none ran: per-primitive Goldfeather has no schedule a
   * depth complexity could shorten (`auto` picks it only where it is cheaper even so),
   * and SCS skips counting where the footprints already bound k to 1. The reason says
   * why.
   */
  readonly unusedDepthComplexity?: DepthComplexityStrategy;
  /** Where the occlusion-query answers came from: this call, an earlier call on identical input, or none yet (stencil this time, queries in flight). */
  readonly queryResults?: 'same-frame' | 'earlier-frame' | 'pending';
  /** Depth complexity measured by stencil counting, when it was. */
  readonly measuredDepthComplexity?: number;
  /** Goldfeather: 'per-primitive' (convex) or 'layered' (O(n·k), also concave). */
  readonly variant?: 'per-primitive' | 'layered';
  /** Layered Goldfeather: depth layers tested. */
  readonly layers?: number;
  /** Per-primitive Goldfeather: primitive batches tested; SCS: batches of subtracted primitives (primitives with disjoint screen footprints). */
  readonly batches?: number;
  /** Draw estimates from the footprints that the choice weighed (`auto`, and Goldfeather's variant). */
  readonly estimates?: {
    /** Per-primitive Goldfeather's draws. */
    readonly goldfeather?: number;
    /** Layered Goldfeather's draws. */
    readonly layered?: number;
    /** SCS's draws. */
    readonly scs?: number;
  };
  /** Occlusion queries issued. */
  readonly queries: number;
  /** How near/far clipping was kept from breaking parity. */
  readonly depthClamp: DepthClampMode;
  /** GL draw calls issued. */
  readonly draws: number;
  /** Visibility transfers into the caller's framebuffer. */
  readonly transfers: number;
  /**
   * SCS and layered Goldfeather: where the ID-texture readbacks came from that narrow
   * the visibility transfer to the primitives named there, each inside its box (and
   * layered Goldfeather's later layers to the pixels that have one). 'read-back': read
   * back in this call (contexts that answer queries at once; SCS with many subtracted
   * primitives); 'earlier-frame': copies an earlier call on identical input made without
   * waiting (browsers, where every primitive has a {@link Primitive.geometryKey}), the
   * same readbacks without the stalls; 'none': no readback (no geometry keys, a new
   * input, or copies still in flight).
   */
  readonly transferBoxes?: 'read-back' | 'earlier-frame' | 'none';
  /** SCS: subtractions run. Goldfeather: parity passes. */
  readonly passes: number;
}

/**
 * Writes the depth of one partial product (an intersection of primitives and
 * complements of primitives) into the framebuffer bound now, inside the
 * current viewport, where it is nearer than the depth already there (less-than
 * test). Colour and stencil of that framebuffer are left untouched; all CSG work
 * happens in an offscreen target, and every GL state and binding the call changes is
 * restored. Shade afterwards with depth test EQUAL ({@link shadeCSG}).
 *
 * Not touched by the call: the caller's colour, stencil, scissor box, depth range
 * and polygon offset (the latter two are honoured, so shading matches exactly).
 * The caller's `gl.frontFace` is not used: each primitive's front faces are wound on
 * screen as its transform puts them (clockwise where it mirrors), also while `shade`
 * draws it, and the caller's setting is restored afterwards.
 */
export function renderCSG<P extends Primitive>(
  target: CSGTarget,
  primitives: readonly P[],
  options: CSGOptions<P> = {},
): CSGReport {
  validatePrimitives(primitives);
  if (options.shade !== undefined && typeof options.shade !== 'function')
    throw new CSGError(`shade must be a function (gl, primitive, visibility) => void, got ${typeof options.shade}`);
  const requestedComplexity = options.depthComplexity ?? 'none';
  if (!['none', 'stencil', 'occlusion-query'].includes(requestedComplexity)) {
    throw new CSGError(
      `depthComplexity must be 'none', 'stencil' or 'occlusion-query', got ${String(requestedComplexity)}`,
    );
  }
  const requested = options.algorithm ?? 'auto';
  if (!['auto', 'goldfeather', 'scs'].includes(requested))
    throw new CSGError(`algorithm must be 'auto', 'goldfeather' or 'scs', got ${String(requested)}`);
  if (!['auto', 'per-primitive', 'layered'].includes(options.goldfeatherVariant ?? 'auto')) {
    throw new CSGError(
      `goldfeatherVariant must be 'auto', 'per-primitive' or 'layered', got ${String(options.goldfeatherVariant)}`,
    );
  }
  const behind = options.behind;
  if (behind) {
    if (requested === 'scs')
      throw new CSGError(
        "behind: inner depth layers are found by layered Goldfeather; algorithm 'scs' cannot peel them",
      );
    if (options.goldfeatherVariant === 'per-primitive')
      throw new CSGError(
        "behind: inner depth layers are found by layered Goldfeather; goldfeatherVariant 'per-primitive' cannot peel them",
      );
    if (options.shade)
      throw new CSGError(
        'behind with shade: inner depth layers are shaded in a pass of their own (shadeCSG), not during the transfer',
      );
    if (behind.surfaces !== undefined && !['all', 'entering', 'leaving'].includes(behind.surfaces)) {
      throw new CSGError(`behind.surfaces must be 'all', 'entering' or 'leaving', got ${String(behind.surfaces)}`);
    }
  }
  const nothing = (reason: string): CSGReport => ({
    algorithm: 'none',
    reason,
    depthComplexity: requestedComplexity,
    depthClamp: 'off',
    draws: 0,
    transfers: 0,
    passes: 0,
    queries: 0,
  });
  const context = resolveContext(target);
  if (!context) return nothing('the WebGL context is lost');
  beginProduct(context.owner, context.owner.gl.getParameter(context.owner.gl.DRAW_FRAMEBUFFER_BINDING));
  if (primitives.length === 0) return nothing('no primitives');
  chooseAlgorithm(primitives, requested); // rejects SCS for concave primitives before anything is drawn

  const { owner, state, capabilities } = context;
  const { gl } = owner;
  const viewport = state.current.viewport;
  const bounds = new Map<Primitive, ScreenBounds>(
    primitives.map((p) => [p, screenBounds(p, viewport[2], viewport[3])]),
  );
  const clipped = [...bounds.values()].some((b) => b.crossesNear || b.crossesFar);
  const clamp: DepthClampMode = !clipped ? 'off' : capabilities.depthClamp ? 'native' : 'emulated';

  const caller = state.current;
  if (options.shade && caller.stencil.test)
    throw new CSGError(
      "shade with the stencil test on: renderCSG's transfer writes the product's depth whatever the stencil holds, so the stencil could not mask its colour; shade with shadeCSG after renderCSG instead",
    );
  const bindings = captureBindings(gl, capabilities.depthClamp, options.shade ? csgVisibilityUnits : []);
  const stackDepth = state.depth;
  try {
    packTightly(gl, bindings);
    // The primitives' winding on screen comes from their transforms, not from the caller's gl.frontFace.
    state.push(counterClockwiseFrontFaces);
    const productRect = intersectRects(
      primitives.filter((p) => p.operation === 'intersection').map((p) => bounds.get(p)!.rect),
      viewport[2],
      viewport[3],
    );
    const frame = new CSGFrame(
      owner,
      state,
      capabilities,
      csgPrograms(owner, clamp === 'emulated'),
      csgPrograms(owner, false),
      bindings.drawFramebuffer,
      viewport,
      clamp,
      bounds,
      productRect,
    );
    if (behind) return renderBehind(frame, primitives, behind, productRect);
    const shade = options.shade;
    // The frame hands the shading its own primitives back: they are the ones given here.
    if (shade) frame.shade = { draw: shade as CSGShade, colorMask: caller.colorMask };
    const run = (
      plan: LaggedPlan & {
        k?: number;
        endByReadback?: boolean;
        depthComplexity: DepthComplexityStrategy;
        queryResults?: CSGReport['queryResults'];
        estimates?: CSGReport['estimates'];
      },
      probe?: FragmentProbe | QueryPipeline,
      steps?: number,
    ): CSGReport => {
      const readbacks =
        reusable && (plan.algorithm === 'scs' || plan.variant === 'layered')
          ? laggedIdReadbacks(frame, key)
          : undefined;
      // Copies a call made before a draw callback threw are never filed: deleted here, not left to the registry.
      try {
        return runWith(plan, probe, steps, readbacks);
      } finally {
        readbacks?.discard();
      }
    };
    const runWith = (
      plan: Parameters<typeof run>[0],
      probe: FragmentProbe | QueryPipeline | undefined,
      steps: number | undefined,
      readbacks: LaggedIdReadbacks | undefined,
    ): CSGReport => {
      const base = {
        algorithm: plan.algorithm,
        reason: plan.reason,
        depthComplexity: plan.depthComplexity,
        // A pending frame's queries are in flight for the frames to come, not unused.
        ...(requestedComplexity !== 'none' && plan.depthComplexity === 'none' && plan.queryResults !== 'pending'
          ? { unusedDepthComplexity: requestedComplexity }
          : {}),
        depthClamp: clamp,
        ...(plan.queryResults ? { queryResults: plan.queryResults } : {}),
        ...(plan.estimates ? { estimates: plan.estimates } : {}),
        ...(plan.k !== undefined ? { measuredDepthComplexity: plan.k } : {}),
      };
      if (plan.algorithm === 'scs') {
        const stats = renderSCS(frame, primitives, plan.planned, probe, steps, plan.endByReadback, readbacks);
        return {
          ...base,
          batches: stats.batches,
          draws: frame.draws,
          transfers: stats.transfers,
          ...(stats.transferBoxes ? { transferBoxes: stats.transferBoxes } : {}),
          passes: stats.subtractions,
          queries: frame.queries,
        };
      }
      if (plan.variant === 'per-primitive') {
        const stats = renderGoldfeather(frame, primitives);
        return {
          ...base,
          variant: 'per-primitive',
          batches: stats.batches,
          draws: frame.draws,
          transfers: stats.transfers,
          passes: stats.parityPasses,
          queries: frame.queries,
        };
      }
      const stats = renderLayeredGoldfeather(
        frame,
        primitives,
        steps ?? plan.planned,
        typeof probe === 'function' ? probe : undefined,
        undefined,
        plan.endByReadback,
        readbacks,
      );
      return {
        ...base,
        variant: 'layered',
        layers: stats.layers,
        draws: frame.draws,
        transfers: stats.transfers,
        transferBoxes: stats.transferBoxes,
        passes: stats.parityPasses,
        queries: frame.queries,
      };
    };

    // Unset under auto: queries where the cost model says they can pay. Same-frame ones where they answer at once
    // (the planner drops them where they cannot pay); frame-lagged ones only where the footprints allow a longer
    // sequence than queries typically end at — SCS's rounds for an all-convex product, layered Goldfeather's layers
    // for a concave one (its 'none' plan ran Concave's 199 draws a frame in Chromium where the answers need 87) —
    // since their first frame counts by stencil.
    const unsetUnderAuto = options.depthComplexity === undefined && requested === 'auto';
    const defaultQueries = unsetUnderAuto && capabilities.synchronousOcclusionQueries;
    const defaultLagged =
      unsetUnderAuto &&
      !capabilities.synchronousOcclusionQueries &&
      (primitives.every((p) => p.convexity === 1)
        ? scsBatches(frame, primitives).footprintDepth
        : layerFootprintBound(frame, primitives, productRect)) > queryTerminatedRounds;
    // Same-frame queries only where results are ready in the same task (§7.2.2); elsewhere frame-lagged.
    const lagged =
      (requestedComplexity === 'occlusion-query' && !capabilities.synchronousOcclusionQueries) || defaultLagged;
    // Where a readback stalls the pipeline, ID-texture readbacks are reused from an earlier call on identical input,
    // for primitives that name their triangles: the ID texture depends on them, not only on their bounds.
    const reusable = !capabilities.synchronousOcclusionQueries && primitives.every((p) => p.geometryKey !== undefined);
    const key =
      lagged || reusable
        ? laggedKey(
            primitives,
            state.current,
            `${requested}/${options.depthComplexity ?? 'unset'}/${options.goldfeatherVariant ?? 'auto'}/${footprintOptimisations.batches}/${footprintOptimisations.depthBound}`,
          )
        : '';
    let recorder: ReturnType<typeof recordingProbe> | undefined;
    let queryResults: CSGReport['queryResults'];
    if (lagged) {
      const schedule = laggedSchedule(owner, key);
      if ('steps' in schedule) {
        const what =
          schedule.plan.algorithm === 'scs'
            ? `${schedule.steps} subtractions needed`
            : schedule.plan.variant === 'layered'
              ? `${schedule.steps} layers had fragments`
              : 'its plan reused (per-primitive Goldfeather needs no queries)';
        return run(
          {
            ...schedule.plan,
            depthComplexity: 'occlusion-query',
            queryResults: 'earlier-frame',
            reason: `${schedule.plan.reason}; occlusion queries on identical input ${schedule.age} call(s) ago: ${what}`,
          },
          undefined,
          schedule.steps,
        );
      }
      // No answers for this input yet: count by stencil now, and query this run unless queries for it are in flight.
      queryResults = 'pending';
      if (!schedule.pending) recorder = recordingProbe(frame);
    }
    const strategy: DepthComplexityStrategy = lagged
      ? 'stencil'
      : defaultQueries
        ? 'occlusion-query'
        : requestedComplexity;
    const plan = planProduct(frame, primitives, requested, options, strategy, productRect);
    const lagNote = lagged
      ? `; ${defaultLagged ? 'depth complexity unset, frame-lagged occlusion queries used (the footprints allow a long sequence); ' : ''}occlusion-query answers arrive frames late here: ${plan.depthComplexity === 'stencil' ? 'counted by stencil' : 'none'} this time${recorder ? ', queries issued for identical calls to come' : ', queries still in flight'}`
      : defaultQueries
        ? '; depth complexity unset: same-frame occlusion queries weighed (this context answers them at once)'
        : '';
    // Same-frame queries only where the plan uses them (auto may find they cannot shorten it).
    // SCS's same-frame queries are answered in order as they arrive, without a finish() per subtraction.
    const probe =
      strategy === 'occlusion-query'
        ? plan.depthComplexity === 'occlusion-query'
          ? plan.algorithm === 'scs'
            ? queryPipeline(frame)
            : occlusionProbe(frame)
          : undefined
        : recorder?.probe;
    const report = run({ ...plan, reason: plan.reason + lagNote, ...(queryResults ? { queryResults } : {}) }, probe);
    // Per-primitive Goldfeather issued no queries: its plan alone is filed, so identical calls skip the counting.
    recorder?.file(key, {
      algorithm: plan.algorithm,
      ...(plan.variant ? { variant: plan.variant } : {}),
      planned: report.layers ?? plan.planned,
      reason: plan.reason,
    });
    return report;
  } finally {
    restoreBindings(gl, bindings, capabilities.depthClamp);
    // `shade` may have bound a program a device's cache still names: the caller's is bound again now.
    if (options.shade) owner.boundProgram = undefined;
    // Only an exception thrown mid-pass (e.g. by a draw callback) leaves pushes behind.
    while (state.depth > stackDepth) state.pop();
  }
}

/**
 * An inner depth layer: layered Goldfeather over the faces behind the previous
 * layer, as many fragment layers as the footprints allow (each face kind counted per
 * unit of convexity) — stopped at the first empty one where occlusion queries answer
 * at once.
 */
function renderBehind(
  frame: CSGFrame,
  primitives: readonly Primitive[],
  behind: CSGLayerBehind,
  productRect: readonly [number, number, number, number],
): CSGReport {
  const surfaces = behind.surfaces ?? 'all';
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  const candidates = primitives.filter((p) => rectsOverlap(rectOf(p), productRect));
  const faceKinds = surfaces === 'all' ? 2 : 1;
  const bound = Math.min(
    255,
    footprintDepth(
      candidates.map((p) => intersectRects([rectOf(p), productRect], frame.viewport[2], frame.viewport[3])),
      candidates.map((p) => faceKinds * p.convexity),
    ),
  );
  const probe = frame.capabilities.synchronousOcclusionQueries ? occlusionProbe(frame) : undefined;
  const stats = renderLayeredGoldfeather(frame, primitives, bound, probe, { depth: behind.depth, surfaces });
  return {
    algorithm: 'goldfeather',
    variant: 'layered',
    layers: stats.layers,
    reason: `inner depth layer: layered Goldfeather over the ${surfaces === 'all' ? 'faces' : `${surfaces} faces`} behind the previous layer, at most ${bound} fragment layers${probe ? ', stopped at the first empty one by occlusion queries' : ''}`,
    depthComplexity: probe ? 'occlusion-query' : 'none',
    ...(probe ? { queryResults: 'same-frame' as const } : {}),
    depthClamp: frame.clamp,
    draws: frame.draws,
    transfers: stats.transfers,
    passes: stats.parityPasses,
    queries: frame.queries,
  };
}

/**
 * What runs for a product: the algorithm (and Goldfeather's variant), the depth
 * complexity the schedule is planned for, and why. Draws are estimated from the
 * footprints (`cost-model.ts`): SCS's sequence over batches of subtracted primitives
 * for depth complexity k, per-primitive Goldfeather's parity passes per batch, layered
 * Goldfeather's k layers. k is the stencil-counted value where that strategy runs;
 * else the most footprints over one pixel, an upper bound known before drawing.
 * `auto` (convex): SCS unless per-primitive Goldfeather needs fewer draws; with
 * 'stencil' it counts k only if that can change the choice; with same-frame
 * occlusion queries, or with 'stencil' where the footprints allow 255 rounds or more (no count then: SCS ends by readback), SCS is
 * weighed at the rounds the image needs. Goldfeather (convex):
 * layered when k layers need fewer draws than per-primitive.
 */
function planProduct(
  frame: CSGFrame,
  primitives: readonly Primitive[],
  requested: CSGAlgorithm,
  options: Pick<CSGOptions, 'goldfeatherVariant'>,
  strategy: DepthComplexityStrategy,
  productRect: readonly [number, number, number, number],
): LaggedPlan & {
  k?: number;
  endByReadback?: boolean;
  depthComplexity: DepthComplexityStrategy;
  estimates?: CSGReport['estimates'];
} {
  const { algorithm, reason } = chooseAlgorithm(primitives, requested);
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  const candidates = primitives.filter((p) => rectsOverlap(rectOf(p), productRect));
  const convex = primitives.every((p) => p.convexity === 1);
  const countLayers = () =>
    measureDepthComplexity(
      frame,
      primitives.map((primitive) => ({
        primitive,
        cull: primitive.operation === 'intersection' ? ('back' as const) : ('front' as const),
      })),
      productRect,
    );
  const countSubtracted = () =>
    measureDepthComplexity(
      frame,
      primitives
        .filter((p) => p.operation === 'subtraction')
        .map((primitive) => ({ primitive, cull: 'back' as const })),
      productRect,
    );
  const variantOption = options.goldfeatherVariant ?? 'auto';
  if (!convex && variantOption === 'per-primitive')
    throw new CSGError(
      "goldfeatherVariant 'per-primitive' needs convex primitives; concave ones need 'layered' (or 'auto')",
    );
  // Layers of potentially visible faces: at most the footprints' bound weighted by convexity, exactly the stencil count.
  const layerBound = layerFootprintBound(frame, primitives, productRect);
  const layeredPlan = (why: string) => {
    if (strategy === 'stencil' && layerBound >= stencilSaturation)
      return {
        algorithm: 'goldfeather' as const,
        variant: 'layered' as const,
        planned: layerBound,
        reason: `${why}; ${uncountedNote(layerBound, 'layers')}, each layer read back to end at the first without a next one`,
        depthComplexity: 'none' as const,
        endByReadback: true,
      };
    const k = strategy === 'stencil' ? countLayers() : undefined;
    return {
      algorithm: 'goldfeather' as const,
      variant: 'layered' as const,
      planned: k ?? layerBound,
      reason: why,
      depthComplexity: strategy,
      ...(k !== undefined ? { k } : {}),
    };
  };
  // Where the footprints allow 255 or more, an 8-bit count may saturate, and a count that large would plan more rounds
  // (layers) than a readback-ended run needs: it is skipped, and the run ends by readback instead.
  const uncountable = (bound: number) => bound >= stencilSaturation;
  if (!convex) return layeredPlan(reason);
  if (requested === 'goldfeather' && variantOption === 'layered') return layeredPlan(`${reason} (layered)`);
  const gfBatches = primitiveBatches(primitives, rectOf, productRect);
  const gf = goldfeatherDraws(primitives, gfBatches, rectOf, (p) => countsOwnParity(frame, p));
  const intersected = primitives.filter((p) => p.operation === 'intersection').length;
  const { batches, footprintDepth: scsBound } = scsBatches(frame, primitives);
  const scs = (k: number) => scsDraws(intersected, batches, k);
  const layered = (k: number) => layeredDraws(primitives.length, candidates.length, k);

  if (algorithm === 'scs' && requested === 'scs') {
    // Counting can only shorten the sequence below the footprints' bound.
    if (strategy === 'stencil' && scsBound <= 1) {
      return {
        algorithm,
        planned: scsBound,
        reason: `${reason}; k ≤ ${scsBound} from the footprints, not counted`,
        depthComplexity: 'none',
        estimates: { scs: scs(scsBound) },
      };
    }
    if (strategy === 'stencil' && uncountable(scsBound)) {
      return {
        algorithm,
        planned: scsBound,
        reason: `${reason}; ${uncountedNote(scsBound, 'rounds')}, ${readbackEnd}`,
        depthComplexity: 'none',
        endByReadback: true,
        estimates: { scs: scs(Math.min(queryTerminatedRounds, scsBound)) },
      };
    }
    const k = strategy === 'stencil' ? countSubtracted() : undefined;
    return {
      algorithm,
      planned: Math.min(k ?? scsBound, scsBound),
      reason,
      depthComplexity: strategy,
      estimates: { scs: scs(k ?? scsBound) },
      ...(k !== undefined ? { k } : {}),
    };
  }
  if (requested === 'goldfeather') {
    const perPrimitive = { algorithm, variant: 'per-primitive' as const, planned: 0, estimates: { goldfeather: gf } };
    if (variantOption === 'per-primitive')
      return {
        ...perPrimitive,
        reason: `${reason} (per-primitive, ${gfBatches.length} batches)`,
        depthComplexity: 'none',
      };
    if (strategy === 'none')
      return {
        ...perPrimitive,
        reason: `${reason}; per-primitive without depth complexity (${gfBatches.length} batches)`,
        depthComplexity: strategy,
      };
    const skip = strategy === 'stencil' && uncountable(layerBound);
    const k = strategy === 'stencil' && !skip ? countLayers() : undefined;
    const layers = k ?? layerBound;
    const variant = layered(layers) < gf ? 'layered' : 'per-primitive';
    const why = `${reason}; ${variant}: ${k !== undefined ? `k = ${k}` : `at most ${layers}`} layers × ${primitives.length} primitives ≈ ${layered(layers)} draws ${variant === 'layered' ? '<' : '≥'} ${gf} per-primitive in ${gfBatches.length} batches`;
    return {
      algorithm,
      variant,
      planned: variant === 'layered' ? layers : 0,
      reason: skip ? `${why}; ${uncountedNote(layerBound, 'layers')}` : why,
      depthComplexity: skip ? 'none' : strategy,
      estimates: { goldfeather: gf, layered: layered(layers) },
      ...(k !== undefined ? { k } : {}),
      ...(skip && variant === 'layered' ? { endByReadback: true } : {}),
    };
  }
  // auto, all convex: SCS unless per-primitive Goldfeather needs fewer draws.
  const scsBest = scs(Math.min(1, scsBound));
  const decide = (k: number, measured: boolean) => {
    const chosen = gf < scs(k) ? ('goldfeather' as const) : ('scs' as const);
    const kText = measured ? `k = ${k}` : `k ≤ ${k} (footprints)`;
    const why = `${chosen}: ${primitives.length} convex primitives; ${chosen === 'scs' ? `SCS ≈ ${scs(k)} draws (${batches.length} batches of subtracted, ${kText}) ≤ Goldfeather ≈ ${gf}` : `Goldfeather ≈ ${gf} draws (${gfBatches.length} batches) < SCS ≈ ${scs(k)} (${kText})`}`;
    return chosen === 'scs'
      ? { algorithm: chosen, planned: Math.min(k, scsBound), reason: why }
      : { algorithm: chosen, variant: 'per-primitive' as const, planned: 0, reason: why };
  };
  if (strategy === 'stencil') {
    if (gf < scsBest) {
      return {
        ...decide(1, true),
        reason: `goldfeather: ${primitives.length} convex primitives; Goldfeather ≈ ${gf} draws (${gfBatches.length} batches) < SCS even with k = 1 (≈ ${scsBest}), so k was not counted`,
        depthComplexity: 'none',
        estimates: { goldfeather: gf, scs: scsBest },
      };
    }
    // Counting can only shorten SCS's sequence below the footprints' bound.
    if (scsBound <= 1)
      return {
        ...decide(scsBound, false),
        depthComplexity: 'none',
        estimates: { goldfeather: gf, scs: scs(scsBound) },
      };
    if (uncountable(scsBound)) {
      // SCS ended by a readback per round costs the rounds the image needs, as with queries.
      const rounds = Math.min(queryTerminatedRounds, scsBound);
      const chosen = decide(rounds, false);
      return chosen.algorithm === 'scs'
        ? {
            algorithm: 'scs',
            planned: scsBound,
            reason: `scs: ${primitives.length} convex primitives, ${uncountedNote(scsBound, 'rounds')}; SCS ≈ ${scs(rounds)} draws weighed at ${rounds} rounds ≤ Goldfeather ≈ ${gf}; ${readbackEnd}`,
            depthComplexity: 'none',
            endByReadback: true,
            estimates: { goldfeather: gf, scs: scs(rounds) },
          }
        : { ...chosen, depthComplexity: 'none', estimates: { goldfeather: gf, scs: scs(rounds) } };
    }
    const k = countSubtracted();
    return { ...decide(k, true), depthComplexity: 'stencil', k, estimates: { goldfeather: gf, scs: scs(k) } };
  }
  if (strategy === 'occlusion-query') {
    // Same-frame queries end SCS's sequence once a whole round of batches changes nothing, so it costs the
    // rounds the image needs, not the footprints' bound; per-primitive Goldfeather has nothing they could shorten.
    const rounds = Math.min(queryTerminatedRounds, scsBound);
    const chosen = gf < scs(rounds) ? ('goldfeather' as const) : ('scs' as const);
    const weighed = `SCS ≈ ${scs(rounds)} draws with same-frame queries (${batches.length} batches of subtracted, weighed at ${rounds} rounds; the footprints allow ${scsBound})`;
    const perPrimitive = `per-primitive Goldfeather ≈ ${gf} draws (${gfBatches.length} batches of ${primitives.length} primitives)`;
    const estimates = { goldfeather: gf, scs: scs(rounds) };
    if (chosen === 'scs') {
      // A sequence the footprints already bound to as few rounds gains nothing from a synchronous query per subtraction.
      const useless = scsBound <= queryTerminatedRounds;
      return {
        algorithm: chosen,
        planned: scsBound,
        reason: `scs: ${primitives.length} convex primitives; ${weighed} ≤ ${perPrimitive}${useless ? `; the occlusion queries are not used: the footprints bound the sequence to ${scsBound} round(s), fewer than queries could save` : ''}`,
        depthComplexity: useless ? 'none' : strategy,
        estimates,
      };
    }
    return {
      algorithm: chosen,
      variant: 'per-primitive',
      planned: 0,
      reason: `goldfeather: ${primitives.length} convex primitives; ${perPrimitive} < ${weighed}; the occlusion queries are not used (per-primitive Goldfeather has no schedule they could shorten)`,
      depthComplexity: 'none',
      estimates,
    };
  }
  // 'none' plans with the footprints' bound.
  const d = decide(scsBound, false);
  return { ...d, depthComplexity: 'none', estimates: { goldfeather: gf, scs: scs(scsBound) } };
}

/** Layered Goldfeather's layers of potentially visible faces by the footprints: their most over one pixel, weighted by convexity, at most 255. */
function layerFootprintBound(
  frame: CSGFrame,
  primitives: readonly Primitive[],
  productRect: readonly [number, number, number, number],
): number {
  const rectOf = (p: Primitive) => frame.bounds.get(p)!.rect;
  const candidates = primitives.filter((p) => rectsOverlap(rectOf(p), productRect));
  return Math.min(
    255,
    footprintDepth(
      candidates.map((p) => intersectRects([rectOf(p), productRect], frame.viewport[2], frame.viewport[3])),
      candidates.map((p) => p.convexity),
    ),
  );
}

/**
 * The rounds of SCS's subtraction sequence `auto` expects when same-frame occlusion
 * queries end it: on OpenCSG's example scenes the sequence stopped after 1–3.5 rounds
 * of the batches (bench/csg-exact-bench.ts), however deep the footprints overlap.
 */
const queryTerminatedRounds = 3;

/** An 8-bit stencil count stops here: the depth complexity is this or more. */
const stencilSaturation = 255;

const uncountedNote = (bound: number, what: 'rounds' | 'layers') =>
  `not counted by stencil: the footprints allow ${bound} ${what}, where an 8-bit count may saturate at ${stencilSaturation}`;

const readbackEnd =
  "planned for the footprints' bound and ended by a 1-pixel readback after the first round that writes no depth";

/**
 * The algorithm `requested` resolves to before any footprint is weighed: Goldfeather
 * for concave products (SCS cannot render them; asking for SCS throws). For an
 * all-convex product under 'auto' the 'scs' returned is provisional: renderCSG weighs
 * the draw estimates of SCS and Goldfeather and reports the final choice and both
 * estimates in {@link CSGReport}.
 */
export function chooseAlgorithm(
  primitives: readonly Primitive[],
  requested: CSGAlgorithm,
): {
  /** The algorithm before the footprints are weighed. */
  algorithm: 'goldfeather' | 'scs';
  /** Why, in a sentence. */
  reason: string;
} {
  const concave = primitives.filter((p) => p.convexity > 1).length;
  if (requested === 'scs') {
    if (concave > 0)
      throw new CSGError(
        `SCS handles convex primitives only, but ${concave} primitive(s) have convexity > 1; use 'goldfeather' or 'auto'`,
      );
    return { algorithm: 'scs', reason: 'requested' };
  }
  if (requested === 'goldfeather') return { algorithm: 'goldfeather', reason: 'requested' };
  if (concave > 0)
    return {
      algorithm: 'goldfeather',
      reason: `goldfeather: ${concave} of ${primitives.length} primitives are concave, which SCS cannot render`,
    };
  return {
    algorithm: 'scs',
    reason: `scs or goldfeather: all ${primitives.length} primitives are convex; renderCSG weighs their draws from the footprints`,
  };
}
