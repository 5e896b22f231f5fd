import { mat3, mat4, vec3 } from 'gl-matrix';
import type { GLDevice } from '../gl/device.js';
import type { RenderTarget } from '../gl/framebuffer.js';
import type { Camera } from '../scene/camera.js';
import { srgbToLinear } from '../scene/color.js';
import { InvalidValueError } from '../scene/errors.js';
import type { Light } from '../scene/light.js';
import { Material } from '../scene/material.js';
import type { Scene } from '../scene/scene.js';
import type { Shape } from '../scene/shape.js';
import { Texture } from '../scene/texture.js';
import { Transform } from '../scene/transform.js';
import { ProgramCache } from '../shaders/program-cache.js';
import { composeStandardProgram } from '../shaders/standard-program.js';
import { chooseDepthConvention, depthConvention, type DepthConvention, type DepthConventionName } from './depth-convention.js';
import { Engine } from './engine.js';
import { fitsFloat32, float32Vector, largestMagnitude } from './float32-range.js';
import { FrameTarget } from './frame-target.js';
import { inspect, type Inspection } from './inspection.js';
import { packLights, viewLight, type ViewLight } from './light-uniforms.js';
import { MeshBufferCache } from './mesh-buffers.js';
import { TextureCache } from './texture-cache.js';

/** The material used where none is active. */
const defaultMaterial = new Material({ name: 'default' });

/** One shape instance as the main pass draws it. */
export interface DrawItem {
  readonly shape: Shape;
  /** Object → world, float64. */
  readonly worldMatrix: mat4;
  /** Object → view, float64: the camera translation is subtracted before anything is rounded. */
  readonly modelView: mat4;
  readonly material: Material;
  readonly texture: Texture | null;
  readonly lights: readonly ViewLight[];
  /** View-space depth of the bounds' centre, for back-to-front transparency. */
  readonly viewDepth: number;
}

/** Options of a renderer. */
export interface StandardRendererOptions {
  /**
   * Use this depth convention instead of the best one the context supports (for
   * measurements and comparisons; see `chooseDepthConvention`).
   */
  depthConvention?: DepthConventionName;
}

/** What the last frame did. */
export interface RenderStats {
  drawCalls: number;
  triangles: number;
  /** Programs compiled so far on this device. */
  programs: number;
  passes: number;
}

/** Options of one `render` call. */
export interface RenderOptions {
  /** Draw into this target instead of the canvas / default framebuffer. */
  target?: RenderTarget | null;
}

/**
 * The standard main pass (DESIGN §2): per-fragment Blinn-Phong with any number of
 * lights, diffuse textures and exact sRGB output. Opaque shapes are drawn first,
 * then shapes with alpha < 1 back to front with blending and no depth writes. The
 * TechniqueProcessor's main pass builds on this.
 *
 * Precision (DESIGN §5): model-view matrices and lights are computed in float64
 * relative to the camera and rounded once, so a scene 1e6 units from the origin
 * renders like the same scene at the origin; depth follows the most precise
 * `DepthConvention` the context supports, drawing into an offscreen float depth
 * buffer and blitting to the canvas where that convention needs one.
 */
export class StandardRenderer {
  private readonly programs: ProgramCache;
  private readonly meshes: MeshBufferCache;
  private readonly textures: TextureCache;
  private readonly requestedDepth: DepthConventionName | undefined;
  private convention: { epoch: number; value: DepthConvention; frame: FrameTarget | null } | undefined;
  /** Figures of the last frame. */
  readonly stats: RenderStats = { drawCalls: 0, triangles: 0, programs: 0, passes: 0 };

  constructor(readonly device: GLDevice, options: StandardRendererOptions = {}) {
    this.programs = new ProgramCache(device);
    this.meshes = new MeshBufferCache(device);
    this.textures = new TextureCache(device);
    this.requestedDepth = options.depthConvention;
  }

  /** The depth convention in use on the current context (re-chosen after a context restore). */
  get depthConvention(): DepthConvention {
    return this.conventionState().value;
  }

