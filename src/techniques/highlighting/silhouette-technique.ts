/**
 * Silhouette highlighting: the shapes under a `Silhouette` attribute are marked
 * in a stencil bit, then drawn again pushed outwards by the outline width where the
 * bit is not set, so exactly a band of that width around their silhouette takes the
 * signal colour. Highlighting is unlit, unshadowed and drawn over everything (also
 * where the shape is hidden), as a selection should be. A CSG solid is marked and
 * outlined from its depth image instead (solid-masks.ts): its shapes are primitives.
 */
import { mat3, mat4, vec3, type ReadonlyMat4 } from 'gl-matrix';
import { srgbColorToLinear, type Color3 } from '../../scene/color.js';
import type { Shape } from '../../scene/shape.js';
import type { Silhouette } from '../../scene/silhouette.js';
import { composeSilhouetteProgram, silhouetteProgramKey } from '../../shaders/silhouette-program.js';
import type { Mirrored } from '../../scene/mirror.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices, MirrorView } from '../core/frame-services.js';
import type { PassView } from '../core/pass-view.js';
import { isPlacedAt } from '../core/draw-item.js';
import type { OutlineGeometryCache } from '../resources/outline-geometry.js';
import { deformFeaturesOf } from '../resources/deformation-cache.js';
import { drawMeshBuffers, VertexStreams } from '../resources/mesh-buffers.js';
import { color, stencil } from '../core/pass-declaration.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import { SolidMasks } from './solid-masks.js';

const MARK = 'silhouette:mark';
const OUTLINE = 'silhouette:outline';

/** Why outline passes cull nothing. */
const OUTLINES_REACH_OUT = {
  kind: 'none',
  why: "outlines are widened in screen space, past the shapes' bounds",
} as const;

/** The passes of one view: the camera's, or a stencil mirror's reflection. */
interface HighlightView {
  readonly mark: string;
  readonly outline: string;
  readonly bit: string;
  readonly mirror?: MirrorView;
}

/**
 * Draws `shape` in a flat colour with the outline program, pushed outwards by `width`
 * pixels; width 0 draws the shape itself, which is how highlights mark it in a stencil bit.
 */
export function drawExpandedShape(
  services: FrameServices,
  outlines: OutlineGeometryCache,
  view: PassView,
  shape: Shape,
  worldMatrix: ReadonlyMat4,
  width: number,
  colour: Color3,
): void {
  const { resources } = services;
  // Posed once this frame: a mark needs the posed positions alone, an outline the posed outline normals too.
  const posed =
    width > 0
      ? resources.posedVertices.outlineBuffersOf(shape, resources.meshes, outlines)
      : resources.posedVertices.buffersOf(shape, resources.meshes);
  const deform = posed ? undefined : deformFeaturesOf(shape);
  const program = resources.programs.get(silhouetteProgramKey(view.output, deform), () =>
    composeSilhouetteProgram(view.output, deform),
  );
  program.use();
  const skin = resources.deformations.bind(program, shape, deform);
  const modelView = mat4.multiply(new Float64Array(16), view.view, worldMatrix);
  const { min, max } = shape.bounds;
  const centre = vec3.transformMat4(
    new Float64Array(3),
    vec3.lerp(new Float64Array(3), min as vec3, max as vec3, 0.5),
    modelView,
  );
  program.set({
    uCentre: Float32Array.from(centre),
    uOrthographic: view.camera.orthographic,
    uModelView: Float32Array.from(modelView),
    uNormalMatrix: Float32Array.from(mat3.normalFromMat4(new Float64Array(9), modelView) ?? mat3.create()),
    uProjection: view.projection,
    uViewport: [view.width, view.height],
    uWidth: width,
    uColor: srgbColorToLinear(colour),
  });
  if (posed) drawMeshBuffers(resources.device, posed, width > 0 ? VertexStreams.normals : 0);
  else outlines.draw(shape.geometry, VertexStreams.all | skin);
  resources.countDraw(shape.geometry.triangleCount);
}

