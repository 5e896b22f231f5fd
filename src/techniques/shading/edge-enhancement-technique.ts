/**
 * Image-based edge enhancement (Saito and Takahashi 1990): a geometry
 * pass renders the view normal and depth of every opaque shape into an rgba16f
 * texture — all of them, so that other shapes hide the lines of what they occlude —
 * marking each pixel with the edge style of its EdgeEnhancement (attributes with equal
 * settings share a style). A full-screen pass marks where a pixel and its right or
 * upper neighbour are discontinuous in depth or normal next to an enhanced shape;
 * another widens the marks into lines of their style's colour and width: three passes
 * whatever the number of attributes. The lines are part of the opaque image, so they
 * come before transparency, which blends over them. In a reflection (a stencil or
 * texture mirror's pass, a cube face) the technique joins the pass, keeps the opaque
 * shapes it draws, and runs the same three steps in the reflected view when it ends, so
 * the reflection shows the lines its camera would draw.
 *
 * A transparent CSG solid is peeled layer by layer, and its lines are those of every
 * layer (edge enhancement of depth-peeled layers): the technique draws onto each
 * layer before it is composited — the layer's CSG surfaces into a normal-and-depth image
 * of their own (depth EQUAL on the layer's depth), the same detection and widening, the
 * lines into the layer — so an edge seen through the front of the solid is drawn behind
 * it, dimmed by what lies in front. Reflected views that peel the solid (stencil and
 * texture mirrors, cube faces) call the same overlay on each of their layers, with the
 * reflected view's matrices.
 */
import { mat3, mat4, type ReadonlyMat4 } from 'gl-matrix';
import type { RenderTarget } from '../../gl/framebuffer.js';
import { projectBox } from '../../gl/scissor-box.js';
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
import type { PassView } from '../core/pass-view.js';
import { color, texture } from '../core/pass-declaration.js';
import { PassPlanningError } from '../core/pass-planner.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';
import { deformFeaturesOf } from '../resources/deformation-cache.js';
import type { CasterSolids } from '../shadows/caster-solids.js';
import { drawMeshBuffers, VertexStreams } from '../resources/mesh-buffers.js';
import type { PeeledLayerOverlay, PeeledShape } from '../transparency/depth-peeling-technique.js';
import type { Attribute } from '../../scene/attribute.js';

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

/** An opaque shape a reflection pass drew: the geometry step of that view draws it again. */
interface ReflectedShape {
  readonly shape: Shape;
  readonly worldMatrix: ReadonlyMat4;
  readonly style: number;
  readonly doubleSided: boolean;
}

