/**
 * Highlights of CSG solids. A solid's shapes are its primitives, not its surface, so
 * drawing them widened would outline the primitives; instead their solid is evaluated
 * alone into a depth image of the view (by the CSG module, through `CasterSolids`), and
 * the mark, outline and glow are read from that image (see solid-mask-program.ts).
 */
import { mat4, type ReadonlyMat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { Attribute } from '../../scene/attribute.js';
import { srgbColorToLinear, type Color3 } from '../../scene/color.js';
import type { Shape } from '../../scene/shape.js';
import { composeSolidMaskProgram, solidMaskProgramKey, type SolidMaskKind } from '../../shaders/solid-mask-program.js';
import type { UniformValue } from '../../gl/program.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import type { PassView } from '../core/pass-view.js';
import type { CasterSolids } from '../shadows/caster-solids.js';

/** The depth image of the solids under one highlight attribute in one view. */
interface Coverage {
  readonly target: RenderTarget;
  readonly clearDepth: number;
}

/** The CSG solids of a frame's highlights, per view and highlight attribute. */
export class SolidMasks {
  private readonly collected = new Map<string, Map<Attribute, CasterSolids>>();
  private readonly coverage = new Map<string, Map<Attribute, Coverage>>();

  constructor(private readonly services: FrameServices) {}

  /**
   * Collects `shape` for view `key` when it is part of a CSG solid highlighted by
   * `attribute`, and says whether it was (then it must not be drawn as itself).
   */
  add(key: string, attribute: Attribute, shape: Shape, engine: Engine): boolean {
    const { resources } = this.services;
    // Without the CSG module no shape is part of a solid.
    if (!resources.drawsCasterSolids) return false;
    let byAttribute = this.collected.get(key);
    if (!byAttribute) this.collected.set(key, (byAttribute = new Map()));
    let solids = byAttribute.get(attribute);
    if (!solids) byAttribute.set(attribute, (solids = resources.makeCasterSolids()));
    return solids.add(shape, engine);
  }

  /**
   * Evaluates the solids collected for `key` in `view`, each attribute's into a depth
   * image of its own, kept until {@link release}; the bound framebuffer and state are
   * restored.
   */
  evaluate(key: string, view: PassView): void {
    const byAttribute = this.collected.get(key);
    if (!byAttribute) return;
    this.collected.delete(key);
    const { resources, targets } = this.services;
    const { device } = resources;
    const { gl } = device;
    const { convention } = view;
    let images = this.coverage.get(key);
    if (!images) this.coverage.set(key, (images = new Map()));
    const restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const projection = Float64Array.from(view.projection) as unknown as mat4;
    const clipFromWorld = mat4.multiply(new Float64Array(16) as unknown as mat4, projection, view.view as mat4);
    const transform = (worldMatrix: ReadonlyMat4) =>
      Float32Array.from(mat4.multiply(new Float64Array(16) as unknown as mat4, clipFromWorld, worldMatrix));
    for (const [attribute, solids] of byAttribute) {
      if (solids.empty) continue;
      const target = targets.acquire(view.width, view.height, convention.depthFormat, { sampledDepth: true });
      images.set(attribute, { target, clearDepth: convention.clearDepth });
      gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
      device.state.push({
        viewport: [0, 0, view.width, view.height],
        scissor: { enabled: false },
        stencil: { test: false },
        depth: { test: true, write: true, func: convention.depthFunc },
        blend: { enabled: false },
        colorMask: [true, true, true, true],
      });
      try {
        // Typed arrays: headless-gl crashes on plain ones.
        gl.clearBufferfv(gl.COLOR, 0, new Float32Array([0, 0, 0, 0]));
        gl.clearBufferfi(gl.DEPTH_STENCIL, 0, convention.clearDepth, 0);
        solids.draw(transform);
      } finally {
        device.state.pop();
        gl.bindFramebuffer(gl.FRAMEBUFFER, restore);
      }
    }
  }

  /** Under the bound state: the pixels of every solid of view `key` (the mark's stencil writes keep them). */
  mark(key: string, output: PassView['output']): void {
    for (const coverage of this.coverage.get(key)?.values() ?? []) this.draw('mark', coverage, output, {});
  }

  /** Under the bound state: the pixels within `width(attribute)` of a solid, in its colour. */
  outline(
    key: string,
    output: PassView['output'],
    style: (attribute: Attribute) => { width: number; color: Color3 },
  ): void {
    for (const [attribute, coverage] of this.coverage.get(key) ?? []) {
      const { width, color } = style(attribute);
      this.draw('outline', coverage, output, { uWidth: width, uColor: srgbColorToLinear(color) });
    }
  }

  /** Under the bound state (the halo's glow target): each solid's glow, its fall-off to 0 at the width. */
  glow(key: string, style: (attribute: Attribute) => { width: number; color: Color3; opacity: number }): void {
    for (const [attribute, coverage] of this.coverage.get(key) ?? []) {
      const { width, color, opacity } = style(attribute);
      this.draw('glow', coverage, 'linear', { uWidth: width, uColor: srgbColorToLinear(color), uOpacity: opacity });
    }
  }

  /** Whether view `key` has a solid's depth image (after {@link evaluate}). */
  has(key: string): boolean {
    return (this.coverage.get(key)?.size ?? 0) > 0;
  }

  /** Gives back the depth images of view `key`: a reflection's are used up when its pass ends. */
  releaseView(key: string): void {
    for (const { target } of this.coverage.get(key)?.values() ?? []) this.services.targets.release(target);
    this.coverage.delete(key);
    this.collected.delete(key);
  }

  /** Gives back the depth images of every view. */
  release(): void {
    for (const images of this.coverage.values())
      for (const { target } of images.values()) this.services.targets.release(target);
    this.coverage.clear();
    this.collected.clear();
  }

  private draw(
    kind: SolidMaskKind,
    coverage: Coverage,
    output: PassView['output'],
    uniforms: Record<string, UniformValue>,
  ): void {
    const { resources } = this.services;
    const program = resources.programs.get(solidMaskProgramKey(kind, output), () =>
      composeSolidMaskProgram(kind, output),
    );
    program.use();
    program.setTexture('uDepth', coverage.target.depthTexture!.handle);
    program.set({ uClearDepth: coverage.clearDepth, ...uniforms });
    resources.device.gl.bindVertexArray(null);
    resources.device.gl.drawArrays(resources.device.gl.TRIANGLES, 0, 3);
    resources.countDraw(1);
  }
}
