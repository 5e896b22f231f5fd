/**
 * The TechniqueProcessor: collects the passes the frame's
 * techniques request, has the planner order them, and runs them. Per pass every
 * participating technique prepares (results OR-ed: one true is enough to traverse),
 * each shape is filtered and prepared by all of them (results AND-ed: one false
 * skips it), drawn, and finished in reverse order; then the techniques may request
 * further passes, which are planned into the rest of the frame.
 */
import { Attribute } from '../../scene/attribute.js';
import { Group } from '../../scene/group.js';
import type { SceneNode } from '../../scene/node.js';
import type { Shape } from '../../scene/shape.js';
import type { Engine } from './engine.js';
import type { PassCuller } from '../culling/pass-culling.js';
import type { PassDeclaration } from './pass-declaration.js';
import { RenderStateStackError } from '../../gl/render-state.js';
import { PassPlanningError, planPasses, type PassRequest, type StencilAllocation } from './pass-planner.js';
import { type ActivePass, Technique, type TechniqueFrame } from './technique.js';
import { type RecordedShape, recordedShape } from './draw-item.js';

/** Whether any of `requests` declares a stencil name among its reads or writes. */
function usesStencil(requests: readonly Request[]): boolean {
  return requests.some(({ declaration: d }) =>
    [...(d.reads ?? []), ...(d.writes ?? [])].some((r) => r.kind === 'stencil'),
  );
}

/** What the processor needs from the renderer that drives it. */
export interface ProcessorTarget {
  /** The graph to traverse in each pass. */
  readonly root: SceneNode;
  /** The evaluation context for the traversals. */
  readonly engine: Engine;
  /** Bits of the stencil buffer the planner may allocate. */
  readonly stencilBits: number;
  /** Draws one shape with the engine's current state in `pass`. */
  drawShape(shape: Shape, engine: Engine, pass: ActivePass): void;
  /**
   * Records and replays the traversals of full-shading passes in which no technique
   * looks at single shapes (see `TraversalRecorder`), drawing each instance with
   * `drawInstance`; absent: every pass traverses the graph.
   */
  readonly traversals?: {
    /** The renderer's recorded traversal of its root. */
    readonly recorder: TraversalRecorder;
    /** Draws a recorded instance in `pass`, as `drawShape` draws a shape with the engine's state. */
    drawInstance(instance: RecordedShape, pass: ActivePass): void;
    /**
     * Draws the recorded `instances` in `pass` as `drawInstance` would draw each one
     * `cull` leaves (a renderer may keep what the draws sent: `DrawLists`), returning how
     * many it drew; absent: the processor draws them one by one.
     */
    replay?(instances: readonly RecordedShape[], pass: ActivePass, cull: PassCuller | null): number;
  };
  /**
   * The culler of a pass, given what its evaluators keep from culling; null or
   * absent: the pass culls nothing.
   */
  cullerFor?(
    declaration: PassDeclaration,
    keep: readonly ((shape: Shape, engine: Engine) => boolean)[],
  ): PassCuller | null;
  /**
   * Called when a pass has drawn everything, before its techniques finish it; `aborted`
   * when it ends by an exception, so deferred drawing is dropped, not done.
   */
  endPass?(pass: ActivePass, aborted: boolean): void;
  /** Clears the stencil bits of `mask` (bits another name used earlier in the frame). */
  clearStencil(mask: number): void;
  /**
   * Clears the frame before its first pass, the stencil only when `stencil` (a pass of
   * the plan declares a stencil name); absent: the caller cleared. Should a pass
   * requested later declare one, the processor clears the stencil then.
   */
  clearFrame?(stencil: boolean): void;
  /** Depth of the render-state stack, to prove every pass pops what it pushed. */
  stateDepth(): number;
}

/** What one pass of a frame did, for `explain()` and the frame statistics. */
export interface PassReport {
  /** The pass's name. */
  readonly name: string;
  /** Label of the technique that requested it. */
  readonly technique: string;
  /** Its pass type. */
  readonly type: PassDeclaration['type'];
  /** Why it ran, as its technique said. */
  readonly reason: string;
  /** What it read. */
  readonly reads: PassDeclaration['reads'];
  /** What it wrote. */
  readonly writes: PassDeclaration['writes'];
  /** Labels of the techniques that joined it. */
  readonly joined: readonly string[];
  /** False when every participant's `preparePass` declined the traversal. */
  readonly traversed: boolean;
  /** Shapes drawn, by the traversal or from a technique's own list. */
  readonly shapesDrawn: number;
  /** Shapes some participant's prepareEval filtered out. */
  readonly shapesFiltered: number;
  /** Shapes left out because they lie outside the pass's view (never given to prepareEval). */
  readonly shapesCulled: number;
  /** What the pass culled by ("the camera's view", a light frustum), or why it culled nothing; undefined with culling off. */
  readonly culling?: string;
  /** Why a technique skipped the pass, when it did. */
  readonly skipped?: string;
  /** True when the pass drew the shape instances recorded by an earlier traversal instead of traversing. */
  readonly replayed: boolean;
}

