/**
 * Image-based edge enhancement (Saito and Takahashi 1990; §3.1, Abb. 5e): a geometry
 * pass renders the view normal and depth of every opaque shape into an rgba16f
 * texture — all of them, so that other shapes hide the lines of what they occlude —
 * marking the pixels of each EdgeEnhancement attribute's shapes; then one full-screen
 * pass per attribute draws its line colour where neighbouring pixels are
 * discontinuous in depth or normal and one of them belongs to its shapes. The lines
 * are part of the opaque image, so they come before transparency, which blends over
 * them. They are drawn in the camera's view only (reflections show the fill alone).
 */
import { mat3, mat4 } from 'gl-matrix';
import type { RenderTarget } from '../gl/framebuffer.js';
import { srgbColorToLinear } from '../scene/color.js';
import type { Material } from '../scene/material.js';
import { EdgeEnhancement } from '../scene/npr-shading.js';
import type { Shape } from '../scene/shape.js';
import {
  composeEdgeGeometryProgram, composeEdgeLinesProgram, edgeGeometryProgramKey, edgeLinesProgramKey, type EdgeGeometryFeatures,
} from '../shaders/edge-enhancement-program.js';
import type { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import { color, texture } from './pass-declaration.js';
import { PassPlanningError } from './pass-planner.js';
import { Technique, type ActivePass, type TechniqueFrame } from './technique.js';

const GEOMETRY = 'edge-enhancement:geometry';
const LINES = 'edge-enhancement:lines';
const geometryTexture = texture(GEOMETRY);

/** Draws the lines of the frame's EdgeEnhancement attributes. */
export class EdgeEnhancementTechnique extends Technique {
  /** 1-based index of each attribute, as the geometry texture stores it. */
  private readonly index = new Map<EdgeEnhancement, number>();
  private target: RenderTarget | null = null;
  private restore: WebGLFramebuffer | null = null;

  /** `attributes` in the order the inspection met them; `shapes` counts their shape instances. */
  constructor(private readonly services: FrameServices, private readonly attributes: readonly EdgeEnhancement[], private readonly shapes: number) {
    super();
    attributes.forEach((a, i) => this.index.set(a, i + 1));
  }

  /** @inheritdoc */
  get label(): string {
    return 'EdgeEnhancementTechnique for EdgeEnhancement';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const { view, resources } = this.services;
    if (!resources.device.capabilities.floatRenderTargets) {
      throw new PassPlanningError(`${this.attributes[0]!.label()} needs float render targets (EXT_color_buffer_float) for its normal and depth buffer, which this context lacks`);
    }
    const shapes = `${this.shapes} shape instance${this.shapes === 1 ? '' : 's'} under EdgeEnhancement`;
    frame.requestPass({
      name: GEOMETRY, type: 'non-shading', writes: [geometryTexture],
      reason: `view normals and depth of every opaque shape (occluders too) into a ${view.width}×${view.height} rgba16f texture, marking the ${shapes}`,
    });
    this.attributes.forEach((a, i) => frame.requestPass({
      name: `${LINES}#${i + 1}`, type: 'non-shading', reads: [geometryTexture], writes: [color('over')],
      reason: `lines of ${a.label()} (${a.width} px) where depth leaves the tangent plane by > ${a.depthThreshold * 100}% of the depth or normals turn by > ${a.normalThreshold}°`,
    }));
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    if (pass.name === GEOMETRY) return this.prepareGeometry();
    if (pass.name.startsWith(`${LINES}#`)) this.drawLines(pass, this.attributes[Number(pass.name.slice(LINES.length + 1)) - 1]!);
    return false;
  }

  /** The geometry pass draws every opaque shape; transparent ones hide nothing. */
  override prepareEval(pass: ActivePass, _shape: Shape, engine: Engine): boolean {
    if (pass.name !== GEOMETRY) return true;
    const material = engine.mono('material')?.attribute as Material | undefined;
    return !material || material.alpha >= 1;
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name !== GEOMETRY) return false;
    const { resources, view } = this.services;
    const item = this.services.items.collect(shape, engine);
    const shading = engine.mono('surface-shader')?.attribute;
    const features: EdgeGeometryFeatures = { normals: shape.geometry.normals !== undefined, doubleSided: item.material.doubleSided, fragmentDepth: view.fragmentDepth };
    const program = resources.programs.get(edgeGeometryProgramKey(features), () => composeEdgeGeometryProgram(features));
    program.use();
    program.set({
      uProjection: view.projection,
      uFragmentDepth: view.fragmentDepthCoefficients,
      uModelView: Float32Array.from(item.modelView),
      uNormalMatrix: Float32Array.from(mat3.normalFromMat4(new Float64Array(9), item.modelView) ?? mat3.create()),
      uEdgeIndex: shading instanceof EdgeEnhancement ? this.index.get(shading) ?? 0 : 0,
    });
    // Culled as the StandardShader culls, so the texture shows what the main pass shows.
    const mirrored = mat4.determinant(item.modelView) < 0;
    resources.device.state.push({ cull: { enabled: !item.material.doubleSided, face: 'back', frontFace: mirrored ? 'cw' : 'ccw' } });
    try {
      resources.meshes.draw(shape.geometry);
    } finally {
      resources.device.state.pop();
    }
    resources.countDraw(shape.geometry.triangleCount);
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    if (pass.name !== GEOMETRY || !this.target) return;
    const { device } = this.services.resources;
    device.state.pop();
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.restore);
  }

  /** @inheritdoc */
  override stop(): void {
    if (this.target) this.services.targets.release(this.target);
    this.target = null;
  }

  private prepareGeometry(): boolean {
    const { view, resources, targets } = this.services;
    const { device } = resources;
    const { gl } = device;
    this.target = targets.acquire(view.width, view.height, view.convention.depthFormat, 'rgba16f');
    this.restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.target.handle);
    device.state.push({
      stencil: { test: false }, scissor: { enabled: false }, blend: { enabled: false }, colorMask: [true, true, true, true],
      depth: { test: true, write: true },
    });
    gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
    gl.clearDepth(view.convention.clearDepth);
    gl.clear(gl.DEPTH_BUFFER_BIT);
    return true;
  }

  private drawLines(pass: ActivePass, attribute: EdgeEnhancement): void {
    const { view, resources } = this.services;
    const { device } = resources;
    const program = resources.programs.get(edgeLinesProgramKey, composeEdgeLinesProgram);
    const p = view.projection;
    const orthographic = view.camera.orthographic;
    device.state.push({ depth: { test: false, write: false }, stencil: { test: false }, blend: { enabled: false }, cull: { enabled: false }, colorMask: [true, true, true, true] });
    try {
      program.use();
      program.set({
        uEdgeIndex: this.index.get(attribute)!,
        uColor: view.output === 'linear' ? srgbColorToLinear(attribute.color) : [...attribute.color],
        uWidth: attribute.width,
        uDepthThreshold: attribute.depthThreshold,
        uCosNormalThreshold: Math.cos((attribute.normalThreshold * Math.PI) / 180),
        uOrthographic: orthographic,
        uProjectionScale: [p[0]!, p[5]!],
        uProjectionOffset: orthographic ? [p[12]!, p[13]!] : [p[8]!, p[9]!],
      });
      program.setTexture('uGeometry', this.target!.colorTextures[0]!.handle);
      device.gl.bindVertexArray(null);
      device.gl.drawArrays(device.gl.TRIANGLES, 0, 3);
    } finally {
      device.state.pop();
    }
    resources.countDraw(1);
    pass.noteDrawn(0);
  }
}
