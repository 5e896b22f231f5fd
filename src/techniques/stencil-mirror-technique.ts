/**
 * Planar mirrors with the stencil buffer (§3.4.1, §6.3.3, Abb. 27). The main pass
 * marks each visible mirror with its own stencil value (every shape writes its
 * mirror's value, or 0, where its fragment wins the depth test, so the final value is
 * the visible surface's). Then per mirror: its region is cleared to the mirror's
 * background at the far depth, the shapes `Mirrored` in it are drawn with the
 * reflected camera, restricted to the region, with an oblique near plane on the mirror
 * (nothing behind the mirror comes in front of it), and finally the mirror's own
 * surface is drawn over the reflection, weighted by 1 − brightness, restoring its
 * depth for the passes that follow. One bounce: mirrors seen in a mirror are surfaces.
 */
import { mat4, vec3, vec4, type ReadonlyMat4 } from 'gl-matrix';
import { srgbToLinear } from '../scene/color.js';
import type { Color4 } from '../scene/color.js';
import type { Facet } from '../scene/facet.js';
import type { Mirrored, PlanarMirror } from '../scene/mirror.js';
import type { Shape } from '../scene/shape.js';
import { composeRegionClearProgram, regionClearProgramKey } from '../shaders/region-clear-program.js';
import type { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import { float32Vector } from './float32-range.js';
import { obliqueNearPlane } from './oblique-projection.js';
import { color, depth, stencil, type PassResource } from './pass-declaration.js';
import type { PassView } from './pass-view.js';
import { Technique, type ActivePass, type TechniqueFrame } from './technique.js';

/** One mirror shape instance of the frame. */
export interface MirrorInstance {
  readonly attribute: PlanarMirror;
  readonly shape: Shape;
  readonly worldMatrix: ReadonlyMat4;
}

const STENCIL = 'mirror';

/** Stencil bits for `count` mirrors (values 1…count, 0 = no mirror). */
export function mirrorStencilBits(count: number): number {
  return Math.max(1, Math.ceil(Math.log2(count + 1)));
}

/** The stencil resource the main pass writes when the frame has mirrors. */
export function mirrorStencil(count: number): PassResource {
  return stencil(STENCIL, mirrorStencilBits(count));
}

function sameMatrix(a: ReadonlyMat4, b: ReadonlyMat4): boolean {
  for (let i = 0; i < 16; i++) if (a[i] !== b[i]) return false;
  return true;
}

/** The world-space plane of a mirror instance, its normal on the front side. */
export function mirrorPlane(mirror: MirrorInstance): vec4 {
  const [a, b, c, d] = (mirror.shape.geometry as Facet).plane;
  const inverse = mat4.invert(new Float64Array(16) as unknown as mat4, mirror.worldMatrix)!;
  const transposed = mat4.transpose(inverse, inverse);
  const plane = vec4.transformMat4(new Float64Array(4) as unknown as vec4, [a, b, c, d] as unknown as vec4, transposed);
  const length = Math.hypot(plane[0], plane[1], plane[2]);
  return vec4.scale(plane, plane, 1 / length);
}

/** The reflection about a plane with unit normal (float64). */
export function reflectionMatrix(plane: vec4): mat4 {
  const [nx, ny, nz, d] = plane;
  const n = [nx, ny, nz];
  const m = new Float64Array(16) as unknown as mat4;
  for (let col = 0; col < 3; col++) for (let row = 0; row < 3; row++) m[4 * col + row] = (row === col ? 1 : 0) - 2 * n[row]! * n[col]!;
  for (let row = 0; row < 3; row++) m[12 + row] = -2 * d * n[row]!;
  m[15] = 1;
  return m;
}

/** Draws the frame's planar mirrors. */
export class StencilMirrorTechnique extends Technique {
  private readonly passes = new Map<string, { mirror: MirrorInstance; id: number; role: 'reflection' | 'surface' }>();
  private pushed = 0;

  constructor(private readonly services: FrameServices, private readonly mirrors: readonly MirrorInstance[], private readonly background: Color4) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'StencilMirrorTechnique for PlanarMirror';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.joinPass('main');
    frame.filterEveryPass();
    const region = mirrorStencil(this.mirrors.length);
    const { view } = this.services;
    const eye = vec3.transformMat4(vec3.create(), [0, 0, 0], mat4.invert(new Float64Array(16) as unknown as mat4, view.view)!);
    this.mirrors.forEach((mirror, index) => {
      const id = index + 1;
      const plane = mirrorPlane(mirror);
      const side = plane[0] * eye[0] + plane[1] * eye[1] + plane[2] * eye[2] + plane[3];
      // Seen from behind, a mirror reflects nothing: it is drawn as a surface only.
      if (!(side > 0)) return;
      const reflected = this.reflectedView(plane);
      if (!reflected) return;
      const name = `${mirror.shape.label()}#${id}`;
      this.passes.set(`mirror:${name}`, { mirror, id, role: 'reflection' });
      this.passes.set(`mirror-surface:${name}`, { mirror, id, role: 'surface' });
      frame.requestPass({
        name: `mirror:${name}`, type: 'full-shading', view: reflected, reads: [region], writes: [color('replace'), depth()],
        reason: `draws the shapes Mirrored in ${mirror.attribute.label()} with the reflected camera where stencil = ${id}, with an oblique near plane on the mirror`,
      });
      frame.requestPass({
        name: `mirror-surface:${name}`, type: 'full-shading', reads: [region], writes: [color('replace'), depth()],
        reason: `draws the mirror's own surface over its reflection (brightness ${mirror.attribute.brightness}) and restores its depth`,
      });
    });
  }

  /** The camera's view reflected in `plane`, its near plane on the mirror. */
  private reflectedView(plane: vec4): PassView | null {
    const { view } = this.services;
    const reflectedView = mat4.multiply(new Float64Array(16) as unknown as mat4, view.view, reflectionMatrix(plane));
    // The kept side is behind the mirror as the camera sees it: the plane turned away from the eye, in view space.
    const inverseView = mat4.invert(new Float64Array(16) as unknown as mat4, view.view)!;
    const viewPlane = vec4.transformMat4(new Float64Array(4) as unknown as vec4, vec4.negate(vec4.create(), plane), mat4.transpose(inverseView, inverseView));
    const convention = view.convention;
    const projection = convention.projection(view.camera, view.width / view.height, view.infiniteFar);
    const mapping = { ...(convention.mapping), ...(view.infiniteFar ? { infiniteFar: true } : {}) };
    const oblique = obliqueNearPlane(projection, viewPlane, mapping);
    if (!oblique) return null;
    return { ...view, view: reflectedView, projection: float32Vector(view.camera, 'projectionMatrix', oblique) };
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const entry = this.passes.get(pass.name);
    if (!entry) return pass.name === 'main';
    const { device } = this.services.resources;
    const { mask } = pass.stencil(STENCIL);
    const inRegion = { test: true, func: ['equal', entry.id, mask] as const, op: ['keep', 'keep', 'keep'] as const, writeMask: 0 };
    if (entry.role === 'reflection') {
      device.state.push({ stencil: inRegion });
      this.clearRegion(entry.mirror);
    } else {
      const b = entry.mirror.attribute.brightness;
      device.state.push({
        stencil: inRegion, depth: { func: 'always', write: true },
        blend: { enabled: true, equation: ['add', 'add'], func: ['one-minus-constant-alpha', 'constant-alpha', 'zero', 'one'], color: [0, 0, 0, b] },
      });
    }
    this.pushed++;
    return true;
  }

  /** The region of one mirror gets its background colour and the far depth. */
  private clearRegion(mirror: MirrorInstance): void {
    const { resources, view } = this.services;
    const { device } = resources;
    const bg = mirror.attribute.background ?? this.background;
    const encode = view.output === 'linear' ? srgbToLinear : (c: number) => c;
    const program = resources.programs.get(regionClearProgramKey, composeRegionClearProgram);
    device.state.push({ depth: { test: true, func: 'always', write: true }, blend: { enabled: false }, cull: { enabled: false } });
    try {
      program.use();
      program.set({ uColor: [encode(bg[0]) * bg[3], encode(bg[1]) * bg[3], encode(bg[2]) * bg[3], bg[3]], uDepth: view.convention.clearDepth });
      device.gl.bindVertexArray(null);
      device.gl.drawArrays(device.gl.TRIANGLES, 0, 3);
      resources.countDraw(1);
    } finally {
      device.state.pop();
    }
  }

  /**
   * Main pass: every shape writes its mirror's stencil value (0 for non-mirrors).
   * Reflection passes: only shapes Mirrored in that mirror, never the mirror itself.
   * Surface passes: only the mirror. Light passes leave mirrors out, whose colour is
   * their reflection and surface, composed already.
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const entry = this.passes.get(pass.name);
    if (pass.name === 'main') {
      const mirror = this.mirrorAt(shape, engine);
      const { mask } = pass.stencil(STENCIL);
      this.services.resources.device.state.push({
        stencil: { test: true, func: ['always', mirror ? this.mirrors.indexOf(mirror) + 1 : 0, mask], op: ['keep', 'keep', 'replace'], writeMask: mask },
      });
      return true;
    }
    if (!entry) return pass.type !== 'single-light' || !this.mirrorAt(shape, engine);
    const isThisMirror = this.isInstance(entry.mirror, shape, engine);
    if (entry.role === 'surface') return isThisMirror;
    if (isThisMirror) return false;
    return engine.poly('mirrored').some((a) => (a.attribute as Mirrored).mirror === entry.mirror.attribute);
  }

  /** @inheritdoc */
  override finishEval(pass: ActivePass): void {
    if (pass.name === 'main') this.services.resources.device.state.pop();
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    if (this.passes.has(pass.name) && this.pushed > 0) {
      this.pushed--;
      this.services.resources.device.state.pop();
    }
  }

  private mirrorAt(shape: Shape, engine: Engine): MirrorInstance | undefined {
    if (!engine.mono('mirror')) return undefined;
    return this.mirrors.find((m) => this.isInstance(m, shape, engine));
  }

  private isInstance(mirror: MirrorInstance, shape: Shape, engine: Engine): boolean {
    return mirror.shape === shape && sameMatrix(mirror.worldMatrix, engine.worldMatrix);
  }
}