/** A frame as the processor ran it. */
export interface FrameReport {
  /** The passes in the order they ran. */
  readonly passes: readonly PassReport[];
  /** Where each stencil name's bits were. */
  readonly stencil: ReadonlyMap<string, StencilAllocation>;
}

type Request = PassRequest<Technique>;

/**
 * Whether a technique leaves every shape of a pass to the shading: it keeps the base
 * class's per-shape hooks, so a recorded traversal may stand in for the graph.
 */
function looksAtNoShape(t: Technique): boolean {
  const base = Technique.prototype;
  return (
    t.prepareEval === base.prepareEval &&
    t.render === base.render &&
    t.finishEval === base.finishEval &&
    t.cullingExemption === base.cullingExemption
  );
}

/** Runs the techniques of one frame. */
export class TechniqueProcessor {
  /** A processor for one frame of these techniques. */
  constructor(private readonly techniques: readonly Technique[]) {}

  /** Evaluates the frame: start, then pass after pass, then stop. */
  run(target: ProcessorTarget): FrameReport {
    const requests: Request[] = [];
    const joins = new Map<string, Technique[]>();
    const filters: Technique[] = [];
    // Passes can be requested while the plan is open: in start() and in nextPass().
    const frameFor = (technique: Technique, into: Request[] | null): TechniqueFrame => ({
      requestPass: (declaration) => {
        if (!into) {
          throw new PassPlanningError(
            `${technique.label} requested pass "${declaration.name}" while a pass runs; request passes in start() or nextPass()`,
          );
        }
        into.push({ declaration, owner: technique });
      },
      joinPass: (passName) => {
        if (!into)
          throw new PassPlanningError(
            `${technique.label} joined pass "${passName}" while a pass runs; join in start() or nextPass()`,
          );
        joins.set(passName, [...(joins.get(passName) ?? []), technique]);
      },
      filterEveryPass: () => {
        if (!into)
          throw new PassPlanningError(
            `${technique.label} asked to filter every pass while a pass runs; ask in start()`,
          );
        if (!filters.includes(technique)) filters.push(technique);
      },
    });
    for (const t of this.techniques) t.start(frameFor(t, requests));
    let plan = planPasses(requests, target.stencilBits);
    this.checkJoins(joins, requests);
    // A frame no pass of which uses the stencil need not clear it.
    let stencilCleared = usesStencil(requests);
    target.clearFrame?.(stencilCleared);
    const reports: PassReport[] = [];
    try {
      for (let index = 0; index < plan.passes.length; index++) {
        const request = plan.passes[index]!;
        const participants = [request.owner, ...(joins.get(request.declaration.name) ?? [])];
        const evaluators = [...participants, ...filters.filter((t) => !participants.includes(t))];
        const report = this.runPass(
          request,
          participants,
          evaluators,
          plan.stencil,
          plan.stencilClears.get(request.declaration.name) ?? [],
          target,
          (t) => frameFor(t, null),
        );
        reports.push(report.report);
        const more: Request[] = [];
        for (const t of participants) t.nextPass(report.active, frameFor(t, more));
        if (more.length > 0) {
          requests.push(...more);
          plan = this.replan(requests, plan.passes.slice(0, index + 1), plan.stencil, target.stencilBits);
          this.checkJoins(joins, requests);
          if (target.clearFrame && !stencilCleared && usesStencil(more)) {
            target.clearStencil(0xff);
            stencilCleared = true;
          }
        }
      }
    } finally {
      for (const t of this.techniques) t.stop();
    }
    return { passes: reports, stencil: plan.stencil };
  }

  private checkJoins(joins: ReadonlyMap<string, readonly Technique[]>, requests: readonly Request[]): void {
    for (const [name, techniques] of joins) {
      if (!requests.some((r) => r.declaration.name === name)) {
        throw new PassPlanningError(
          `${techniques.map((t) => t.label).join(', ')} joined pass "${name}", which no technique of this frame requested`,
        );
      }
    }
  }

