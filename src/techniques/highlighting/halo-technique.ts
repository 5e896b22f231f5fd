/**
 * Halo highlighting (Kilgard's stenciled halo): per view, the
 * shapes under a `Halo` are marked in a stencil bit (`mark`); their silhouette and
 * border edges are drawn as quads reaching `width` pixels out, each fragment taking
 * the glow of its distance to its edge, into an offscreen target whose depth test keeps
 * at every pixel the fragment of the nearest edge (`glow`); the target is then laid over
 * the frame outside the mark (`composite`). Outside the shape the distance to the
 * nearest silhouette edge is the distance to the outline, so the glow fades exactly
 * with the distance from the silhouette. Unlit, unshadowed, over everything, as the
 * Silhouette is; also in every stencil mirror's reflection, weighted by its brightness,
 * and in the reflections texture mirrors and cube faces render into targets of their
 * own, where the three steps run when the reflection pass ends. A CSG solid is marked
 * and glows from its depth image instead (solid-masks.ts): its shapes are primitives.
 */
import { mat3, mat4, type ReadonlyMat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import { srgbColorToLinear } from '../../scene/color.js';
import type { Halo } from '../../scene/halo.js';
import type { Mirrored } from '../../scene/mirror.js';
import type { Shape } from '../../scene/shape.js';
import {
  composeHaloAccumulateProgram,
  composeHaloCompositeProgram,
  haloAccumulateProgramKey,
  haloCompositeProgramKey,
} from '../../shaders/halo-program.js';
import type { EdgeGeometryCache } from './edge-geometry.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices, MirrorView } from '../core/frame-services.js';
import type { OutlineGeometryCache } from '../resources/outline-geometry.js';
import { color, stencil, texture } from '../core/pass-declaration.js';
import type { PassView } from '../core/pass-view.js';
import { isPlacedAt } from '../core/draw-item.js';
import { drawExpandedShape } from './silhouette-technique.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import { SolidMasks } from './solid-masks.js';

/** The passes of one view: the camera's, or a stencil mirror's reflection. */
interface HaloView {
  readonly mark: string;
  readonly glow: string;
  readonly composite: string;
  readonly bit: string;
  readonly texture: string;
  readonly mirror?: MirrorView;
  /** The view's own glow target: the planner may run one view's glow pass before another's composite. */
  target?: RenderTarget;
}

/** Draws a glow around the shapes that carry a Halo. */
export class HaloTechnique extends Technique {
  private readonly views = new Map<string, HaloView>();
  /** Haloed shapes met in the passes of texture mirrors and cube faces, drawn when each pass ends. */
  private readonly reflected = new Map<string, { shape: Shape; worldMatrix: ReadonlyMat4; halo: Halo }[]>();
  private readonly acquired: RenderTarget[] = [];
  private restore: WebGLFramebuffer | null = null;
  private pushed = false;
  /** The CSG solids under a Halo, per view (keyed by its mark pass). */
  private readonly solids: SolidMasks;

  constructor(
    private readonly services: FrameServices,
    private readonly outlines: OutlineGeometryCache,
    private readonly edges: EdgeGeometryCache,
    private readonly haloShapes: number,
  ) {
    super();
    this.solids = new SolidMasks(services);
  }

  /** @inheritdoc */
  get label(): string {
    return 'HaloTechnique for Halo';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const shapes = `${this.haloShapes} shape instance${this.haloShapes === 1 ? '' : 's'} under a Halo`;
    const views = [viewPasses(), ...this.services.mirrorViews.map((mirror) => viewPasses(mirror))];
    const { view } = this.services;
    for (const v of views) {
      for (const name of [v.mark, v.glow, v.composite]) this.views.set(name, v);
      const where = v.mirror ? ` in the reflection of ${v.mirror.name} (stencil = ${v.mirror.id})` : '';
      const region = v.mirror ? [v.mirror.region] : [];
      // The glow reaches past the silhouette in screen space: a shape just outside the view still glows into it.
      const inView = {
        ...(v.mirror ? { view: v.mirror.view } : {}),
        culling: { kind: 'none', why: "the glow reaches past the shapes' silhouettes in screen space" } as const,
      };
      frame.requestPass({
        name: v.mark,
        type: 'non-shading',
        ...inView,
        reads: region,
        writes: [stencil(v.bit)],
        reason: `marks ${shapes}${where}`,
        drawsSolids: true,
      });
      frame.requestPass({
        name: v.glow,
        type: 'non-shading',
        ...inView,
        writes: [texture(v.texture)],
        reason: `draws the silhouette edges of ${shapes} as glow quads into a ${view.width}×${view.height} texture (depth = distance: each pixel keeps its nearest edge)${where}`,
      });
      frame.requestPass({
        name: v.composite,
        type: 'non-shading',
        ...inView,
        reads: [...region, stencil(v.bit), texture(v.texture)],
        writes: [color('overlay')],
        reason: `lays the glow over the frame outside the marked pixels${v.mirror ? `, weighted by the mirror's brightness ${v.mirror.brightness}` : ''}${where}`,
      });
    }
    // Texture mirrors and cube faces render their reflection into a target of their own:
    // the halo joins those passes and glows there, into the reflection.
    const stencilViews = new Set(this.services.mirrorViews.map((m) => `mirror:${m.name}`));
    for (const name of this.services.reflectionPasses) {
      if (stencilViews.has(name)) continue;
      frame.joinPass(name);
      this.reflected.set(name, []);
    }
  }

  /** In the reflection passes it joined, haloed shapes just outside the view still glow into it. */
  override cullingExemption(pass: ActivePass): ((shape: Shape, engine: Engine) => boolean) | null {
    return this.reflected.has(pass.name) ? (_shape, engine) => engine.mono('halo') !== undefined : null;
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const v = this.views.get(pass.name);
    if (!v) return false;
    // A mirror of brightness 0 shows no reflection, so nothing in it glows.
    if (v.mirror && v.mirror.brightness === 0) return false;
    const { device } = this.services.resources;
    const { gl } = device;
    if (pass.name === v.glow) {
      // Taken only for a view that glows: a dark mirror's never does.
      if (!v.target) {
        const { view } = this.services;
        v.target = this.services.targets.acquire(view.width, view.height, view.convention.depthFormat);
        this.acquired.push(v.target);
      }
      this.restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
      gl.bindFramebuffer(gl.FRAMEBUFFER, v.target.handle);
      device.state.push({
        stencil: { test: false },
        depth: { test: true, func: 'less', write: true },
        cull: { enabled: false },
        scissor: { enabled: false },
        colorMask: [true, true, true, true],
        blend: { enabled: false },
      });
      this.pushed = true;
      // Distances are 0..1 in depth: cleared to 1, without touching the frame's clear values.
      // (Typed arrays: headless-gl crashes on plain ones.)
      gl.clearBufferfv(gl.COLOR, 0, new Float32Array([0, 0, 0, 0]));
      gl.clearBufferfv(gl.DEPTH, 0, new Float32Array([1]));
      return true;
    }
    const allocation = v.mirror ? pass.stencil(v.mirror.regionName) : undefined;
    const region = allocation?.mask ?? 0;
    const id = v.mirror && allocation ? v.mirror.id << allocation.shift : 0;
    if (pass.name === v.mark) {
      device.state.push({
        stencil: {
          test: true,
          func: ['equal', id | pass.stencil(v.bit).mask, region],
          op: ['keep', 'replace', 'replace'],
          writeMask: pass.stencil(v.bit).mask,
        },
        colorMask: [false, false, false, false],
        depth: { test: false, write: false },
        cull: { enabled: false },
        blend: { enabled: false },
      });
      this.pushed = true;
      return true;
    }
    const mask = pass.stencil(v.bit).mask;
    device.state.push({
      stencil: {
        test: true,
        func: v.mirror ? ['equal', id, region | mask] : ['notequal', mask, mask],
        op: ['keep', 'keep', 'keep'],
        writeMask: 0,
      },
      depth: { test: false, write: false },
      cull: { enabled: false },
      blend: {
        enabled: true,
        equation: ['add', 'add'],
        func: ['one', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha'],
      },
    });
    try {
      this.composite(v.target!, this.services.view.output, v.mirror ? v.mirror.brightness : 1);
    } finally {
      device.state.pop();
    }
    // Drawn without a traversal: the composite is one full-screen triangle.
    return false;
  }

  /** Only shapes under a Halo take part; in a reflection, only those Mirrored in it. */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const reflected = this.reflected.get(pass.name);
    const halo = engine.mono('halo')?.attribute as Halo | undefined;
    // The owner of a reflected pass has kept only what its mirror shows; a CSG solid glows from its depth image.
    if (reflected && halo && !this.solids.add(pass.name, halo, shape, engine))
      reflected.push({ shape, worldMatrix: Float64Array.from(engine.worldMatrix) as unknown as ReadonlyMat4, halo });
    const v = this.views.get(pass.name);
    if (!v) return true;
    if (engine.mono('halo') === undefined) return false;
    if (!v.mirror) return true;
    if (isPlacedAt(v.mirror, shape, engine.worldMatrix)) return false;
    return engine.poly('mirrored').some((a) => (a.attribute as Mirrored).mirror === v.mirror!.mirror);
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const v = this.views.get(pass.name);
    if (!v) return false;
    const halo = engine.mono('halo')!.attribute as Halo;
    const view = pass.declaration.view ?? this.services.view;
    // Part of a CSG solid: marked as the solid when the pass ends (and glowing from that mark's image).
    if (pass.name === v.mark && this.solids.add(v.mark, halo, shape, engine)) return true;
    if (pass.name === v.mark)
      drawExpandedShape(this.services, this.outlines, view, shape, engine.worldMatrix, 0, halo.color);
    else this.drawGlow(view, shape, engine.worldMatrix, halo);
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    const reflected = this.reflected.get(pass.name);
    if (reflected && pass.declaration.view) this.glowReflected(pass.name, reflected, pass.declaration.view);
    const v = this.views.get(pass.name);
    if (!v || !this.pushed) return;
    this.pushed = false;
    const { device } = this.services.resources;
    const view = pass.declaration.view ?? this.services.view;
    try {
      if (pass.name === v.mark) {
        this.solids.evaluate(v.mark, view);
        this.solids.mark(v.mark, view.output);
      } else if (pass.name === v.glow) this.solids.glow(v.mark, (a) => a as Halo);
    } finally {
      device.state.pop();
    }
    if (pass.name === v.glow) device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.restore);
  }

  /** @inheritdoc */
  override stop(): void {
    this.solids.release();
    for (const target of this.acquired) this.services.targets.release(target);
    this.acquired.length = 0;
  }

  /**
   * Mark, glow and composite in the target of a texture mirror's or cube face's pass,
   * which is still bound: its stencil is the pass's own, so it is cleared first; the
   * glow goes into a target of the view's size and is laid over the reflection outside
   * the mark. The mirror's brightness weighs the glow with the rest of the reflection
   * when it is looked up.
   */
  private glowReflected(
    name: string,
    list: { shape: Shape; worldMatrix: ReadonlyMat4; halo: Halo }[],
    view: PassView,
  ): void {
    this.solids.evaluate(name, view);
    if (list.length === 0 && !this.solids.has(name)) return;
    const { device } = this.services.resources;
    const { gl } = device;
    device.state.push({ stencil: { writeMask: 0xff }, scissor: { enabled: false } });
    try {
      gl.clear(gl.STENCIL_BUFFER_BIT);
    } finally {
      device.state.pop();
    }
    device.state.push({
      stencil: { test: true, func: ['always', 1, 0xff], op: ['keep', 'replace', 'replace'], writeMask: 0xff },
      colorMask: [false, false, false, false],
      depth: { test: false, write: false },
      cull: { enabled: false },
      blend: { enabled: false },
    });
    try {
      for (const { shape, worldMatrix, halo } of list)
        drawExpandedShape(this.services, this.outlines, view, shape, worldMatrix, 0, halo.color);
      this.solids.mark(name, view.output);
    } finally {
      device.state.pop();
    }
    // Used up by the composite below: given back at once, so six cube faces share one.
    const target = this.services.targets.acquire(view.width, view.height, view.convention.depthFormat);
    try {
      this.glowInto(name, target, list, view);
    } finally {
      this.services.targets.release(target);
      this.solids.releaseView(name);
    }
    list.length = 0;
  }

  /** Glow of `list` into `target`, then laid over the bound reflection outside the mark. */
  private glowInto(
    name: string,
    target: RenderTarget,
    list: readonly { shape: Shape; worldMatrix: ReadonlyMat4; halo: Halo }[],
    view: PassView,
  ): void {
    const { device } = this.services.resources;
    const { gl } = device;
    const reflection = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
    device.state.push({
      stencil: { test: false },
      depth: { test: true, func: 'less', write: true },
      cull: { enabled: false },
      scissor: { enabled: false },
      colorMask: [true, true, true, true],
      blend: { enabled: false },
    });
    try {
      gl.clearBufferfv(gl.COLOR, 0, new Float32Array([0, 0, 0, 0]));
      gl.clearBufferfv(gl.DEPTH, 0, new Float32Array([1]));
      for (const { shape, worldMatrix, halo } of list) this.drawGlow(view, shape, worldMatrix, halo);
      this.solids.glow(name, (a) => a as Halo);
    } finally {
      device.state.pop();
      gl.bindFramebuffer(gl.FRAMEBUFFER, reflection);
    }
    device.state.push({
      stencil: { test: true, func: ['notequal', 1, 0xff], op: ['keep', 'keep', 'keep'], writeMask: 0 },
      depth: { test: false, write: false },
      cull: { enabled: false },
      blend: {
        enabled: true,
        equation: ['add', 'add'],
        func: ['one', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha'],
      },
    });
    try {
      this.composite(target, view.output, 1);
    } finally {
      device.state.pop();
    }
  }

  /** One full-screen triangle laying `target`'s glow over the bound framebuffer, times `strength`. */
  private composite(target: RenderTarget, output: PassView['output'], strength: number): void {
    const { resources } = this.services;
    const program = resources.programs.get(haloCompositeProgramKey(output), () => composeHaloCompositeProgram(output));
    program.use();
    program.setTexture('uGlow', target.colorTextures[0]!.handle);
    program.set({ uStrength: strength });
    resources.device.gl.bindVertexArray(null);
    resources.device.gl.drawArrays(resources.device.gl.TRIANGLES, 0, 3);
    resources.countDraw(1);
  }

  private drawGlow(view: PassView, shape: Shape, worldMatrix: ReadonlyMat4, halo: Halo): void {
    const { resources } = this.services;
    const program = resources.programs.get(haloAccumulateProgramKey, composeHaloAccumulateProgram);
    program.use();
    const modelView = mat4.multiply(new Float64Array(16), view.view, worldMatrix);
    program.set({
      uModelView: Float32Array.from(modelView),
      uNormalMatrix: Float32Array.from(mat3.normalFromMat4(new Float64Array(9), modelView) ?? mat3.create()),
      uProjection: view.projection,
      uOrthographic: view.camera.orthographic,
      uViewport: [view.width, view.height],
      // Quads reach a pixel past the width, so the fall-off to 0 at the width is not cut short.
      uAcross: halo.width + 1,
      uAlong: halo.width + 1,
      uCreaseCos: -2,
      uCreases: false,
      uSilhouettes: true,
      uDepthBias: 0,
      uColor: srgbColorToLinear(halo.color),
      uOpacity: halo.opacity,
      uWidth: halo.width,
    });
    const edges = this.edges.draw(shape);
    if (shape.deforms) resources.posedVertices.noteEdgeQuads(shape);
    resources.countDraw(2 * edges);
  }
}

/** Pass, stencil and texture names of a view, after the silhouette's pattern: `halo:mark`, `halo:mark:<mirror>`. */
function viewPasses(mirror?: MirrorView): HaloView {
  const suffix = mirror ? `:${mirror.name}` : '';
  const names = {
    mark: `halo:mark${suffix}`,
    glow: `halo:glow${suffix}`,
    composite: `halo:composite${suffix}`,
    bit: `halo${suffix}`,
    texture: `halo:glow${suffix}`,
  };
  return mirror ? { ...names, mirror } : names;
}
