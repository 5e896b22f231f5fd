/**
 * Shadow volumes: exact hard shadows from closed casters. After the
 * main pass (which leaves the light out), the volumes of the light's casters are
 * drawn without colour or depth writes, both faces in one pass with separate stencil
 * operations — back faces behind the visible surface increment, front faces behind it
 * decrement (z-fail) — so the count is the number of volumes the visible point lies
 * in, also with the camera inside one. Volumes reach infinity (w = 0) and the frame's
 * projection has no far plane, so nothing is clipped and no caps are cut. The light
 * pass then adds the light on receivers where the count is 0, and everywhere on the
 * shapes it lights that do not receive its shadow.
 */
import { mat4, vec4 } from 'gl-matrix';
import type { ShadowRole } from '../../scene/shadow.js';
import type { Shape } from '../../scene/shape.js';
import { composeShadowVolumeProgram, shadowVolumeProgramKey } from '../../shaders/shadow-volume-program.js';
import type { RenderStateChange } from '../../gl/render-state.js';
import type { Engine } from '../core/engine.js';
import type { PassView } from '../core/pass-view.js';
import type { FrameServices } from '../core/frame-services.js';
import { color, depth, stencil } from '../core/pass-declaration.js';
import type { ShadowedLight } from './declarations.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';

/**
 * Bits of the count. Counting wraps modulo 2⁶, so a point is misjudged only when
 * exactly 64 volumes overlap it; the other bits stay free for other techniques.
 */
export const SHADOW_VOLUME_COUNT_BITS = 6;

/**
 * The volume pass's state: no colour or depth writes, both faces, z-fail counting into
 * `countMask` (back faces behind the surface increment, front faces decrement); in a
 * stencil mirror's reflection only where `region` holds.
 */
export function volumeCountState(
  countMask: number,
  region: { readonly ref: number; readonly mask: number } = { ref: 0, mask: 0 },
): RenderStateChange {
  return {
    colorMask: [false, false, false, false],
    depth: { write: false },
    blend: { enabled: false },
    cull: { enabled: false },
    stencil: {
      test: true,
      func: region.mask ? ['equal', region.ref, region.mask] : ['always', 0, countMask],
      writeMask: countMask,
      opFront: ['keep', 'decr-wrap', 'keep'],
      opBack: ['keep', 'incr-wrap', 'keep'],
    },
  };
}

/** The light pass's state: the light added where the depth is the visible surface's. */
export const lightPassState: RenderStateChange = {
  depth: { func: 'equal', write: false },
  blend: { enabled: true, equation: ['add', 'add'], func: ['one', 'one', 'zero', 'one'] },
};

/** Draws the volume of `shadow`'s light for the caster `shape` at `engine`'s place, as `view` sees it. */
export function drawShadowVolume(
  services: FrameServices,
  view: PassView,
  shadow: ShadowedLight,
  shape: Shape,
  engine: Engine,
): void {
  const { resources } = services;
  const { instance } = shadow;
  const world = engine.worldMatrix;
  const inverse = mat4.invert(new Float64Array(16) as unknown as mat4, world);
  if (!inverse) return;
  const source = instance.worldPosition
    ? vec4.fromValues(instance.worldPosition[0], instance.worldPosition[1], instance.worldPosition[2], 1)
    : vec4.fromValues(instance.worldDirection![0], instance.worldDirection![1], instance.worldDirection![2], 0);
  const local = vec4.transformMat4(vec4.create(), source, inverse);
  const program = resources.programs.get(shadowVolumeProgramKey(view.fragmentDepth), () =>
    composeShadowVolumeProgram(view.fragmentDepth),
  );
  program.use();
  const modelView = mat4.multiply(new Float64Array(16) as unknown as mat4, view.view, world);
  program.set({
    uModelView: Float32Array.from(modelView),
    uProjection: view.projection,
    uFragmentDepth: view.fragmentDepthCoefficients,
  });
  // A mirroring transform turns the volume inside out: its faces' roles swap with the winding (a reflected view's too).
  resources.device.state.push({ cull: { frontFace: mat4.determinant(modelView) < 0 ? 'cw' : 'ccw' } });
  try {
    const triangles = resources.shadowVolumes.draw(shape, [local[0], local[1], local[2], local[3]]);
    resources.countDraw(triangles);
  } finally {
    resources.device.state.pop();
  }
}

