/**
 * Decides, shape by shape, which local technique draws, and drives the shaders'
 * lifecycle in a pass: a shader starts when it first becomes responsible, pauses
 * while a nested surface-shading attribute's shader takes over and resumes after it,
 * and stops when its scope is left or the pass ends. Each shape is drawn in as many
 * sub-passes as its shader needs.
 */
import type { Attribute } from '../../scene/attribute.js';
import type { DrawItem } from '../core/draw-item.js';
import type { PassView } from '../core/pass-view.js';
import type { Shader } from './shader.js';
import type { ShadingOptions } from './options.js';
import { StandardShader } from './standard-shader.js';
import type { ActivePass } from '../core/technique.js';

interface Running {
  attribute: Attribute;
  shader: Shader;
  paused: boolean;
}

/** The local techniques of one frame. */
export class ShaderScheduler {
  private readonly shaders = new Map<Attribute, Shader | null>();
  private pass: ActivePass | null = null;
  /** Started shaders of the current pass, outermost first. */
  private running: Running[] = [];

  constructor(
    private readonly standard: StandardShader,
    private readonly make: (attribute: Attribute) => Shader | null,
  ) {}

  /** Draws `item` in `pass` with the shader responsible for it. */
  shade(item: DrawItem, view: PassView, pass: ActivePass, options: ShadingOptions): void {
    const shader = this.drawing(item, pass);
    for (let i = 0; shader.needsPass(i); i++) {
      shader.preparePass(i);
      try {
        shader.eval(item, view, options, i);
      } finally {
        shader.finishPass(i);
      }
    }
  }

  /**
   * Whether `item` in `pass` is drawn by the StandardShader or a shader built on it, in one
   * sub-pass and without discarding fragments of its own: then its shading can test CSG
   * visibility itself and write the CSG depth (ShadingOptions.csg.visibility).
   */
  shadesInOnePassWithStandardProgram(item: DrawItem, pass: ActivePass): boolean {
    if (!item.shape.geometry.isSurface) return false;
    const shader = this.drawing(item, pass);
    return shader instanceof StandardShader && !shader.needsPass(1) && !shader.discardsFragments();
  }

  /** The shader that draws `item` in `pass`, the scheduler entering `pass` first. */
  private drawing(item: DrawItem, pass: ActivePass): Shader {
    if (this.pass !== pass) {
      this.endPass();
      this.pass = pass;
    }
    // Lines and points are no surface to shade otherwise: the StandardShader draws them unlit.
    return item.shape.geometry.isSurface ? this.responsible(item.shading, pass) : this.standard;
  }

  /** Stops every shader of the pass, innermost first. */
  endPass(): void {
    for (const r of this.running.reverse()) r.shader.stop();
    this.running = [];
    this.pass = null;
  }

  private responsible(chain: readonly Attribute[], pass: ActivePass): Shader {
    // Scopes that ended: their shaders stop, innermost first.
    while (this.running.length > 0 && !chain.includes(this.running[this.running.length - 1]!.attribute)) {
      this.running.pop()!.shader.stop();
    }
    const attribute = chain[chain.length - 1];
    const shader = attribute ? this.shaderOf(attribute) : null;
    if (!attribute || !shader?.isApplicable(pass.type)) return this.standard;
    const top = this.running[this.running.length - 1];
    if (top?.attribute === attribute) {
      if (top.paused) {
        top.paused = false;
        top.shader.resume();
      }
      return shader;
    }
    if (top && !top.paused) {
      top.paused = true;
      top.shader.pausePass();
    }
    this.running.push({ attribute, shader, paused: false });
    shader.start(pass);
    return shader;
  }

  private shaderOf(attribute: Attribute): Shader | null {
    if (!this.shaders.has(attribute)) this.shaders.set(attribute, this.make(attribute));
    return this.shaders.get(attribute)!;
  }
}