  private runPass(
    request: Request,
    participants: readonly Technique[],
    evaluators: readonly Technique[],
    stencil: ReadonlyMap<string, StencilAllocation>,
    clears: readonly string[],
    target: ProcessorTarget,
    frameFor: (t: Technique) => TechniqueFrame,
  ): { active: ActivePass; report: PassReport } {
    const { declaration } = request;
    let shapesDrawn = 0;
    let shapesFiltered = 0;
    let skipped: string | undefined;
    let replayed = false;
    const active: ActivePass = {
      declaration,
      name: declaration.name,
      type: declaration.type,
      owner: request.owner,
      joined: participants.slice(1),
      stencil: (name) => {
        const declared = [...(declaration.reads ?? []), ...(declaration.writes ?? [])].some(
          (r) => r.kind === 'stencil' && r.name === name,
        );
        const allocation = declared ? stencil.get(name) : undefined;
        if (!allocation)
          throw new PassPlanningError(
            `pass "${declaration.name}" uses stencil "${name}" without declaring it in its reads or writes`,
          );
        return allocation;
      },
      get shapesDrawn() {
        return shapesDrawn;
      },
      noteDrawn: (count) => {
        shapesDrawn += count;
      },
      skip: (why) => {
        skipped = why;
      },
    };
    for (const name of clears) target.clearStencil(stencil.get(name)!.mask);
    const stateDepth = target.stateDepth();
    let traverse = false;
    let culler: PassCuller | null = null;
    const prepared: Technique[] = [];
    let completed = false;
    try {
      for (const t of participants) {
        traverse = t.preparePass(active, frameFor(t)) || traverse;
        prepared.push(t);
      }
      if (traverse) {
        const { engine } = target;
        const ignored = declaration.ignoredAttributeTypes ?? [];
        const extra = declaration.attributes ?? [];
        const keep = evaluators.map((t) => t.cullingExemption(active)).filter((k) => k !== null);
        culler = target.cullerFor?.(declaration, keep) ?? null;
        const cull = culler;
        const traversals =
          declaration.type === 'full-shading' &&
          extra.length === 0 &&
          ignored.length === 0 &&
          keep.length === 0 &&
          (!cull || cull.replayable) &&
          evaluators.every(looksAtNoShape)
            ? target.traversals
            : undefined;
        const root = target.root;
        const recorded = traversals?.recorder.instances(root);
        if (recorded && traversals!.replay) {
          replayed = true;
          shapesDrawn += traversals!.replay(recorded, active, cull);
        } else if (recorded) {
          replayed = true;
          for (let i = 0; i < recorded.length; i++) {
            const instance = recorded[i]!;
            if (cull && !cull.instance(i, instance.shape)) continue;
            traversals!.drawInstance(instance, active);
            shapesDrawn++;
          }
        } else {
          // Recorded only by a traversal that meets every instance: it enters culled groups.
          const recording = traversals?.recorder.shouldRecord(root) ? ([] as RecordedShape[]) : undefined;
          const version = root.deepVersion();
          for (const a of extra) engine.pushAttribute(a);
          try {
            engine.traverse(root, {
              enter: (node) => {
                if (node instanceof Attribute && ignored.includes(node.attributeType)) return false;
                if (cull && !recording && node instanceof Group && !cull.enterGroup(node)) return false;
                return undefined;
              },
              shape: (shape, e) => {
                if (recording) {
                  const instance = recordedShape(shape, e);
                  recording.push(instance);
                  if (cull && !cull.shape(shape, e)) return;
                  traversals!.drawInstance(instance, active);
                  shapesDrawn++;
                  return;
                }
                if (cull && !cull.shape(shape, e)) return;
                const evaluated: Technique[] = [];
                try {
                  for (const t of evaluators) {
                    if (!t.prepareEval(active, shape, e)) {
                      shapesFiltered++;
                      return;
                    }
                    evaluated.push(t);
                  }
                  if (!participants.some((t) => t.render(active, shape, e))) target.drawShape(shape, e, active);
                  shapesDrawn++;
                } finally {
                  for (const t of evaluated.reverse()) t.finishEval(active, shape, e);
                }
              },
            });
          } finally {
            for (let i = extra.length; i > 0; i--) engine.popAttribute();
          }
          if (recording) traversals!.recorder.store(root, version, recording);
        }
      }
      completed = true;
    } finally {
      target.endPass?.(active, !completed);
      for (const t of prepared.reverse()) t.finishPass(active, frameFor(t));
    }
    const leaked = target.stateDepth() - stateDepth;
    if (leaked !== 0) {
      throw new RenderStateStackError(
        `pass "${declaration.name}" of ${request.owner.label} left ${leaked > 0 ? `${leaked} render state(s) pushed` : `${-leaked} render state(s) popped too many`}; pop in finishPass/finishEval what preparePass/prepareEval pushed`,
      );
    }
    return {
      active,
      report: {
        name: declaration.name,
        technique: request.owner.label,
        type: declaration.type,
        reason: declaration.reason ?? '',
        reads: declaration.reads ?? [],
        writes: declaration.writes ?? [],
        joined: participants.slice(1).map((t) => t.label),
        traversed: traverse,
        shapesDrawn,
        shapesFiltered,
        shapesCulled: culler?.culled ?? 0,
        replayed,
        ...(skipped !== undefined ? { skipped } : {}),
        ...(culler
          ? { culling: culler.volume }
          : target.cullerFor && declaration.culling?.kind === 'none'
            ? { culling: `none: ${declaration.culling.why}` }
            : {}),
      },
    };
  }

