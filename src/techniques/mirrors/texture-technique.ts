/**
 * Planar mirrors through a texture: per mirror the reflected view —
 * the same reflected camera and oblique near plane as the stencil technique — is
 * rendered into an offscreen target first, and the shading passes then mix it into the
 * mirror's colour at each fragment's screen position (the reflected image is rendered
 * from the camera's own viewpoint, so it lines up with the screen). It needs no
 * stencil bits, which is why `auto` takes it where the target has none; the texture is
 * aligned with the camera's screen only, so views of other passes show the mirror as a
 * plain surface.
 */
import { mat4, vec3 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { Color4 } from '../../scene/color.js';
import type { Mirrored } from '../../scene/mirror.js';
import type { Shape } from '../../scene/shape.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { texture, type PassResource } from '../core/pass-declaration.js';
import { premultipliedColor } from '../core/pass-view.js';
import { transformBounds } from '../core/inspection.js';
import { reflectionCulling } from './culling.js';
import { facesEye, isPlacedAt, mirrorPlane, reflectedView } from './reflected-view.js';
import type { MirrorInstance } from './stencil-technique.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';

/** The texture a texture mirror's reflection is declared as. */
export function mirrorTexture(mirror: MirrorInstance, index: number): PassResource {
  return texture(`mirror-texture:${mirror.shape.label()}#${index + 1}`);
}

/** Draws planar mirrors through reflection textures. */
export class TextureMirrorTechnique extends Technique {
  private readonly passes = new Map<string, { mirror: MirrorInstance; target: RenderTarget }>();
  private readonly acquired: RenderTarget[] = [];
  /** Passes of mirrors outside the camera's view. */
  private readonly unseen = new Set<string>();
  private restore: WebGLFramebuffer | null = null;
  private pushed = false;

  /** `why` says why these mirrors are drawn this way. */
  constructor(
    private readonly services: FrameServices,
    private readonly mirrors: readonly MirrorInstance[],
    private readonly background: Color4,
    private readonly why: string,
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'TextureMirrorTechnique for PlanarMirror';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const { view } = this.services;
    const eye = vec3.transformMat4(
      vec3.create(),
      [0, 0, 0],
      mat4.invert(new Float64Array(16) as unknown as mat4, view.view)!,
    );
    this.mirrors.forEach((mirror, index) => {
      const plane = mirrorPlane(mirror);
      const seen = facesEye(plane, eye) ? reflectedView(view, plane) : null;
      // Its sRGB texture stores linear light, also when the frame itself goes to the canvas in sRGB values.
      const reflected = seen && { ...seen, output: 'linear' as const };
      const declared = mirrorTexture(mirror, index);
      const name = declared.kind === 'texture' ? declared.name : '';
      if (!reflected) {
        // Seen from behind: nothing to reflect, but the main pass reads the texture.
        frame.requestPass({
          name,
          type: 'non-shading',
          writes: [declared],
          reason: 'the mirror is seen from behind: no reflection',
        });
        return;
      }
      // Nothing samples the reflection of a mirror outside the view (other views show it as a plain surface).
      const bounds = transformBounds(mirror.shape.geometry.bounds, mirror.worldMatrix);
      if (!this.services.culling.sees(bounds)) {
        this.unseen.add(name);
        frame.requestPass({
          name,
          type: 'non-shading',
          writes: [declared],
          reason: `would render the shapes Mirrored in ${mirror.attribute.label()} into a texture`,
        });
        return;
      }
      const target = this.services.targets.acquire(view.width, view.height, view.convention.depthFormat);
      this.acquired.push(target);
      this.passes.set(name, { mirror, target });
      const list = this.services.reflections.get(mirror.shape) ?? [];
      list.push({
        worldMatrix: mirror.worldMatrix,
        lookup: {
          kind: 'screen',
          texture: target.colorTextures[0]!.handle,
          brightness: mirror.attribute.brightness,
          tint: mirror.attribute.linearColor(),
        },
      });
      this.services.reflections.set(mirror.shape, list);
      this.services.reflectionPasses.push(name);
      this.services.textureMirrorViews.push({
        pass: name,
        view: reflected,
        mirror: mirror.attribute,
        shape: mirror.shape,
        worldMatrix: mirror.worldMatrix,
        target,
        texture: declared,
      });
      frame.requestPass({
        name,
        type: 'full-shading',
        view: reflected,
        reads: [...this.services.reflectionReads],
        writes: [declared],
        // Bumped normals look the texture up off the mirror's own pixels: those mirrors cull by the whole reflected view.
        ...(mirror.bumpmap ? {} : { culling: reflectionCulling(view, reflected, bounds) }),
        reason: `renders the shapes Mirrored in ${mirror.attribute.label()} with the reflected camera into a ${view.width}×${view.height} texture, oblique near plane on the mirror (${this.why})`,
      });
    });
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    if (this.unseen.has(pass.name))
      pass.skip("the mirror lies outside the camera's view, so nothing samples its reflection");
    const entry = this.passes.get(pass.name);
    if (!entry) return false;
    const { device } = this.services.resources;
    const { gl } = device;
    this.restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, entry.target.handle);
    device.state.push({ stencil: { test: false }, scissor: { enabled: false } });
    this.pushed = true;
    // Linear light, as these passes write; the frame's clear colour is set again at the start of every frame.
    gl.clearColor(...premultipliedColor(entry.mirror.attribute.background ?? this.background, 'linear'));
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    return true;
  }

  /** Only shapes Mirrored in the pass's mirror, never the mirror itself. */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const entry = this.passes.get(pass.name);
    if (!entry) return true;
    if (isPlacedAt(entry.mirror, shape, engine.worldMatrix)) return false;
    return engine.poly('mirrored').some((a) => (a.attribute as Mirrored).mirror === entry.mirror.attribute);
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    if (!this.passes.has(pass.name) || !this.pushed) return;
    this.pushed = false;
    const { device } = this.services.resources;
    device.state.pop();
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.restore);
  }

  /** @inheritdoc */
  override stop(): void {
    for (const target of this.acquired) this.services.targets.release(target);
    this.acquired.length = 0;
  }
}