/** Outlines the shapes that carry a Silhouette. */
export class SilhouetteTechnique extends Technique {
  private readonly views = new Map<string, HighlightView>();
  /** Highlighted shapes met in the passes of texture mirrors and cube faces, outlined when each pass ends. */
  private readonly reflected = new Map<string, { shape: Shape; worldMatrix: ReadonlyMat4; silhouette: Silhouette }[]>();
  /** Whether `preparePass` pushed a state for `finishPass` to pop (not for a mirror of brightness 0). */
  private pushed = false;
  /** The CSG solids under a Silhouette, per view (keyed by its mark pass). */
  private readonly solids: SolidMasks;

  constructor(
    private readonly services: FrameServices,
    private readonly outlines: OutlineGeometryCache,
    private readonly highlightedShapes: number,
  ) {
    super();
    this.solids = new SolidMasks(services);
  }

  /** @inheritdoc */
  get label(): string {
    return 'SilhouetteTechnique for Silhouette';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const shapes = `${this.highlightedShapes} shape instance${this.highlightedShapes === 1 ? '' : 's'} under a Silhouette`;
    const main: HighlightView = { mark: MARK, outline: OUTLINE, bit: 'silhouette' };
    const views = [
      main,
      ...this.services.mirrorViews.map(
        (mirror): HighlightView => ({
          mark: `${MARK}:${mirror.name}`,
          outline: `${OUTLINE}:${mirror.name}`,
          bit: `silhouette:${mirror.name}`,
          mirror,
        }),
      ),
    ];
    for (const v of views) {
      this.views.set(v.mark, v);
      this.views.set(v.outline, v);
      const where = v.mirror ? ` in the reflection of ${v.mirror.name} (stencil = ${v.mirror.id})` : '';
      const region = v.mirror ? [v.mirror.region] : [];
      // The outline is widened in screen space: a shape just outside the view still outlines into it.
      const inView = { ...(v.mirror ? { view: v.mirror.view } : {}), culling: OUTLINES_REACH_OUT };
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
        name: v.outline,
        type: 'non-shading',
        ...inView,
        reads: [...region, stencil(v.bit)],
        writes: [color('overlay')],
        reason: `outlines ${shapes} outside the marked pixels${where}`,
      });
    }
    // Texture mirrors and cube faces render their reflection into a target of their own:
    // the outlines join those passes and are drawn there, into the reflection.
    const stencilViews = new Set(this.services.mirrorViews.map((m) => `mirror:${m.name}`));
    for (const name of this.services.reflectionPasses) {
      if (stencilViews.has(name)) continue;
      frame.joinPass(name);
      this.reflected.set(name, []);
    }
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const v = this.views.get(pass.name);
    if (!v) return false;
    // A mirror of brightness 0 shows no reflection, so nothing in it is outlined.
    if (v.mirror && v.mirror.brightness === 0) return false;
    const { mask } = pass.stencil(v.bit);
    const allocation = v.mirror ? pass.stencil(v.mirror.regionName) : undefined;
    const region = allocation?.mask ?? 0;
    const id = v.mirror && allocation ? v.mirror.id << allocation.shift : 0;
    // In a reflection both tests hold at once: the mirror's region, and the mark (or not).
    this.pushed = true;
    this.services.resources.device.state.push(
      pass.name === v.mark
        ? {
            stencil: {
              test: true,
              func: ['equal', id | mask, region],
              op: ['keep', 'replace', 'replace'],
              writeMask: mask,
            },
            colorMask: [false, false, false, false],
            depth: { test: false, write: false },
            cull: { enabled: false },
          }
        : {
            stencil: {
              test: true,
              func: v.mirror ? ['equal', id, region | mask] : ['notequal', mask, mask],
              op: ['keep', 'keep', 'keep'],
              writeMask: 0,
            },
            depth: { test: false, write: false },
            cull: { enabled: false },
            // In a reflection the outline is seen as the reflection is: weighted by the mirror's brightness.
            blend: v.mirror
              ? {
                  enabled: true,
                  equation: ['add', 'add'],
                  func: ['constant-alpha', 'one-minus-constant-alpha', 'zero', 'one'],
                  color: [0, 0, 0, v.mirror.brightness],
                }
              : { enabled: false },
          },
    );
    return true;
  }

  /** In the reflection passes it joined, outlined shapes just outside the view still outline into it. */
  override cullingExemption(pass: ActivePass): ((shape: Shape, engine: Engine) => boolean) | null {
    return this.reflected.has(pass.name) ? (_shape, engine) => engine.mono('silhouette') !== undefined : null;
  }

  /** Only shapes under a Silhouette take part; in a reflection, only those Mirrored in it. */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const reflected = this.reflected.get(pass.name);
    const silhouette = engine.mono('silhouette')?.attribute as Silhouette | undefined;
    // The owner of a reflected pass has kept only what its mirror shows; a CSG solid is outlined from its depth image.
    if (reflected && silhouette && !this.solids.add(pass.name, silhouette, shape, engine))
      reflected.push({
        shape,
        worldMatrix: Float64Array.from(engine.worldMatrix) as unknown as ReadonlyMat4,
        silhouette,
      });
    const v = this.views.get(pass.name);
    if (!v) return true;
    if (engine.mono('silhouette') === undefined) return false;
    if (!v.mirror) return true;
    if (isPlacedAt(v.mirror, shape, engine.worldMatrix)) return false;
    return engine.poly('mirrored').some((a) => (a.attribute as Mirrored).mirror === v.mirror!.mirror);
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const v = this.views.get(pass.name);
    if (!v) return false;
    const silhouette = engine.mono('silhouette')!.attribute as Silhouette;
    // Part of a CSG solid: marked as the solid when the pass ends (and outlined from that mark's image).
    if (pass.name === v.mark && this.solids.add(v.mark, silhouette, shape, engine)) return true;
    drawExpandedShape(
      this.services,
      this.outlines,
      pass.declaration.view ?? this.services.view,
      shape,
      engine.worldMatrix,
      pass.name === v.outline ? silhouette.width : 0,
      silhouette.color,
    );
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    const reflected = this.reflected.get(pass.name);
    if (reflected && pass.declaration.view) this.outlineReflected(pass.name, reflected, pass.declaration.view);
    const v = this.views.get(pass.name);
    if (!v || !this.pushed) return;
    this.pushed = false;
    const view = pass.declaration.view ?? this.services.view;
    try {
      if (pass.name === v.mark) {
        this.solids.evaluate(v.mark, view);
        this.solids.mark(v.mark, view.output);
      } else this.solids.outline(v.mark, view.output, (a) => a as Silhouette);
    } finally {
      this.services.resources.device.state.pop();
    }
  }

  /** @inheritdoc */
  override stop(): void {
    this.solids.release();
  }

  /**
   * Mark, then outline, in the target of a texture mirror's or cube face's pass, which
   * is still bound: its stencil is the pass's own, so it is cleared first. The mirror's
   * brightness weighs the outline with the rest of the reflection when it is looked up.
   */
  private outlineReflected(
    name: string,
    list: { shape: Shape; worldMatrix: ReadonlyMat4; silhouette: Silhouette }[],
    view: PassView,
  ): void {
    this.solids.evaluate(name, view);
    if (list.length === 0 && !this.solids.has(name)) return;
    const { device } = this.services.resources;
    device.state.push({ stencil: { writeMask: 0xff }, scissor: { enabled: false } });
    try {
      device.gl.clear(device.gl.STENCIL_BUFFER_BIT);
    } finally {
      device.state.pop();
    }
    const draw = (width: (s: Silhouette) => number) => {
      for (const { shape, worldMatrix, silhouette } of list)
        drawExpandedShape(this.services, this.outlines, view, shape, worldMatrix, width(silhouette), silhouette.color);
    };
    device.state.push({
      stencil: { test: true, func: ['always', 1, 0xff], op: ['keep', 'replace', 'replace'], writeMask: 0xff },
      colorMask: [false, false, false, false],
      depth: { test: false, write: false },
      cull: { enabled: false },
    });
    try {
      draw(() => 0);
      this.solids.mark(name, view.output);
    } finally {
      device.state.pop();
    }
    device.state.push({
      stencil: { test: true, func: ['notequal', 1, 0xff], op: ['keep', 'keep', 'keep'], writeMask: 0 },
      depth: { test: false, write: false },
      cull: { enabled: false },
      blend: { enabled: false },
    });
    try {
      draw((s) => s.width);
      this.solids.outline(name, view.output, (a) => a as Silhouette);
    } finally {
      device.state.pop();
      this.solids.releaseView(name);
    }
    list.length = 0;
  }
}
