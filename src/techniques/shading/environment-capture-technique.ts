/**
 * Environment lights captured from the scene: per captured `EnvironmentLight` a
 * dynamic cube is rendered from its capture point as an environment mirror renders
 * its own — six full-shading passes, one per face, each with its own 90° view, in
 * linear half float — leaving out every shape the light itself lights (its effect
 * geometry; the rest of the scene is its cause). After the sixth face the cube is
 * prefiltered like an image (specular mip chain, irradiance). The capture point is in
 * the frame where the light stands. The capture is reused while the scene is unchanged
 * (its deep version), however the camera moves.
 */
import { mat4, vec3 } from 'gl-matrix';
import type { CubeColorTarget } from '../../gl/cube-color-target.js';
import { cubeFaces } from '../../gl/cube-depth-target.js';
import { DeviceLimitError } from '../../gl/errors.js';
import type { Color4 } from '../../scene/color.js';
import type { EnvironmentLight } from '../../scene/environment-light.js';
import { InvalidValueError } from '../../scene/errors.js';
import type { Scene } from '../../scene/scene.js';
import type { Shape } from '../../scene/shape.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import type { Inspection } from '../core/inspection.js';
import { type PassResource, texture } from '../core/pass-declaration.js';
import { passView, premultipliedColor } from '../core/pass-view.js';
import { type ActivePass, Technique, type TechniqueFrame } from '../core/technique.js';
import { cubeFaceCameras, farthestCorner } from '../resources/cube-views.js';

/** The texture a captured environment is declared as. */
export function environmentCaptureTexture(light: EnvironmentLight, index: number): PassResource {
  return texture(`environment-capture:${light.label()}#${index + 1}`);
}

interface Capture {
  readonly light: EnvironmentLight;
  readonly signature: readonly unknown[];
  target: CubeColorTarget | undefined;
}

/** Captures and prefilters the frame's captured environments that are out of date. */
export class EnvironmentCaptureTechnique extends Technique {
  private readonly faces = new Map<string, { capture: Capture; face: number }>();
  private restore: WebGLFramebuffer | null = null;
  private pushed = false;

  constructor(
    private readonly services: FrameServices,
    private readonly lights: readonly EnvironmentLight[],
    private readonly scene: Scene,
    private readonly inspection: Inspection,
    private readonly background: Color4,
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'EnvironmentCaptureTechnique for EnvironmentLight';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const { resources, view } = this.services;
    if (!resources.device.capabilities.floatRenderTargets) {
      // Refused while planning, before any face target exists: an incomplete framebuffer would name no light.
      throw new DeviceLimitError(
        this.lights[0]!.label(),
        'EXT_color_buffer_float',
        'is captured from the scene into a half-float cube, which this context cannot render to',
      );
    }
    const cache = resources.cache('environmentLighting');
    // A frame that failed inside a capture pass did not end it.
    cache.capturing = false;
    const version = this.scene.deepVersion();
    const bounds = this.inspection.bounds;
    this.lights.forEach((light, index) => {
      const centre = this.captureCentre(light);
      // Far reaches every corner of the scene's bounds; near keeps 24-bit depth precise.
      const far = farthestCorner(centre, bounds, 1) * 1.01;
      const near = far * 1e-3;
      const size = light.cubeSize;
      const signature = [version, ...centre, size, near, far, ...this.background];
      const current = cache.captureIsCurrent(light, signature);
      const capture: Capture = { light, signature, target: undefined };
      const declared = environmentCaptureTexture(light, index);
      const cameras = cubeFaceCameras(light.label(), centre, near, far);
      cubeFaces.forEach((face, f) => {
        const name = `${declared.kind === 'texture' ? declared.name : ''}:${face}`;
        if (!current) this.faces.set(name, { capture, face: f });
        // Glass, CSG solids, alternatives and shadow maps join reflected views by this list: a capture is one.
        this.services.reflectionPasses.push(name);
        this.services.plainMirrorPasses.add(name);
        frame.requestPass({
          name,
          type: 'full-shading',
          view: passView(cameras[f]!, view.convention, size, size, 'linear'),
          writes: [declared],
          reason: current
            ? 'reused: the scene is unchanged since the environment was captured'
            : `captures the shapes ${light.label()} does not light into a ${size}² half-float cube face seen from its capture point`,
        });
      });
    });
  }

  /**
   * The capture point in world space: `capture.position` in the frame where the light
   * stands, as a point light's position is, so a capture follows its Transform. A light
   * reached at two places with different frames would need two cubes, and is refused.
   */
  private captureCentre(light: EnvironmentLight): vec3 {
    const frames = this.inspection.lights.filter((instance) => instance.light === light).map((i) => i.frame);
    const centre = vec3.transformMat4(vec3.create(), light.capture!.position, frames[0] ?? mat4.create());
    for (const frame of frames.slice(1)) {
      const other = vec3.transformMat4(vec3.create(), light.capture!.position, frame);
      if (!vec3.exactEquals(other, centre))
        throw new InvalidValueError(
          light.label(),
          'capture.position',
          `the light is reached at ${frames.length} places of the scene, which put its capture point at [${[...centre].join(', ')}] and [${[...other].join(', ')}]; one light captures one cube: give each place a light of its own`,
        );
    }
    return centre;
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const entry = this.faces.get(pass.name);
    if (!entry) return false;
    const { resources, view } = this.services;
    const { gl } = resources.device;
    const { capture } = entry;
    const target = resources.cache('environmentLighting').captureTarget(capture.light, view.convention.depthFormat);
    capture.target = target;
    this.restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.faces[entry.face]!);
    resources.device.state.push({
      viewport: [0, 0, target.size, target.size],
      scissor: { enabled: false },
      stencil: { test: false },
    });
    this.pushed = true;
    resources.cache('environmentLighting').capturing = true;
    // Linear light, as these passes write; the frame's clear colour is set again at the start of every frame.
    gl.clearColor(...premultipliedColor(this.background, 'linear'));
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    return true;
  }

  /** Every shape but those the captured light lights. */
  override prepareEval(pass: ActivePass, _shape: Shape, engine: Engine): boolean {
    const entry = this.faces.get(pass.name);
    if (!entry) return true;
    return !engine.poly('light').some((a) => a.attribute === entry.capture.light);
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    const entry = this.faces.get(pass.name);
    if (!entry || !this.pushed) return;
    this.pushed = false;
    const { resources } = this.services;
    resources.cache('environmentLighting').capturing = false;
    resources.device.state.pop();
    resources.device.gl.bindFramebuffer(resources.device.gl.FRAMEBUFFER, this.restore);
    const { capture } = entry;
    if (entry.face === 5 && capture.target) {
      const { handle } = capture.target;
      capture.target = undefined;
      resources.cache('environmentLighting').captured(capture.light, handle, capture.signature);
    }
  }
}