  /** How this renderer draws on this context, one fact per line (depth convention, targets). */
  explain(): string {
    const { value, frame } = this.conventionState();
    const where = frame
      ? (frame.canPresent() ? `offscreen rgba8 + ${value.depthFormat}, blitted to the canvas` : 'the multisampled canvas directly (its 24-bit depth)')
      : 'the canvas directly';
    return [`depth: ${value.describe()}`, `main pass draws into ${where}`].join('\n');
  }

  /**
   * Renders `scene` as seen by `camera`. Does nothing while the context is lost.
   * Throws `InvalidValueError` naming the node and property, before touching any GL
   * state, when a transform, light or the camera yields values beyond float32.
   */
  render(scene: Scene, camera: Camera, options: RenderOptions = {}): void {
    const { device } = this;
    if (device.lost) return;
    const gl = device.gl;
    const { value: convention, frame } = this.conventionState();
    const target = options.target ?? null;
    const width = target ? target.width : device.width;
    const height = target ? target.height : device.height;
    const view = camera.viewMatrix();
    const projection = float32Vector(camera, 'projectionMatrix', convention.projection(camera, width / height));
    const fragmentDepth = camera.orthographic ? 'none' : convention.fragmentDepth;
    const frameUniforms = {
      uProjection: projection,
      uOrthographic: camera.orthographic,
      uFragmentDepth: convention.fragmentDepthCoefficients(camera),
    };
    const items = this.collect(scene, camera, view, inspect(scene));

    const offscreen = target === null && frame !== null && frame.canPresent();
    if (offscreen) frame.bind();
    else gl.bindFramebuffer(gl.FRAMEBUFFER, target ? target.handle : null);
    device.state.push({ ...convention.state, viewport: [0, 0, width, height] });
    try {
      const bg = scene.background;
      // The clear colour is written as is: sRGB for the display target, linear for float ones.
      const floatTarget = target !== null && target.colorTextures[0]?.format !== 'rgba8';
      const toTarget = (c: number) => (floatTarget ? srgbToLinear(c) : c);
      gl.clearColor(toTarget(bg[0]), toTarget(bg[1]), toTarget(bg[2]), bg[3]);
      gl.clearDepth(convention.clearDepth);
      gl.clearStencil(0);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
      this.stats.drawCalls = 0;
      this.stats.triangles = 0;
      const output = floatTarget ? 'linear' : 'srgb';
      const opaque = items.filter((i) => i.material.alpha >= 1);
      const transparent = items.filter((i) => i.material.alpha < 1).sort((a, b) => a.viewDepth - b.viewDepth);
      for (const item of opaque) this.draw(item, frameUniforms, output, fragmentDepth);
      device.state.push({
        depth: { write: false },
        blend: { enabled: true, func: ['src-alpha', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha'] },
      });
      try {
        for (const item of transparent) this.draw(item, frameUniforms, output, fragmentDepth);
      } finally {
        device.state.pop();
      }
      // Blit while the convention's clip state is still set: in Chromium (ANGLE) a blit
      // right after switching clip control back cost ~25 ms a frame (measured, 512²).
      if (offscreen) frame.present();
    } finally {
      device.state.pop();
    }
    this.stats.programs = this.programs.size;
    this.stats.passes = 1;
  }

  /** Frees every GPU object the renderer made. */
  dispose(): void {
    this.programs.dispose();
    this.meshes.dispose();
    this.textures.dispose();
    this.convention?.frame?.dispose();
    this.convention = undefined;
  }

  private conventionState(): { value: DepthConvention; frame: FrameTarget | null } {
    const { device } = this;
    if (this.convention?.epoch !== device.epoch) {
      this.convention?.frame?.dispose();
      const caps = device.capabilities;
      const value = this.requestedDepth ? depthConvention(this.requestedDepth, caps) : chooseDepthConvention(caps);
      this.convention = { epoch: device.epoch, value, frame: value.offscreen ? new FrameTarget(device, value.depthFormat) : null };
    }
    return this.convention;
  }

  private collect(scene: Scene, camera: Camera, view: mat4, inspection: Inspection): DrawItem[] {
    const items: DrawItem[] = [];
    const engine = new Engine();
    const centre = vec3.create();
    engine.traverse(scene, {
      leave: (node, e) => {
        // Blame the transform where the world matrix leaves float32, not a shape after it.
        if (node instanceof Transform && !fitsFloat32(e.worldMatrix)) {
          throw new InvalidValueError(node.label(), 'matrix',
            `makes the world transform reach ${largestMagnitude(e.worldMatrix)}, beyond float32 (±3.4e38); nothing after it can be drawn`);
        }
      },
      shape: (shape, e) => {
        const material = (e.mono('material')?.attribute as Material | undefined) ?? defaultMaterial;
        const texture = (e.mono('texture')?.attribute as Texture | undefined) ?? null;
        const worldMatrix = mat4.copy(new Float64Array(16), e.worldMatrix);
        const modelView = mat4.multiply(new Float64Array(16), view, worldMatrix);
        if (!fitsFloat32(modelView)) {
          throw new InvalidValueError(camera.label(), 'position',
            `is so far from ${shape.label()} that its camera-relative transform reaches ${largestMagnitude(modelView)}, beyond float32 (±3.4e38)`);
        }
        const { min, max } = shape.geometry.bounds;
        for (const corner of [min, max]) {
          const v = vec3.transformMat4(new Float64Array(3), corner, modelView);
          if (!fitsFloat32(v)) {
            throw new InvalidValueError(shape.label(), 'geometry',
              `reaches ${largestMagnitude(v)} in view space under its transform, beyond float32 (±3.4e38)`);
          }
        }
        const lights = e.poly('light').map((a) => {
          const light = a.attribute as Light;
          return viewLight(light, inspection.lightFrame(light, a.worldMatrix), view);
        });
        vec3.lerp(centre, min as vec3, max as vec3, 0.5);
        const viewCentre = vec3.transformMat4(new Float64Array(3), centre, modelView);
        items.push({ shape, worldMatrix, modelView, material, texture, lights, viewDepth: viewCentre[2]! });
      },
    });
    return items;
  }

  private draw(
    item: DrawItem,
    frameUniforms: Record<string, Float32Array | boolean | number[]>,
    output: 'srgb' | 'linear',
    fragmentDepth: DepthConvention['fragmentDepth'],
  ): void {
    const { material, texture } = item;
    const packed = packLights(item.lights);
    const program = this.programs.get(composeStandardProgram({
      directionalLights: packed.counts.directional,
      pointLights: packed.counts.point,
      spotLights: packed.counts.spot,
      diffuseMap: texture !== null && item.shape.geometry.uvs !== undefined,
      doubleSided: material.doubleSided,
      output,
      fragmentDepth,
    }));
    program.use();
    const normalMatrix = mat3.normalFromMat4(new Float64Array(9), item.modelView) ?? mat3.create();
    program.set({
      ...packed.values,
      ...frameUniforms,
      uModelView: Float32Array.from(item.modelView),
      uNormalMatrix: Float32Array.from(normalMatrix),
      uDiffuse: material.diffuse.map(srgbToLinear),
      uSpecular: material.specular.map(srgbToLinear),
      uShininess: material.shininess,
      uEmissive: material.emissive.map(srgbToLinear),
      uAlpha: material.alpha,
    });
    if (texture && item.shape.geometry.uvs) program.setTexture('uDiffuseMap', this.textures.get(texture).handle);
    // A mirroring transform (negative determinant) flips the winding of front faces.
    const mirrored = mat4.determinant(item.worldMatrix) < 0;
    this.device.state.push({
      cull: { enabled: !material.doubleSided, face: 'back', frontFace: mirrored ? 'cw' : 'ccw' },
    });
    try {
      this.meshes.draw(item.shape.geometry);
    } finally {
      this.device.state.pop();
    }
    this.stats.drawCalls++;
    this.stats.triangles += item.shape.geometry.triangleCount;
  }
}