  // Passes requested during the frame are planned into what is left of it; passes that
  // already ran and stencil bits already handed out must stay as they were.
  private replan(
    requests: readonly Request[],
    done: readonly Request[],
    stencil: ReadonlyMap<string, StencilAllocation>,
    stencilBits: number,
  ) {
    const plan = planPasses(requests, stencilBits);
    done.forEach((request, i) => {
      if (plan.passes[i] !== request) {
        const late = plan.passes.slice(0, done.length).find((p) => !done.includes(p))!;
        throw new PassPlanningError(
          `pass "${late.declaration.name}" of ${late.owner.label} was requested after pass "${request.declaration.name}" of ${request.owner.label} ran, but would have to run before it`,
        );
      }
    });
    for (const [name, allocation] of stencil) {
      const now = plan.stencil.get(name);
      if (now && now.mask !== allocation.mask) {
        throw new PassPlanningError(
          `passes requested during the frame would move stencil "${name}" to other bits after they were used`,
        );
      }
    }
    return plan;
  }
}

/*
 * Recorded traversals: a pass in which no technique looks at single shapes meets the
 * same shape instances with the same attributes in every frame while the scene stands
 * still, so the processor draws such passes from a list recorded once instead of walking
 * the graph again. The list is the scene's, not a view's: a moving camera replays it
 * too, and culling still runs per pass. It is recorded only once the root's deep version
 * has stood for a frame, so a scene that changes every frame pays nothing.
 */
/** One renderer's recorded traversal of its last root. */
export class TraversalRecorder {
  /** The root and deep version of the last frame. */
  private seen: { root: SceneNode; version: number } | undefined;
  private standing = false;
  private recorded: { root: SceneNode; version: number; instances: readonly RecordedShape[] } | undefined;

  /** Called once per frame: notes whether `root` stood still since the last frame. */
  beginFrame(root: SceneNode): void {
    const version = root.deepVersion();
    this.standing = this.seen?.root === root && this.seen.version === version;
    this.seen = { root, version };
    // A list of another version can never be replayed again: let it go.
    if (this.recorded && (this.recorded.root !== root || this.recorded.version !== version)) this.recorded = undefined;
  }

  /** The instances recorded for `root` as it is now, in traversal order; undefined when there are none. */
  instances(root: SceneNode): readonly RecordedShape[] | undefined {
    const r = this.recorded;
    return r?.root === root && r.version === root.deepVersion() ? r.instances : undefined;
  }

  /** Whether a traversal of `root` should be recorded now: it stood still since the last frame. */
  shouldRecord(root: SceneNode): boolean {
    return this.standing && this.seen?.root === root && this.seen.version === root.deepVersion();
  }

  /** Keeps the instances a complete traversal of `root` at `version` met. */
  store(root: SceneNode, version: number, instances: readonly RecordedShape[]): void {
    if (root.deepVersion() === version) this.recorded = { root, version, instances };
  }

  /** Forgets everything (the renderer is disposed). */
  clear(): void {
    this.seen = undefined;
    this.recorded = undefined;
    this.standing = false;
  }
}
