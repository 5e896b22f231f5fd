/**
 * Planar mirrors with the stencil buffer. The main pass
 * marks each visible mirror with its own stencil value (every shape writes its
 * mirror's value, or 0, where its fragment wins the depth test, so the final value is
 * the visible surface's). Then per mirror: its region is cleared to the mirror's
 * background at the far depth, the shapes `Mirrored` in it are drawn with the
 * reflected camera, restricted to the region, with an oblique near plane on the mirror
 * (nothing behind the mirror comes in front of it), and finally the mirror's own
 * surface is drawn over the reflection, weighted by 1 − brightness, restoring its
 * depth for the passes that follow. One bounce: mirrors seen in a mirror are surfaces.
 *
 * That weighting is only right in linear light. Into a frame target of linear light
 * the surface is blended over the reflection. Into the canvas, whose values are sRGB
 * encoded, no blend is exact, so the reflection's pixels (the mirror's screen rectangle)
 * are copied into a texture and the surface's shader decodes and mixes them, as a
 * texture mirror's does: the frame needs no target of its own and no copy to the canvas.
 */
import { mat4, vec3, type ReadonlyMat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { RenderStateChange } from '../../gl/render-state.js';
import { projectBox } from '../../gl/scissor-box.js';
import type { Color4 } from '../../scene/color.js';
import type { Light } from '../../scene/light.js';
import type { Mirrored, PlanarMirror } from '../../scene/mirror.js';
import type { Shape } from '../../scene/shape.js';
import type { Bumpmap } from '../../scene/surface-shading.js';
import { composeRegionClearProgram, regionClearProgramKey } from '../../shaders/region-clear-program.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { premultipliedColor } from '../core/pass-view.js';
import { transformBounds } from '../core/inspection.js';
import { reflectionCulling } from './culling.js';
import { facesEye, isPlacedAt, mirrorPlane, reflectedView } from './reflected-view.js';
import { color, depth, stencil, texture, type PassResource } from '../core/pass-declaration.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';

/** One mirror shape instance of the frame. */
export interface MirrorInstance {
  /** The PlanarMirror in effect. */
  readonly attribute: PlanarMirror;
  /** The Facet shape that mirrors. */
  readonly shape: Shape;
  /** Its object → world, float64. */
  readonly worldMatrix: ReadonlyMat4;
  /** The mirror's Bumpmap, if it has one: only a texture reflection can follow bumped normals. */
  readonly bumpmap?: Bumpmap;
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

/** Draws the frame's planar mirrors. */
export class StencilMirrorTechnique extends Technique {
  private readonly passes = new Map<
    string,
    {
      mirror: MirrorInstance;
      id: number;
      role: 'reflection' | 'surface';
      /** The mirror's screen rectangle `[x, y, width, height]`: its passes scissor to it. */
      box: readonly [number, number, number, number];
    }
  >();
  /** Reflection passes of mirrors outside the camera's view. */
  private readonly unseen = new Set<string>();
  private pushed = 0;
  /** Per shape of the main pass, whether prepareEval pushed its mirror's stencil value (innermost last). */
  private readonly marks: boolean[] = [];
  /** Mirrors whose region their reflection and surface passes recolour this frame. */
  private readonly recoloured = new Set<MirrorInstance>();
  /** Surface passes that mix the reflection in the shader (sRGB output). */
  private readonly mixed = new Set<string>();
  /** Every light of the mirror drawn unlit in the main pass. */
  private readonly unlit = new Set<Light>();
  /** The texture the reflection is copied into for those passes (the frame's size, RGBA8). */
  private copy: RenderTarget | null = null;

  constructor(
    private readonly services: FrameServices,
    private readonly mirrors: readonly MirrorInstance[],
    private readonly background: Color4,
  ) {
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
    const eye = vec3.transformMat4(
      vec3.create(),
      [0, 0, 0],
      mat4.invert(new Float64Array(16) as unknown as mat4, view.view)!,
    );
    this.mirrors.forEach((mirror, index) => {
      const id = index + 1;
      const plane = mirrorPlane(mirror);
      // Seen from behind, a mirror reflects nothing: it is drawn as a surface only.
      if (!facesEye(plane, eye)) return;
      const reflected = reflectedView(this.services.view, plane);
      if (!reflected) return;
      const name = `${mirror.shape.label()}#${id}`;
      const bounds = transformBounds(mirror.shape.geometry.bounds, mirror.worldMatrix);
      // A mirror outside the view marks no stencil: its reflection would be drawn nowhere.
      if (!this.services.culling.sees(bounds)) {
        this.unseen.add(`mirror:${name}`);
        frame.requestPass({
          name: `mirror:${name}`,
          type: 'full-shading',
          reads: [region],
          writes: [color('replace'), depth()],
          reason: `would draw the shapes Mirrored in ${mirror.attribute.label()}`,
        });
        return;
      }
      // The region lies within the mirror's screen rectangle: outside it the passes need not even rasterise.
      const clipFromWorld = mat4.multiply(mat4.create(), view.projection as unknown as mat4, view.view);
      const box = projectBox(bounds.min, bounds.max, clipFromWorld, view.width, view.height).rect;
      this.passes.set(`mirror:${name}`, { mirror, id, role: 'reflection', box });
      const reflection = texture(`reflection:${name}`);
      this.services.mirrorViews.push({
        name,
        view: reflected,
        mirror: mirror.attribute,
        region,
        regionName: STENCIL,
        id,
        brightness: mirror.attribute.brightness,
        shape: mirror.shape,
        worldMatrix: mirror.worldMatrix,
        reflection,
      });
      this.passes.set(`mirror-surface:${name}`, { mirror, id, role: 'surface', box });
      this.recoloured.add(mirror);
      if (view.output === 'srgb') this.mixed.add(`mirror-surface:${name}`);
      // Light passes leave mirrors out: the surface is lit here by every light, claimed ones too.
      this.services.passesShadingClaimedLights.add(`mirror-surface:${name}`);
      this.services.reflectionPasses.push(`mirror:${name}`);
      frame.requestPass({
        name: `mirror:${name}`,
        type: 'full-shading',
        view: reflected,
        reads: [region],
        writes: [color('replace'), depth(), reflection],
        culling: reflectionCulling(view, reflected, bounds),
        reason: `draws the shapes Mirrored in ${mirror.attribute.label()} with the reflected camera where stencil = ${id}, with an oblique near plane on the mirror`,
      });
      frame.requestPass({
        name: `mirror-surface:${name}`,
        type: 'full-shading',
        reads: [region, reflection],
        writes: [color('replace'), depth()],
        reason:
          view.output === 'srgb'
            ? `draws the mirror's own surface, mixing in its reflection copied from the frame (brightness ${mirror.attribute.brightness}) in the shader, and restores its depth`
            : `draws the mirror's own surface over its reflection (brightness ${mirror.attribute.brightness}) and restores its depth`,
      });
    });
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    if (this.unseen.has(pass.name)) {
      pass.skip("the mirror lies outside the camera's view, so its reflection would be seen nowhere");
      return false;
    }
    const entry = this.passes.get(pass.name);
    const { device } = this.services.resources;
    if (!entry) {
      if (pass.name !== 'main') return false;
      // Every shape writes 0 where it wins the depth test; mirrors change just the value, shape by shape.
      const { mask } = pass.stencil(STENCIL);
      device.state.push({
        stencil: { test: true, func: ['always', 0, mask], op: ['keep', 'keep', 'replace'], writeMask: mask },
      });
      this.pushed++;
      return true;
    }
    const { mask, shift } = pass.stencil(STENCIL);
    const inRegion = {
      test: true,
      func: ['equal', entry.id << shift, mask] as const,
      op: ['keep', 'keep', 'keep'] as const,
      writeMask: 0,
    };
    const scissor = { enabled: true, box: entry.box };
    if (entry.role === 'reflection') {
      device.state.push({ stencil: inRegion, scissor });
      this.clearRegion(entry.mirror);
    } else if (this.mixed.has(pass.name)) {
      this.copyReflection(entry.mirror, entry.box);
      device.state.push({
        stencil: inRegion,
        scissor,
        depth: { func: 'always', write: true },
        blend: { enabled: false },
      });
    } else {
      const b = entry.mirror.attribute.brightness;
      this.tintRegion(entry.mirror, inRegion);
      device.state.push({
        stencil: inRegion,
        scissor,
        depth: { func: 'always', write: true },
        blend: {
          enabled: true,
          equation: ['add', 'add'],
          func: ['one-minus-constant-alpha', 'constant-alpha', 'zero', 'one'],
          color: [0, 0, 0, b],
        },
      });
    }
    this.pushed++;
    return true;
  }

  /**
   * Copies the mirror's screen rectangle of the bound target (its reflection, sRGB
   * encoded) into the copy texture, and lets the surface pass's shading mix it in.
   */
  private copyReflection(mirror: MirrorInstance, box: readonly [number, number, number, number]): void {
    const { resources, view } = this.services;
    const { gl } = resources.device;
    this.copy ??= this.services.targets.acquire(view.width, view.height, null, { color: ['rgba8'] });
    const texture = this.copy.colorTextures[0]!.handle;
    const [x, y, width, height] = box;
    if (width > 0 && height > 0) {
      gl.bindTexture(gl.TEXTURE_2D, texture);
      gl.copyTexSubImage2D(gl.TEXTURE_2D, 0, x, y, x, y, width, height);
      gl.bindTexture(gl.TEXTURE_2D, null);
    }
    const list = this.services.reflections.get(mirror.shape) ?? [];
    list.push({
      worldMatrix: mirror.worldMatrix,
      lookup: {
        kind: 'screen-srgb',
        texture,
        brightness: mirror.attribute.brightness,
        tint: mirror.attribute.linearColor(),
      },
    });
    this.services.reflections.set(mirror.shape, list);
  }

  /** The region of one mirror gets its background colour and the far depth. */
  private clearRegion(mirror: MirrorInstance): void {
    const { resources, view } = this.services;
    const { device } = resources;

    const program = resources.programs.get(regionClearProgramKey, composeRegionClearProgram);
    device.state.push({
      depth: { test: true, func: 'always', write: true },
      blend: { enabled: false },
      cull: { enabled: false },
    });
    try {
      program.use();
      program.set({
        uColor: premultipliedColor(mirror.attribute.background ?? this.background, view.output),
        uDepth: view.convention.clearDepth,
      });
      device.gl.bindVertexArray(null);
      device.gl.drawArrays(device.gl.TRIANGLES, 0, 3);
      resources.countDraw(1);
    } finally {
      device.state.pop();
    }
  }

  /**
   * Multiplies the reflection in the mirror's region by the mirror's tint. A draw of its
   * own, because WebGL refuses a blend that weighs by a constant colour and a constant alpha at once.
   */
  private tintRegion(mirror: MirrorInstance, inRegion: RenderStateChange['stencil']): void {
    const color = mirror.attribute.color;
    if (color[0] === 1 && color[1] === 1 && color[2] === 1) return;
    const { resources, view } = this.services;
    const { device } = resources;
    const program = resources.programs.get(regionClearProgramKey, composeRegionClearProgram);
    device.state.push({
      stencil: inRegion,
      depth: { test: false, write: false },
      blend: { enabled: true, equation: ['add', 'add'], func: ['zero', 'src-color', 'zero', 'one'] },
      cull: { enabled: false },
    });
    try {
      program.use();
      program.set({ uColor: premultipliedColor([color[0], color[1], color[2], 1], view.output), uDepth: 0 });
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
      if (mirror) {
        // The whole stencil state, not just the value: another participant may have pushed its own since preparePass.
        // The region's bits sit above a shadow-volume counter of a reflected view, which the planner gives the lowest bits.
        const { mask, shift } = pass.stencil(STENCIL);
        this.services.resources.device.state.push({
          stencil: {
            test: true,
            func: ['always', (this.mirrors.indexOf(mirror) + 1) << shift, mask],
            op: ['keep', 'keep', 'replace'],
            writeMask: mask,
          },
        });
      }
      this.marks.push(mirror !== undefined);
      return true;
    }
    if (!entry) return pass.type !== 'single-light' || !this.mirrorAt(shape, engine);
    const isThisMirror = this.isInstance(entry.mirror, shape, engine);
    if (entry.role === 'surface') return isThisMirror;
    if (isThisMirror) return false;
    return engine.poly('mirrored').some((a) => (a.attribute as Mirrored).mirror === entry.mirror.attribute);
  }

  /**
   * Main pass: a mirror whose region its own passes clear and recolour counts there for
   * its depth and stencil only, so it is drawn unlit instead of shading every light twice.
   */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name !== 'main') return false;
    const mirror = this.mirrorAt(shape, engine);
    if (!mirror || !this.recoloured.has(mirror)) return false;
    const item = this.services.items.collect(shape, engine);
    this.unlit.clear();
    for (const light of item.lights) this.unlit.add(light.light);
    this.services.shade(item, pass, { opaque: true, excludedLights: this.unlit });
    return true;
  }

  /** @inheritdoc */
  override finishEval(pass: ActivePass): void {
    if (pass.name === 'main' && this.marks.pop()) this.services.resources.device.state.pop();
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    // Only this surface pass mixes the copied reflection: later passes see the mirror as drawn.
    const entry = this.passes.get(pass.name);
    if (entry && this.mixed.has(pass.name)) {
      const list = this.services.reflections.get(entry.mirror.shape)!;
      list.pop();
      if (list.length === 0) this.services.reflections.delete(entry.mirror.shape);
    }
    if ((this.passes.has(pass.name) || pass.name === 'main') && this.pushed > 0) {
      this.pushed--;
      this.services.resources.device.state.pop();
    }
  }

  /** @inheritdoc */
  override stop(): void {
    if (this.copy) this.services.targets.release(this.copy);
    this.copy = null;
  }

  private mirrorAt(shape: Shape, engine: Engine): MirrorInstance | undefined {
    if (!engine.mono('mirror')) return undefined;
    return this.mirrors.find((m) => this.isInstance(m, shape, engine));
  }

  private isInstance(mirror: MirrorInstance, shape: Shape, engine: Engine): boolean {
    return isPlacedAt(mirror, shape, engine.worldMatrix);
  }
}
