/**
 * Shadow volumes inside planar reflections: the reflected camera sees the reflected
 * volumes. For every reflected view of the frame — a stencil mirror's, drawn into its
 * stencil region of the frame target, and a texture mirror's, drawn into a target of its
 * own — the view's full-shading pass leaves the light out; a volume pass counts the
 * volumes of the light's casters behind the reflected surface (z-fail, the reflected
 * camera's oblique projection without a far plane), and a light pass adds the light on
 * the shapes Mirrored in that mirror where the count is 0. In a stencil mirror the count
 * takes the lowest stencil bits, the mirror ids the bits above (the planner allocates
 * both), and both passes hold to the mirror's region; both run before the mirror's
 * surface is blended over its reflection. Cube faces of environment mirrors get no
 * volumes: the shadow choice refuses volumes there.
 */
import type { ReadonlyMat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { Mirror, Mirrored } from '../../scene/mirror.js';
import type { ShadowRole } from '../../scene/shadow.js';
import type { Shape } from '../../scene/shape.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { isPlacedAt } from '../core/draw-item.js';
import { stencil, type PassResource } from '../core/pass-declaration.js';
import type { PassView } from '../core/pass-view.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import type { ShadowedLight } from './declarations.js';
import { drawShadowVolume, lightPassState, SHADOW_VOLUME_COUNT_BITS, volumeCountState } from './volume-technique.js';

/** One reflected view's pair of passes. */
interface ReflectedVolumeView {
  readonly view: PassView;
  readonly mirror: Mirror;
  readonly shape: Shape;
  readonly worldMatrix: ReadonlyMat4;
  readonly count: string;
  /** A texture mirror's own target, bound for both passes. */
  readonly target?: RenderTarget;
  /** A stencil mirror's region: its stencil name and id. */
  readonly region?: { readonly name: string; readonly id: number };
  readonly role: 'volumes' | 'light';
}

/** Draws one light's shadow volumes in the frame's planar reflections. */
export class ReflectedShadowVolumeTechnique extends Technique {
  private readonly passes = new Map<string, ReflectedVolumeView>();
  private readonly receiverPushes: boolean[] = [];
  private restore: WebGLFramebuffer | null = null;
  private pushed = false;

  constructor(
    private readonly services: FrameServices,
    private readonly shadow: ShadowedLight,
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return `ReflectedShadowVolumeTechnique for ${this.shadow.light.label()}`;
  }

  /** Started after the mirror techniques, which name their reflected views in their own `start`. */
  override start(frame: TechniqueFrame): void {
    const { light } = this.shadow;
    const views: {
      pass: string;
      name: string;
      view: PassView;
      mirror: Mirror;
      shape: Shape;
      worldMatrix: ReadonlyMat4;
      reflection: PassResource;
      target?: RenderTarget;
      region?: { resource: PassResource; name: string; id: number };
    }[] = [
      ...this.services.mirrorViews.map((m) => ({
        pass: `mirror:${m.name}`,
        name: m.name,
        view: m.view,
        mirror: m.mirror,
        shape: m.shape,
        worldMatrix: m.worldMatrix,
        reflection: m.reflection,
        region: { resource: m.region, name: m.regionName, id: m.id },
      })),
      ...this.services.textureMirrorViews.map((m) => ({
        pass: m.pass,
        name: m.pass,
        view: m.view,
        mirror: m.mirror,
        shape: m.shape,
        worldMatrix: m.worldMatrix,
        reflection: m.texture,
        target: m.target,
      })),
    ];
    for (const v of views) {
      let claimed = this.services.claimedLightsIn.get(v.pass);
      if (!claimed) this.services.claimedLightsIn.set(v.pass, (claimed = new Set()));
      claimed.add(light);
      const count = `shadow-volume:${light.label()} in ${v.name}`;
      const counter = stencil(count, SHADOW_VOLUME_COUNT_BITS, { counter: true });
      const region = v.region ? [v.region.resource] : [];
      const where = v.region ? `where stencil = ${v.region.id}` : 'in its target';
      const base = {
        view: v.view,
        mirror: v.mirror,
        shape: v.shape,
        worldMatrix: v.worldMatrix,
        count,
        ...(v.target ? { target: v.target } : {}),
        ...(v.region ? { region: { name: v.region.name, id: v.region.id } } : {}),
      };
      // Reading and writing the reflection puts both passes after the view's pass and before what shows it.
      this.passes.set(`shadow-volume:${light.label()} in ${v.name}`, { ...base, role: 'volumes' });
      frame.requestPass({
        name: `shadow-volume:${light.label()} in ${v.name}`,
        type: 'non-shading',
        view: v.view,
        reads: [...region, v.reflection],
        writes: [v.reflection, counter],
        culling: {
          kind: 'none',
          why: 'shadow volumes reach from their casters to infinity, into the view from outside it',
        },
        reason: `counts the volumes of ${light.label()}'s casters behind the surface the reflected camera sees ${where} (z-fail, infinite far plane)`,
      });
      this.passes.set(`shadow-light:${light.label()} in ${v.name}`, { ...base, role: 'light' });
      frame.requestPass({
        name: `shadow-light:${light.label()} in ${v.name}`,
        type: 'single-light',
        light,
        view: v.view,
        reads: [...region, counter, v.reflection],
        writes: [v.reflection],
        reason: `adds ${light.label()} to the shapes Mirrored in ${v.mirror.label()} ${where} and the count is 0`,
      });
    }
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const entry = this.passes.get(pass.name);
    if (!entry) return false;
    const { device } = this.services.resources;
    const { gl } = device;
    const { mask } = pass.stencil(entry.count);
    if (entry.target) {
      this.restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
      gl.bindFramebuffer(gl.FRAMEBUFFER, entry.target.handle);
    }
    if (entry.role === 'volumes') {
      if (entry.target) {
        // The mirror's own target: its counter starts from zero here, not in the frame target the planner clears.
        device.state.push({ stencil: { writeMask: mask }, scissor: { enabled: false } });
        gl.clearStencil(0);
        gl.clear(gl.STENCIL_BUFFER_BIT);
        device.state.pop();
      }
      device.state.push(volumeCountState(mask, this.regionTest(pass, entry)));
    } else {
      const region = this.regionTest(pass, entry);
      device.state.push({
        ...lightPassState,
        stencil: region.mask
          ? { test: true, func: ['equal', region.ref, region.mask], op: ['keep', 'keep', 'keep'], writeMask: 0 }
          : { test: false },
      });
    }
    this.pushed = true;
    return true;
  }

  /** The stencil mirror's region as a stencil test (ref, mask); none for a texture mirror. */
  private regionTest(pass: ActivePass, entry: ReflectedVolumeView): { ref: number; mask: number } {
    if (!entry.region) return { ref: 0, mask: 0 };
    const { mask, shift } = pass.stencil(entry.region.name);
    return { ref: entry.region.id << shift, mask };
  }

  /** Volume passes: the light's casters. Light passes: the shapes Mirrored in the mirror that the light lights, receivers where the count is 0. */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const entry = this.passes.get(pass.name);
    if (!entry) return true;
    const { light } = this.shadow;
    if (entry.role === 'volumes')
      return engine.poly('shadow-casting').some((a) => (a.attribute as ShadowRole).light === light);
    if (isPlacedAt({ shape: entry.shape, worldMatrix: entry.worldMatrix }, shape, engine.worldMatrix)) return false;
    if (!engine.poly('mirrored').some((a) => (a.attribute as Mirrored).mirror === entry.mirror)) return false;
    if (!engine.poly('light').some((a) => a.attribute === light)) return false;
    const receives = engine.poly('shadowed').some((a) => (a.attribute as ShadowRole).light === light);
    if (receives) {
      const region = this.regionTest(pass, entry);
      const { mask } = pass.stencil(entry.count);
      this.services.resources.device.state.push({
        stencil: {
          test: true,
          func: ['equal', region.ref, region.mask | mask],
          op: ['keep', 'keep', 'keep'],
          writeMask: 0,
        },
      });
    }
    this.receiverPushes.push(receives);
    return true;
  }

  /** @inheritdoc */
  override finishEval(pass: ActivePass): void {
    const entry = this.passes.get(pass.name);
    if (entry?.role === 'light' && this.receiverPushes.pop()) this.services.resources.device.state.pop();
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const entry = this.passes.get(pass.name);
    if (entry?.role !== 'volumes') return false;
    drawShadowVolume(this.services, entry.view, this.shadow, shape, engine);
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    const entry = this.passes.get(pass.name);
    if (!entry || !this.pushed) return;
    this.pushed = false;
    const { device } = this.services.resources;
    device.state.pop();
    if (entry.target) device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.restore);
  }
}
