/**
 * Image-based edge enhancement (Saito and Takahashi 1990): a geometry
 * pass renders the view normal and depth of every opaque shape into an rgba16f
 * texture — all of them, so that other shapes hide the lines of what they occlude —
 * marking each pixel with the edge style of its EdgeEnhancement (attributes with equal
 * settings share a style). A full-screen pass marks where a pixel and its right or
 * upper neighbour are discontinuous in depth or normal next to an enhanced shape;
 * another widens the marks into lines of their style's colour and width: three passes
 * whatever the number of attributes. The lines are part of the opaque image, so they
 * come before transparency, which blends over them; they are drawn in the camera's
 * view only (reflections show the fill alone).
 */
import { mat3, mat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import { srgbColorToLinear } from '../../scene/color.js';
import type { Material } from '../../scene/material.js';
import { EdgeEnhancement } from '../../scene/npr-shading.js';
import type { Shape } from '../../scene/shape.js';
import {
  composeEdgeDetectProgram,
  composeEdgeGeometryProgram,
  composeEdgeLinesProgram,
  edgeDetectProgramKey,
  edgeGeometryProgramKey,
  edgeLinesProgramKey,
  type EdgeGeometryFeatures,
} from '../../shaders/edge-enhancement-program.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { color, texture } from '../core/pass-declaration.js';
import { PassPlanningError } from '../core/pass-planner.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import { deformFeaturesOf } from '../resources/deformation-cache.js';
import { VertexStreams } from '../resources/mesh-buffers.js';

const GEOMETRY = 'edge-enhancement:geometry';
const DETECT = 'edge-enhancement:detect';
const LINES = 'edge-enhancement:lines';
const geometryTexture = texture(GEOMETRY);
const edgesTexture = texture('edge-enhancement:edges');

/** Most distinct edge styles in a frame: each takes a slot in the programs' uniform arrays. */
export const MAX_EDGE_STYLES = 64;

/** The settings that make an edge style. */
function styleKey(a: EdgeEnhancement): string {
  return [...a.color, a.width, a.depthThreshold, a.normalThreshold].join(',');
}

/** Draws the lines of the frame's EdgeEnhancement attributes. */
export class EdgeEnhancementTechnique extends Technique {
  /** The 1-based style of each attribute, as the textures store it. */
  private readonly style = new Map<EdgeEnhancement, number>();
  /** One attribute of each style, in style order. */
  private readonly styles: EdgeEnhancement[] = [];
  private geometry: RenderTarget | null = null;
  private edges: RenderTarget | null = null;
  private restore: WebGLFramebuffer | null = null;

  /**
   * `attributes` in the order the inspection met them; `shapes` counts their shape
   * instances. Throws `PassPlanningError` beyond MAX_EDGE_STYLES distinct settings.
   */
  constructor(
    private readonly services: FrameServices,
    attributes: readonly EdgeEnhancement[],
    private readonly shapes: number,
  ) {
    super();
    const byKey = new Map<string, number>();
    for (const a of attributes) {
      const key = styleKey(a);
      let style = byKey.get(key);
      if (style === undefined) {
        if (this.styles.length === MAX_EDGE_STYLES) {
          throw new PassPlanningError(
            `${a.label()}: a frame takes at most ${MAX_EDGE_STYLES} EdgeEnhancement attributes with distinct settings; share one attribute between shapes drawn alike`,
          );
        }
        this.styles.push(a);
        byKey.set(key, (style = this.styles.length));
      }
      this.style.set(a, style);
    }
  }

  /** @inheritdoc */
  get label(): string {
    return 'EdgeEnhancementTechnique for EdgeEnhancement';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const { view, resources } = this.services;
    if (!resources.device.capabilities.floatRenderTargets) {
      throw new PassPlanningError(
        `${this.styles[0]!.label()} needs float render targets (EXT_color_buffer_float) for its normal and depth buffer, which this context lacks`,
      );
    }
    const shapes = `${this.shapes} shape instance${this.shapes === 1 ? '' : 's'} under EdgeEnhancement`;
    frame.requestPass({
      name: GEOMETRY,
      type: 'non-shading',
      writes: [geometryTexture],
      reason: `view normals and depth of every opaque shape (occluders too) into a ${view.width}×${view.height} rgba16f texture, marking the ${shapes}`,
    });
    const thresholds = this.styles.map((a) => `${a.depthThreshold * 100}% / ${a.normalThreshold}°`).join(', ');
    frame.requestPass({
      name: DETECT,
      type: 'non-shading',
      reads: [geometryTexture],
      writes: [edgesTexture],
      reason: `marks depth jumps off the tangent plane and creases next to enhanced shapes (depth / angle thresholds: ${thresholds}) in an rgba8 texture`,
    });
    frame.requestPass({
      name: LINES,
      type: 'non-shading',
      reads: [edgesTexture],
      writes: [color('over')],
      reason: `widens the marks into lines (${this.styles.map((a) => `${a.width} px`).join(', ')}) of ${this.styles.length} edge style${this.styles.length === 1 ? '' : 's'}`,
    });
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    if (pass.name === GEOMETRY) return this.prepareGeometry();
    if (pass.name === DETECT) this.detect();
    if (pass.name === LINES) this.drawLines();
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
    const deform = deformFeaturesOf(shape);
    const features: EdgeGeometryFeatures = {
      normals: shape.geometry.normals !== undefined,
      doubleSided: item.material.doubleSided,
      fragmentDepth: view.fragmentDepth,
      ...(deform ? { deform } : {}),
    };
    const program = resources.programs.get(edgeGeometryProgramKey(features), () =>
      composeEdgeGeometryProgram(features),
    );
    program.use();
    const skin = resources.deformations.bind(program, shape, deform);
    program.set({
      uProjection: view.projection,
      uFragmentDepth: view.fragmentDepthCoefficients,
      uModelView: Float32Array.from(item.modelView),
      uNormalMatrix: Float32Array.from(mat3.normalFromMat4(new Float64Array(9), item.modelView) ?? mat3.create()),
      uEdgeStyle: shading instanceof EdgeEnhancement ? (this.style.get(shading) ?? 0) : 0,
    });
    // Culled as the StandardShader culls, so the texture shows what the main pass shows.
    const mirrored = mat4.determinant(item.modelView) < 0;
    resources.device.state.push({
      cull: { enabled: !item.material.doubleSided, face: 'back', frontFace: mirrored ? 'cw' : 'ccw' },
    });
    try {
      resources.meshes.draw(shape.geometry, VertexStreams.all | skin);
    } finally {
      resources.device.state.pop();
    }
    resources.countDraw(shape.geometry.triangleCount);
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    if (pass.name !== GEOMETRY || !this.geometry) return;
    const { device } = this.services.resources;
    device.state.pop();
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.restore);
  }

  /** @inheritdoc */
  override stop(): void {
    for (const target of [this.geometry, this.edges]) if (target) this.services.targets.release(target);
    this.geometry = this.edges = null;
  }

  private prepareGeometry(): boolean {
    const { view, resources, targets } = this.services;
    const { device } = resources;
    const { gl } = device;
    this.geometry = targets.acquire(view.width, view.height, view.convention.depthFormat, { color: ['rgba16f'] });
    this.restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.geometry.handle);
    device.state.push({
      stencil: { test: false },
      scissor: { enabled: false },
      blend: { enabled: false },
      colorMask: [true, true, true, true],
      depth: { test: true, write: true, func: view.convention.depthFunc },
    });
    gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
    gl.clearDepth(view.convention.clearDepth);
    gl.clear(gl.DEPTH_BUFFER_BIT);
    return true;
  }

  /** Marks the discontinuities into the edges texture. */
  private detect(): void {
    const { view, resources, targets } = this.services;
    const { gl } = resources.device;
    const p = view.projection;
    const orthographic = view.camera.orthographic;
    this.edges = targets.acquire(view.width, view.height, null, { color: ['rgba8'] });
    const restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.edges.handle);
    const program = resources.programs.get(edgeDetectProgramKey(this.styles.length), () =>
      composeEdgeDetectProgram(this.styles.length),
    );
    try {
      this.fullScreen(() => {
        program.use();
        program.set({
          uDepthThreshold: this.styles.map((a) => a.depthThreshold),
          uCosNormalThreshold: this.styles.map((a) => Math.cos((a.normalThreshold * Math.PI) / 180)),
          uOrthographic: orthographic,
          uProjectionScale: [p[0]!, p[5]!],
          uProjectionOffset: orthographic ? [p[12]!, p[13]!] : [p[8]!, p[9]!],
        });
        program.setTexture('uGeometry', this.geometry!.colorTextures[0]!.handle);
      });
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, restore);
    }
  }

  /** Draws the widened marks in their styles' colours over the frame. */
  private drawLines(): void {
    const { view, resources } = this.services;
    const maxWidth = Math.max(...this.styles.map((a) => a.width));
    const program = resources.programs.get(edgeLinesProgramKey(this.styles.length, maxWidth), () =>
      composeEdgeLinesProgram(this.styles.length, maxWidth),
    );
    this.fullScreen(() => {
      program.use();
      program.set({
        uColor: this.styles.flatMap((a) => (view.output === 'linear' ? srgbColorToLinear(a.color) : [...a.color])),
        uWidth: this.styles.map((a) => a.width),
      });
      program.setTexture('uEdges', this.edges!.colorTextures[0]!.handle);
    });
  }

  /** One full-screen triangle with the program `bind` sets up, writing colour unblended. */
  private fullScreen(bind: () => void): void {
    const { resources } = this.services;
    const { device } = resources;
    device.state.push({
      depth: { test: false, write: false },
      stencil: { test: false },
      blend: { enabled: false },
      cull: { enabled: false },
      colorMask: [true, true, true, true],
      scissor: { enabled: false },
    });
    try {
      bind();
      device.gl.bindVertexArray(null);
      device.gl.drawArrays(device.gl.TRIANGLES, 0, 3);
    } finally {
      device.state.pop();
    }
    resources.countDraw(1);
  }
}