/** Draws the lines of the frame's EdgeEnhancement attributes. */
export class EdgeEnhancementTechnique extends Technique implements PeeledLayerOverlay {
  /** The 1-based style of each attribute, as the textures store it. */
  private readonly style = new Map<EdgeEnhancement, number>();
  /** One attribute of each style, in style order. */
  private readonly styles: EdgeEnhancement[] = [];
  private geometry: RenderTarget | null = null;
  private edges: RenderTarget | null = null;
  private restore: WebGLFramebuffer | null = null;
  /** The opaque shapes of each reflection pass joined, drawn into its view's geometry texture when it ends. */
  private readonly reflected = new Map<string, ReflectedShape[]>();
  /** CSG solids met per pass, drawn as solids when its geometry step ends (their shapes are primitives). */
  private readonly solids = new Map<string, { solids: CasterSolids; style: Map<Shape, number> }>();
  /** Enhanced shape instances of transparent CSG solids the last frame drew lines on, layer by layer. */
  private layeredShapes = 0;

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
    this.layeredShapes = 0;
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
    // Reflections (stencil and texture mirrors, cube faces) draw their own lines at the end of their pass.
    for (const name of this.services.reflectionPasses) {
      frame.joinPass(name);
      this.reflected.set(name, []);
    }
  }

  /** The most enhanced transparent CSG shape instances any peeled layer of the last frame held (their lines are drawn per layer). */
  get layeredShapeCount(): number {
    return this.layeredShapes;
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const { view } = this.services;
    if (pass.name === GEOMETRY) {
      this.geometry = this.bindGeometryTarget(view);
      return true;
    }
    if (pass.name === DETECT) this.edges = this.detect(view, this.geometry!);
    if (pass.name === LINES) this.drawLines(view, this.edges!, false);
    return false;
  }

  /**
   * The geometry pass draws every opaque surface; transparent ones hide nothing, and
   * lines and points have no normal to find edges in (their pixels would turn into
   * strokes). In a reflection pass joined, whose owner has kept only what its mirror
   * shows, the opaque surfaces are kept for its geometry step.
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const reflected = this.reflected.get(pass.name);
    if (pass.name !== GEOMETRY && !reflected) return true;
    const material = engine.mono('material')?.attribute as Material | undefined;
    const opaque = shape.geometry.isSurface && (!material || material.alpha >= 1);
    // A CSG shape is a primitive: its solid is evaluated at the end of the geometry step, and the CSG filter drops the shape.
    if (opaque && this.addSolid(pass.name, shape, engine)) return true;
    if (!reflected) return opaque;
    if (opaque)
      reflected.push({
        shape,
        worldMatrix: Float64Array.from(engine.worldMatrix) as unknown as ReadonlyMat4,
        style: this.styleOf(engine),
        doubleSided: material?.doubleSided ?? false,
      });
    return true;
  }

  /** @inheritdoc */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name !== GEOMETRY) return false;
    const item = this.services.items.collect(shape, engine);
    this.drawGeometry(this.services.view, shape, item.modelView, this.styleOf(engine), item.material.doubleSided);
    return true;
  }

  /** Collects `shape` for pass `name` when it is part of a CSG solid, and says whether it was. */
  private addSolid(name: string, shape: Shape, engine: Engine): boolean {
    const { resources } = this.services;
    // Without the CSG module no shape is part of a solid.
    if (!resources.drawsCasterSolids) return false;
    let entry = this.solids.get(name);
    if (!entry) this.solids.set(name, (entry = { solids: resources.makeCasterSolids(), style: new Map() }));
    if (!entry.solids.add(shape, engine)) return false;
    entry.style.set(shape, this.styleOf(engine));
    return true;
  }

  /**
   * The CSG solids of pass `name` into the bound geometry target: each product's depth
   * by renderCSG, then its primitives' normals with depth EQUAL, two-sided (a subtracted
   * primitive shows its back faces, whose normals the program turns towards the eye).
   */
  private drawSolids(name: string, view: PassView): void {
    const entry = this.solids.get(name);
    if (!entry || entry.solids.empty) return;
    const clipFromWorld = mat4.multiply(
      new Float64Array(16) as unknown as mat4,
      Float64Array.from(view.projection) as unknown as mat4,
      view.view as mat4,
    );
    const clip = (worldMatrix: ReadonlyMat4) =>
      Float32Array.from(mat4.multiply(new Float64Array(16) as unknown as mat4, clipFromWorld, worldMatrix));
    entry.solids.draw(clip, (worldMatrix, shapes) => {
      const modelView = mat4.multiply(new Float64Array(16), view.view, worldMatrix);
      for (const shape of shapes)
        this.drawGeometry(view, shape, modelView, entry.style.get(shape) ?? 0, true, clip(worldMatrix));
    });
    entry.style.clear();
  }

  /** The 1-based edge style of the shading the engine is under, 0 for none. */
  private styleOf(engine: Engine): number {
    const shading = engine.mono('surface-shader')?.attribute;
    return shading instanceof EdgeEnhancement ? (this.style.get(shading) ?? 0) : 0;
  }

  /** The 1-based edge style of a shading stack (outermost first), 0 for none. */
  private styleOfShading(shading: readonly Attribute[]): number {
    const innermost = shading[shading.length - 1];
    return innermost instanceof EdgeEnhancement ? (this.style.get(innermost) ?? 0) : 0;
  }

  /** Draws one shape's view normals, depth and edge style into the bound geometry target. */
  private drawGeometry(
    view: PassView,
    shape: Shape,
    modelView: ReadonlyMat4,
    style: number,
    doubleSided: boolean,
    clipFromObject?: Float32Array,
  ): void {
    const { resources } = this.services;
    // Posed once this frame for all its draws, a deforming shape is drawn by the plain program.
    const posed = resources.posedVertices.buffersOf(shape, resources.meshes);
    const deform = posed ? undefined : deformFeaturesOf(shape);
    const features: EdgeGeometryFeatures = {
      normals: shape.geometry.normals !== undefined,
      doubleSided,
      fragmentDepth: view.fragmentDepth,
      ...(deform ? { deform } : {}),
      ...(clipFromObject ? { clipFromObject: true } : {}),
    };
    const program = resources.programs.get(edgeGeometryProgramKey(features), () =>
      composeEdgeGeometryProgram(features),
    );
    program.use();
    const skin = resources.deformations.bind(program, shape, deform);
    program.set({
      uProjection: view.projection,
      uFragmentDepth: view.fragmentDepthCoefficients,
      uModelView: Float32Array.from(modelView),
      uNormalMatrix: Float32Array.from(mat3.normalFromMat4(new Float64Array(9), modelView as mat4) ?? mat3.create()),
      uEdgeStyle: style,
      ...(clipFromObject ? { uClipFromObject: clipFromObject } : {}),
    });
    // Culled as the StandardShader culls, so the texture shows what the main pass shows.
    const mirrored = mat4.determinant(modelView) < 0;
    resources.device.state.push({
      cull: { enabled: !doubleSided, face: 'back', frontFace: mirrored ? 'cw' : 'ccw' },
    });
    try {
      if (posed) drawMeshBuffers(resources.device, posed);
      else resources.meshes.draw(shape.geometry, VertexStreams.all | skin);
    } finally {
      resources.device.state.pop();
    }
    resources.countDraw(shape.geometry.triangleCount);
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    const reflected = this.reflected.get(pass.name);
    if (reflected && pass.declaration.view) this.drawReflected(pass.name, reflected, pass.declaration.view);
    if (pass.name !== GEOMETRY || !this.geometry) return;
    try {
      this.drawSolids(GEOMETRY, this.services.view);
    } finally {
      this.unbindGeometryTarget();
    }
  }

  /**
   * The three steps on peeled layer `layer`: its transparent CSG surfaces (each primitive
   * with depth EQUAL on the layer's depth, as the layer was shaded) into a geometry image,
   * marked and widened into lines drawn into the layer, which then composites with them.
   * In a reflected view the layer is an offscreen target of that view: the stencil region
   * applies when the layers are composited over the reflection.
   */
  drawOnLayer(_k: number, layer: RenderTarget, view: PassView, shapes: readonly PeeledShape[]): void {
    const enhanced = shapes.filter(({ item }) => this.styleOfShading(item.shading) > 0).length;
    // The most of any layer of any view this frame, off-screen solids included.
    this.layeredShapes = Math.max(this.layeredShapes, enhanced);
    if (!layer.depthFormat || !layer.depthTexture || enhanced === 0) return;
    const marks = screenRect(shapes, view, 1);
    if (marks[2] === 0 || marks[3] === 0) return;
    const lines = screenRect(shapes, view, 1 + Math.max(...this.styles.map((a) => a.width)));
    const { resources, targets } = this.services;
    const { device } = resources;
    const { gl } = device;
    const geometry = targets.acquire(layer.width, layer.height, null, { color: ['rgba16f'] });
    // The geometry image is drawn against the layer's own depth attachment (a copy by blit from a sampled depth texture comes out empty on ANGLE).
    const framebuffer = gl.createFramebuffer();
    try {
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.framebufferTexture2D(
        gl.FRAMEBUFFER,
        gl.COLOR_ATTACHMENT0,
        gl.TEXTURE_2D,
        geometry.colorTextures[0]!.handle,
        0,
      );
      const attachment = layer.depthFormat.endsWith('stencil8') ? gl.DEPTH_STENCIL_ATTACHMENT : gl.DEPTH_ATTACHMENT;
      gl.framebufferTexture2D(gl.FRAMEBUFFER, attachment, gl.TEXTURE_2D, layer.depthTexture.handle, 0);
      device.state.push({
        stencil: { test: false },
        scissor: { enabled: false },
        blend: { enabled: false },
        colorMask: [true, true, true, true],
        depth: { test: true, write: false, func: 'equal' },
      });
      try {
        gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
        // With the clip matrix the layer's depth was laid down with, so depth EQUAL finds it.
        for (const { item, clipFromObject } of shapes)
          this.drawGeometry(view, item.shape, item.modelView, this.styleOfShading(item.shading), true, clipFromObject);
      } finally {
        device.state.pop();
      }
      // Only around the solid: a layer has no surfaces elsewhere, and full-screen steps per layer add up.
      const edges = this.detect(view, geometry, marks);
      try {
        gl.bindFramebuffer(gl.FRAMEBUFFER, layer.handle);
        this.drawLines(view, edges, false, lines);
      } finally {
        targets.release(edges);
      }
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, layer.handle);
      gl.deleteFramebuffer(framebuffer);
      targets.release(geometry);
    }
  }

  /**
   * The three steps in a reflection's view, at the end of its pass: its target is still
   * bound and its stencil test (a stencil mirror's region) still holds for the lines.
   */
  private drawReflected(name: string, list: ReflectedShape[], view: PassView): void {
    if (list.length === 0 && (this.solids.get(name)?.solids.empty ?? true)) return;
    const { targets } = this.services;
    const geometry = this.bindGeometryTarget(view);
    try {
      this.drawSolids(name, view);
      for (const r of list)
        this.drawGeometry(
          view,
          r.shape,
          mat4.multiply(new Float64Array(16), view.view, r.worldMatrix),
          r.style,
          r.doubleSided,
        );
    } finally {
      this.unbindGeometryTarget();
    }
    list.length = 0;
    const edges = this.detect(view, geometry);
    targets.release(geometry);
    try {
      this.drawLines(view, edges, true);
    } finally {
      targets.release(edges);
    }
  }

  private unbindGeometryTarget(): void {
    const { device } = this.services.resources;
    device.state.pop();
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.restore);
  }

  /** @inheritdoc */
  override stop(): void {
    for (const target of [this.geometry, this.edges]) if (target) this.services.targets.release(target);
    this.geometry = this.edges = null;
  }

  /** Acquires and binds a geometry target for `view`, cleared, with the state its draws need. */
  private bindGeometryTarget(view: PassView): RenderTarget {
    const { resources, targets } = this.services;
    const { device } = resources;
    const { gl } = device;
    const geometry = targets.acquire(view.width, view.height, view.convention.depthFormat, { color: ['rgba16f'] });
    this.restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, geometry.handle);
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
    return geometry;
  }

  /** Marks the discontinuities of `geometry` into an edges texture, which it returns; within `rect` only (the rest cleared) when given. */
  private detect(view: PassView, geometry: RenderTarget, rect?: ScissorRect): RenderTarget {
    const { resources, targets } = this.services;
    const { gl } = resources.device;
    const p = view.projection;
    const orthographic = view.camera.orthographic;
    const edges = targets.acquire(view.width, view.height, null, { color: ['rgba8'] });
    const restore = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, edges.handle);
    if (rect) {
      resources.device.state.push({ scissor: { enabled: false }, colorMask: [true, true, true, true] });
      gl.clearBufferfv(gl.COLOR, 0, new Float32Array(4));
      resources.device.state.pop();
    }
    const program = resources.programs.get(edgeDetectProgramKey(this.styles.length), () =>
      composeEdgeDetectProgram(this.styles.length),
    );
    try {
      this.fullScreen(
        () => {
          program.use();
          program.set({
            uDepthThreshold: this.styles.map((a) => a.depthThreshold),
            uCosNormalThreshold: this.styles.map((a) => Math.cos((a.normalThreshold * Math.PI) / 180)),
            uOrthographic: orthographic,
            uProjectionScale: [p[0]!, p[5]!],
            uProjectionOffset: orthographic ? [p[12]!, p[13]!] : [p[8]!, p[9]!],
            uStepX: stepX(view),
          });
          program.setTexture('uGeometry', geometry.colorTextures[0]!.handle);
        },
        false,
        rect,
      );
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, restore);
    }
    return edges;
  }

  /**
   * Draws the widened marks of `edges` in their styles' colours over the bound target;
   * `inPass` keeps the pass's stencil test and scissor (a stencil mirror's region);
   * otherwise `rect`, when given, limits them.
   */
  private drawLines(view: PassView, edges: RenderTarget, inPass: boolean, rect?: ScissorRect): void {
    const { resources } = this.services;
    const maxWidth = Math.max(...this.styles.map((a) => a.width));
    const program = resources.programs.get(edgeLinesProgramKey(this.styles.length, maxWidth), () =>
      composeEdgeLinesProgram(this.styles.length, maxWidth),
    );
    this.fullScreen(
      () => {
        program.use();
        program.set({
          uColor: this.styles.flatMap((a) => (view.output === 'linear' ? srgbColorToLinear(a.color) : [...a.color])),
          uWidth: this.styles.map((a) => a.width),
          uStepX: stepX(view),
        });
        program.setTexture('uEdges', edges.colorTextures[0]!.handle);
      },
      inPass,
      rect,
    );
  }

  /** One full-screen triangle with the program `bind` sets up, writing colour unblended (within `rect`, when given and not `inPass`). */
  private fullScreen(bind: () => void, inPass: boolean, rect?: ScissorRect): void {
    const { resources } = this.services;
    const { device } = resources;
    device.state.push({
      depth: { test: false, write: false },
      blend: { enabled: false },
      cull: { enabled: false },
      colorMask: [true, true, true, true],
      ...(inPass
        ? {}
        : { stencil: { test: false }, scissor: rect ? { enabled: true, box: rect } : { enabled: false } }),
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

/** Pixels `[x, y, width, height]`. */
type ScissorRect = [number, number, number, number];

/** The pixels of `view` the bounds of `shapes` may cover, `margin` px wider on each side (the whole view if one reaches behind the eye). */
function screenRect(shapes: readonly PeeledShape[], view: PassView, margin: number): ScissorRect {
  let x0 = view.width,
    y0 = view.height,
    x1 = 0,
    y1 = 0;
  for (const { item, clipFromObject } of shapes) {
    const { min, max } = item.shape.geometry.bounds;
    const [x, y, w, h] = projectBox(min, max, clipFromObject, view.width, view.height).rect;
    if (w === 0 || h === 0) continue;
    x0 = Math.min(x0, x);
    y0 = Math.min(y0, y);
    x1 = Math.max(x1, x + w);
    y1 = Math.max(y1, y + h);
  }
  if (x1 <= x0 || y1 <= y0) return [0, 0, 0, 0];
  x0 = Math.max(0, x0 - margin);
  y0 = Math.max(0, y0 - margin);
  x1 = Math.min(view.width, x1 + margin);
  y1 = Math.min(view.height, y1 + margin);
  return [x0, y0, x1 - x0, y1 - y0];
}

/** 1, or -1 where the view has a reflection in it: its image is the reflected camera's, flipped left to right. */
function stepX(view: PassView): number {
  return mat4.determinant(view.view) < 0 ? -1 : 1;
}
