/**
 * Silhouette highlighting (§5.3): the shapes under a `Silhouette` attribute are marked
 * in a stencil bit, then drawn again pushed outwards by the outline width where the
 * bit is not set, so exactly a band of that width around their silhouette takes the
 * signal colour. Highlighting is unlit, unshadowed and drawn over everything (also
 * where the shape is hidden), as a selection should be.
 */
import { mat3, mat4, vec3 } from 'gl-matrix';
import { srgbColorToLinear } from '../scene/color.js';
import type { Shape } from '../scene/shape.js';
import type { Silhouette } from '../scene/silhouette.js';
import { composeSilhouetteProgram, silhouetteProgramKey } from '../shaders/silhouette-program.js';
import type { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import type { OutlineGeometryCache } from './outline-geometry.js';
import { color, stencil } from './pass-declaration.js';
import { Technique, type ActivePass, type TechniqueFrame } from './technique.js';

const MARK = 'silhouette:mark';
const OUTLINE = 'silhouette:outline';

/** Outlines the shapes that carry a Silhouette. */
export class SilhouetteTechnique extends Technique {
  constructor(
    private readonly services: FrameServices,
    private readonly outlines: OutlineGeometryCache,
    private readonly highlightedShapes: number,
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'SilhouetteTechnique for Silhouette';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const shapes = `${this.highlightedShapes} shape instance${this.highlightedShapes === 1 ? '' : 's'} under a Silhouette`;
    frame.requestPass({ name: MARK, type: 'non-shading', writes: [stencil('silhouette')], reason: `marks ${shapes}` });
    frame.requestPass({
      name: OUTLINE, type: 'non-shading', reads: [stencil('silhouette')], writes: [color('overlay')],
      reason: `outlines ${shapes} outside the marked pixels`,
    });
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    if (pass.name !== MARK && pass.name !== OUTLINE) return false;
    const { mask } = pass.stencil('silhouette');
    this.services.resources.device.state.push(pass.name === MARK
      ? {
          stencil: { test: true, func: ['always', mask, mask], op: ['keep', 'replace', 'replace'], writeMask: mask },
          colorMask: [false, false, false, false], depth: { test: false, write: false }, cull: { enabled: false },
        }
      : {
          stencil: { test: true, func: ['notequal', mask, mask], op: ['keep', 'keep', 'keep'], writeMask: 0 },
          depth: { test: false, write: false }, cull: { enabled: false }, blend: { enabled: false },
        });
    return true;
  }

  /** Only shapes under a Silhouette take part. */
  override prepareEval(pass: ActivePass, _shape: Shape, engine: Engine): boolean {
    return (pass.name !== MARK && pass.name !== OUTLINE) || engine.mono('silhouette') !== undefined;
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name !== MARK && pass.name !== OUTLINE) return false;
    const silhouette = engine.mono('silhouette')!.attribute as Silhouette;
    const { resources, view } = this.services;
    const program = resources.programs.get(silhouetteProgramKey(view.output), () => composeSilhouetteProgram(view.output));
    program.use();
    const modelView = mat4.multiply(new Float64Array(16), view.view, engine.worldMatrix);
    const { min, max } = shape.geometry.bounds;
    const centre = vec3.transformMat4(new Float64Array(3), vec3.lerp(new Float64Array(3), min as vec3, max as vec3, 0.5), modelView);
    program.set({
      uCentre: Float32Array.from(centre),
      uOrthographic: view.camera.orthographic,
      uModelView: Float32Array.from(modelView),
      uNormalMatrix: Float32Array.from(mat3.normalFromMat4(new Float64Array(9), modelView) ?? mat3.create()),
      uProjection: view.projection,
      uViewport: [view.width, view.height],
      uWidth: pass.name === OUTLINE ? silhouette.width : 0,
      uColor: srgbColorToLinear(silhouette.color),
    });
    this.outlines.draw(shape.geometry);
    resources.countDraw(shape.geometry.triangleCount);
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    if (pass.name === MARK || pass.name === OUTLINE) this.services.resources.device.state.pop();
  }
}
