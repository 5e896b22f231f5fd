/**
 * Local techniques — not a GLSL shader: evaluates
 * the shapes under one surface-shading attribute, possibly several times each (one
 * pass per light, say). Exactly one local technique is responsible for a shape: the
 * one of the innermost surface-shading attribute. Entering a nested attribute pauses
 * the outer technique, leaving it resumes it (`ShaderScheduler`). Pass types tell a
 * shader whether it applies; where it does not, the StandardShader draws.
 */
import type { DrawItem } from '../core/draw-item.js';
import type { PassType } from '../core/pass-declaration.js';
import type { PassView } from '../core/pass-view.js';
import type { ShadingOptions } from './options.js';
import type { ActivePass } from '../core/technique.js';

/** Base of local techniques. Every hook but `eval` has a neutral default. */
export abstract class Shader {
  /** Names the shader (and its attribute) in plans and errors. */
  abstract get label(): string;

  /** Whether it evaluates its shapes in passes of this type; otherwise the StandardShader does. */
  isApplicable(passType: PassType): boolean {
    return passType === 'full-shading' || passType === 'single-light';
  }

  /** It becomes responsible for shapes in `pass`. */
  start(_pass: ActivePass): void {}

  /** A nested surface-shading attribute takes over for the shapes in its scope. */
  pausePass(): void {}

  /** The nested scope has ended; this shader is responsible again. */
  resume(): void {}

  /** Whether the shape needs sub-pass `index` (0, 1, …); one sub-pass by default. */
  needsPass(index: number): boolean {
    return index === 0;
  }

  /** Before sub-pass `index` of a shape. */
  preparePass(_index: number): void {}

  /** Draws the shape in sub-pass `index`. */
  abstract eval(item: DrawItem, view: PassView, options: ShadingOptions, index: number): void;

  /** After sub-pass `index` of a shape. */
  finishPass(_index: number): void {}

  /** The pass has ended. */
  stop(): void {}
}
