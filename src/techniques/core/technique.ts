/**
 * Global rendering techniques: one class per algorithm. A technique requests
 * its passes with declarations in `start` (and may request more in `nextPass`), sets
 * up each pass in `preparePass`, filters and prepares single shapes in
 * `prepareEval`, and undoes what it changed in `finishEval` / `finishPass`. The
 * processor calls these in this order.
 */
import type { Shape } from '../../scene/shape.js';
import type { Engine } from './engine.js';
import type { PassDeclaration, PassType } from './pass-declaration.js';
import type { StencilAllocation } from './pass-planner.js';

/** A pass while it runs: its declaration, its owner and where its stencil bits are. */
export interface ActivePass {
  /** The declaration the pass was requested with. */
  readonly declaration: PassDeclaration;
  /** `declaration.name`. */
  readonly name: string;
  /** `declaration.type`. */
  readonly type: PassType;
  /** The technique that requested the pass. */
  readonly owner: Technique;
  /** Other techniques taking part in this pass (combined passes). */
  readonly joined: readonly Technique[];
  /** The bits the planner gave a stencil name this frame. */
  stencil(name: string): StencilAllocation;
  /** Shapes drawn in this pass so far. */
  readonly shapesDrawn: number;
  /** Counts shapes a technique drew outside the traversal (a sorted list, say). */
  noteDrawn(count: number): void;
  /** Says why the pass does nothing this frame (its effect lies outside every view), for explain(). */
  skip(why: string): void;
}

/** What a technique can do with the frame while it runs. */
export interface TechniqueFrame {
  /** Requests a pass for this technique; the planner decides when it runs. */
  requestPass(declaration: PassDeclaration): void;
  /** Lets this technique take part in another technique's pass (e.g. highlighting in a mirrored pass). */
  joinPass(passName: string): void;
  /**
   * Calls this technique's `prepareEval`/`finishEval` for every shape of every pass of
   * the frame, as a filter (its other hooks run only in its own and joined passes).
   */
  filterEveryPass(): void;
}

/** Base of all global techniques. Every hook has a neutral default. */
export abstract class Technique {
  /** Names the technique and the attribute it evaluates, for plans and errors. */
  abstract get label(): string;

  /** Requests the frame's first passes. */
  start(_frame: TechniqueFrame): void {}

  /** Sets up a pass; returning false skips the traversal (results are OR-ed over a combined pass). */
  preparePass(_pass: ActivePass, _frame: TechniqueFrame): boolean {
    return true;
  }

  /** Filters or prepares one shape; returning false skips it (results are AND-ed). */
  prepareEval(_pass: ActivePass, _shape: Shape, _engine: Engine): boolean {
    return true;
  }

  /**
   * Draws the shape itself and returns true, for passes the standard shading does not
   * cover (non-shading and geometry-only passes); returns false to leave it to the shader.
   */
  render(_pass: ActivePass, _shape: Shape, _engine: Engine): boolean {
    return false;
  }

  /**
   * Shapes this technique needs in `pass` even when they lie outside the pass's view
   * (it draws beyond their bounds: an outline widened in screen space), or null when
   * culling may leave out anything. Asked once per pass, before its traversal.
   */
  cullingExemption(_pass: ActivePass): ((shape: Shape, engine: Engine) => boolean) | null {
    return null;
  }

  /** Undoes what `prepareEval` changed for the shape. */
  finishEval(_pass: ActivePass, _shape: Shape, _engine: Engine): void {}

  /** Undoes what `preparePass` changed. */
  finishPass(_pass: ActivePass, _frame: TechniqueFrame): void {}

  /** After the pass: may request further passes. */
  nextPass(_pass: ActivePass, _frame: TechniqueFrame): void {}

  /** The frame is done. */
  stop(): void {}
}