/** Draws one light's shadow with stencil shadow volumes. */
export class ShadowVolumeTechnique extends Technique {
  private readonly volumePass: string;
  private readonly lightPass: string;
  private readonly countName: string;
  private readonly receiverPushes: boolean[] = [];
  private pushed = false;

  /** `why` says why this technique was chosen for the light, for `explain()`. */
  constructor(
    private readonly services: FrameServices,
    private readonly shadow: ShadowedLight,
    private readonly why: string,
  ) {
    super();
    const name = shadow.light.label();
    this.volumePass = `shadow-volume:${name}`;
    this.lightPass = `shadow-light:${name}`;
    this.countName = `shadow-volume:${name}`;
  }

  /** @inheritdoc */
  get label(): string {
    return `ShadowVolumeTechnique for ${this.shadow.light.label()}`;
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const { light, casters, receivers } = this.shadow;
    this.services.claimedLights.add(light);
    const count = stencil(this.countName, SHADOW_VOLUME_COUNT_BITS, { counter: true });
    const casterCount = `${casters.length} caster instance${casters.length === 1 ? '' : 's'}`;
    frame.requestPass({
      name: this.volumePass,
      type: 'non-shading',
      reads: [depth()],
      writes: [count],
      // A caster outside the view casts into it: its volume reaches to infinity.
      culling: {
        kind: 'none',
        why: 'shadow volumes reach from their casters to infinity, into the view from outside it',
      },
      reason: `counts the volumes of ${casterCount} behind the visible surface (z-fail, both faces in one pass, infinite far plane)`,
    });
    frame.requestPass({
      name: this.lightPass,
      type: 'single-light',
      light,
      reads: [depth(), count],
      writes: [color('add')],
      reason: `adds ${light.label()} where the count is 0 on ${receivers.length} receiver instance${receivers.length === 1 ? '' : 's'} (${this.why})`,
    });
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const { device } = this.services.resources;
    if (pass.name === this.volumePass) {
      device.state.push(volumeCountState(pass.stencil(this.countName).mask));
    } else if (pass.name === this.lightPass) {
      device.state.push(lightPassState);
    } else {
      return false;
    }
    this.pushed = true;
    return true;
  }

  /** Volumes of the light's casters; in the light pass, receivers are limited to count 0. */
  override prepareEval(pass: ActivePass, _shape: Shape, engine: Engine): boolean {
    const { light } = this.shadow;
    if (pass.name === this.volumePass)
      return engine.poly('shadow-casting').some((a) => (a.attribute as ShadowRole).light === light);
    if (pass.name !== this.lightPass) return true;
    if (!engine.poly('light').some((a) => a.attribute === light)) return false;
    const receives = engine.poly('shadowed').some((a) => (a.attribute as ShadowRole).light === light);
    if (receives) {
      const { mask } = pass.stencil(this.countName);
      this.services.resources.device.state.push({
        stencil: { test: true, func: ['equal', 0, mask], op: ['keep', 'keep', 'keep'], writeMask: 0 },
      });
    }
    this.receiverPushes.push(receives);
    return true;
  }

  /** @inheritdoc */
  override finishEval(pass: ActivePass): void {
    if (pass.name === this.lightPass && this.receiverPushes.pop()) this.services.resources.device.state.pop();
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name !== this.volumePass) return false;
    drawShadowVolume(this.services, this.services.view, this.shadow, shape, engine);
    return true;
  }

  /** @inheritdoc */
  override finishPass(): void {
    if (!this.pushed) return;
    this.pushed = false;
    this.services.resources.device.state.pop();
  }
}
