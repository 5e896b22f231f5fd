import { mat3, mat4, vec3, vec4 } from 'gl-matrix';
import type { GLDevice } from '../gl/device.js';
import type { RenderTarget } from '../gl/framebuffer.js';
import type { Camera } from '../scene/camera.js';
import { srgbToLinear } from '../scene/color.js';
import type { Light } from '../scene/light.js';
import { Material } from '../scene/material.js';
import type { Scene } from '../scene/scene.js';
import type { Shape } from '../scene/shape.js';
import { Texture } from '../scene/texture.js';
import { ProgramCache } from '../shaders/program-cache.js';
import { composeStandardProgram } from '../shaders/standard-program.js';
import { Engine } from './engine.js';
import { inspect, type Inspection } from './inspection.js';
import { packLights, worldLight, type WorldLight } from './light-uniforms.js';
import { MeshBufferCache } from './mesh-buffers.js';
import { TextureCache } from './texture-cache.js';

/** The material used where none is active. */
const defaultMaterial = new Material({ name: 'default' });

/** One shape instance as the main pass draws it. */
export interface DrawItem {
  readonly shape: Shape;
  readonly worldMatrix: mat4;
  readonly material: Material;
  readonly texture: Texture | null;
  readonly lights: readonly WorldLight[];
  /** View-space depth of the bounds' centre, for back-to-front transparency. */
  readonly viewDepth: number;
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
 */
export class StandardRenderer {
  private readonly programs: ProgramCache;
  private readonly meshes: MeshBufferCache;
  private readonly textures: TextureCache;
  /** Figures of the last frame. */
  readonly stats: RenderStats = { drawCalls: 0, triangles: 0, programs: 0, passes: 0 };

  constructor(readonly device: GLDevice) {
    this.programs = new ProgramCache(device);
    this.meshes = new MeshBufferCache(device);
    this.textures = new TextureCache(device);
  }

  /** Renders `scene` as seen by `camera`. Does nothing while the context is lost. */
  render(scene: Scene, camera: Camera, options: RenderOptions = {}): void {
    const { device } = this;
    if (device.lost) return;
    const gl = device.gl;
    const target = options.target ?? null;
    const width = target ? target.width : device.width;
    const height = target ? target.height : device.height;
    const view = camera.viewMatrix();
    const viewProjection = mat4.multiply(mat4.create(), camera.projectionMatrix(width / height), view);
    const eye = mat4.invert(mat4.create(), view) ?? mat4.create();
    // Orthographic views have one view direction (the eye's +Z axis) instead of a position.
    const cameraUniform = camera.orthographic
      ? vec4.fromValues(eye[8]!, eye[9]!, eye[10]!, 0)
      : vec4.fromValues(eye[12]!, eye[13]!, eye[14]!, 1);

    const items = this.collect(scene, view, inspect(scene));

    gl.bindFramebuffer(gl.FRAMEBUFFER, target ? target.handle : null);
    device.state.push({ viewport: [0, 0, width, height], depth: { test: true, func: 'less', write: true } });
    try {
      const bg = scene.background;
      // The clear colour is written as is: sRGB for the display target, linear for float ones.
      const floatTarget = target !== null && target.colorTextures[0]?.format !== 'rgba8';
      const toTarget = (c: number) => (floatTarget ? srgbToLinear(c) : c);
      gl.clearColor(toTarget(bg[0]), toTarget(bg[1]), toTarget(bg[2]), bg[3]);
      gl.clearDepth(1);
      gl.clearStencil(0);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
      this.stats.drawCalls = 0;
      this.stats.triangles = 0;
      const output = floatTarget ? 'linear' : 'srgb';
      const opaque = items.filter((i) => i.material.alpha >= 1);
      const transparent = items.filter((i) => i.material.alpha < 1).sort((a, b) => a.viewDepth - b.viewDepth);
      for (const item of opaque) this.draw(item, viewProjection, cameraUniform, output);
      device.state.push({
        depth: { write: false },
        blend: { enabled: true, func: ['src-alpha', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha'] },
      });
      try {
        for (const item of transparent) this.draw(item, viewProjection, cameraUniform, output);
      } finally {
        device.state.pop();
      }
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
  }

  private collect(scene: Scene, view: mat4, inspection: Inspection): DrawItem[] {
    const items: DrawItem[] = [];
    const engine = new Engine();
    const centre = vec3.create();
    engine.traverse(scene, {
      shape: (shape, e) => {
        const material = (e.mono('material')?.attribute as Material | undefined) ?? defaultMaterial;
        const texture = (e.mono('texture')?.attribute as Texture | undefined) ?? null;
        const lights = e.poly('light').map((a) => {
          const light = a.attribute as Light;
          return worldLight(light, inspection.lightFrame(light, a.worldMatrix));
        });
        const worldMatrix = mat4.clone(e.worldMatrix);
        const { min, max } = shape.geometry.bounds;
        vec3.lerp(centre, min as vec3, max as vec3, 0.5);
        vec3.transformMat4(centre, centre, worldMatrix);
        vec3.transformMat4(centre, centre, view);
        items.push({ shape, worldMatrix, material, texture, lights, viewDepth: centre[2]! });
      },
    });
    return items;
  }

  private draw(item: DrawItem, viewProjection: mat4, cameraUniform: vec4, output: 'srgb' | 'linear'): void {
    const { material, texture } = item;
    const packed = packLights(item.lights);
    const program = this.programs.get(composeStandardProgram({
      directionalLights: packed.counts.directional,
      pointLights: packed.counts.point,
      spotLights: packed.counts.spot,
      diffuseMap: texture !== null && item.shape.geometry.uvs !== undefined,
      doubleSided: material.doubleSided,
      output,
    }));
    program.use();
    const normalMatrix = mat3.normalFromMat4(mat3.create(), item.worldMatrix) ?? mat3.create();
    program.set({
      ...packed.values,
      uModel: item.worldMatrix,
      uNormalMatrix: normalMatrix,
      uViewProjection: viewProjection,
      uCamera: cameraUniform,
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
