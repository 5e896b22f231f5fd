/**
 * The TechniqueProcessor (§6.3.2, Abb. 25–26, 30): collects the passes the frame's
 * techniques request, has the planner order them, and runs them. Per pass every
 * participating technique prepares (results OR-ed: one true is enough to traverse),
 * each shape is filtered and prepared by all of them (results AND-ed: one false
 * skips it), drawn, and finished in reverse order; then the techniques may request
 * further passes, which are planned into the rest of the frame.
 */
import type { SceneNode } from '../scene/node.js';
import type { Shape } from '../scene/shape.js';
import type { Engine } from './engine.js';
import type { PassDeclaration } from './pass-declaration.js';
import { PassPlanningError, planPasses, type PassRequest, type StencilAllocation } from './pass-planner.js';
import type { ActivePass, Technique, TechniqueFrame } from './technique.js';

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
}

/** What one pass of a frame did, for `explain()` and the frame statistics. */
export interface PassReport {
  readonly name: string;
  readonly technique: string;
  readonly type: PassDeclaration['type'];
  readonly reason: string;
  readonly reads: PassDeclaration['reads'];
  readonly writes: PassDeclaration['writes'];
  readonly joined: readonly string[];
  /** False when every participant's `preparePass` declined the traversal. */
  readonly traversed: boolean;
  readonly shapesDrawn: number;
  readonly shapesFiltered: number;
}

/** A frame as the processor ran it. */
export interface FrameReport {
  readonly passes: readonly PassReport[];
  readonly stencil: ReadonlyMap<string, StencilAllocation>;
}

type Request = PassRequest<Technique>;

/** Runs the techniques of one frame. */
export class TechniqueProcessor {
  constructor(private readonly techniques: readonly Technique[]) {}

  /** Evaluates the frame: start, then pass after pass, then stop. */
  run(target: ProcessorTarget): FrameReport {
    const requests: Request[] = [];
    const joins = new Map<string, Technique[]>();
    const frameFor = (technique: Technique, into: Request[]): TechniqueFrame => ({
      requestPass: (declaration) => into.push({ declaration, owner: technique }),
      joinPass: (passName) => joins.set(passName, [...(joins.get(passName) ?? []), technique]),
    });
    for (const t of this.techniques) t.start(frameFor(t, requests));
    let plan = planPasses(requests, target.stencilBits);
    const reports: PassReport[] = [];
    try {
      for (let index = 0; index < plan.passes.length; index++) {
        const request = plan.passes[index]!;
        const participants = [request.owner, ...(joins.get(request.declaration.name) ?? [])];
        const report = this.runPass(request, participants, plan.stencil, target, (t) => frameFor(t, requests));
        reports.push(report.report);
        const more: Request[] = [];
        for (const t of participants) t.nextPass(report.active, frameFor(t, more));
        if (more.length > 0) {
          requests.push(...more);
          plan = this.replan(requests, plan.passes.slice(0, index + 1), plan.stencil, target.stencilBits);
        }
      }
    } finally {
      for (const t of this.techniques) t.stop();
    }
    return { passes: reports, stencil: plan.stencil };
  }

  private runPass(
    request: Request, participants: readonly Technique[], stencil: ReadonlyMap<string, StencilAllocation>,
    target: ProcessorTarget, frameFor: (t: Technique) => TechniqueFrame,
  ): { active: ActivePass; report: PassReport } {
    const { declaration } = request;
    let shapesDrawn = 0;
    let shapesFiltered = 0;
    const active: ActivePass = {
      declaration,
      name: declaration.name,
      type: declaration.type,
      owner: request.owner,
      joined: participants.slice(1),
      stencil: (name) => {
        const allocation = stencil.get(name);
        if (!allocation) throw new PassPlanningError(`pass "${declaration.name}" uses stencil "${name}" without declaring it`);
        return allocation;
      },
      get shapesDrawn() { return shapesDrawn; },
      noteDrawn: (count) => { shapesDrawn += count; },
    };
    let traverse = false;
    for (const t of participants) traverse = t.preparePass(active, frameFor(t)) || traverse;
    try {
      if (traverse) {
        target.engine.traverse(target.root, {
          shape: (shape, engine) => {
            const prepared: Technique[] = [];
            try {
              for (const t of participants) {
                if (!t.prepareEval(active, shape, engine)) { shapesFiltered++; return; }
                prepared.push(t);
              }
              if (!participants.some((t) => t.render(active, shape, engine))) target.drawShape(shape, engine, active);
              shapesDrawn++;
            } finally {
              for (const t of prepared.reverse()) t.finishEval(active, shape, engine);
            }
          },
        });
      }
    } finally {
      for (const t of [...participants].reverse()) t.finishPass(active, frameFor(t));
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
      },
    };
  }

  // Passes requested during the frame are planned into what is left of it; passes that
  // already ran and stencil bits already handed out must stay as they were.
  private replan(
    requests: readonly Request[], done: readonly Request[], stencil: ReadonlyMap<string, StencilAllocation>, stencilBits: number,
  ) {
    const plan = planPasses(requests, stencilBits);
    done.forEach((request, i) => {
      if (plan.passes[i] !== request) {
        const late = plan.passes.slice(0, done.length).find((p) => !done.includes(p))!;
        throw new PassPlanningError(`pass "${late.declaration.name}" of ${late.owner.label} was requested after pass "${request.declaration.name}" of ${request.owner.label} ran, but would have to run before it`);
      }
    });
    for (const [name, allocation] of stencil) {
      const now = plan.stencil.get(name);
      if (now && now.mask !== allocation.mask) {
        throw new PassPlanningError(`passes requested during the frame would move stencil "${name}" to other bits after they were used`);
      }
    }
    return plan;
  }
}
