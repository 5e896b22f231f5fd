/**
 * Texture edges (stroke textures after seed [19]): one pass draws the
 * edges of every shape under `TextureEdges` as stroke quads of constant screen width.
 * Per edge the vertex program decides, from both face normals, whether it is a crease
 * (dihedral angle above the threshold), an open border, or a silhouette this frame;
 * other edges collapse. The quads are depth-tested against the finished frame, pulled
 * towards the eye by a bias of a few pixels so they win against their own faces, so
 * hidden edges are not drawn. Unlit and unshadowed, like every highlight.
 *
 * In a stencil mirror the technique joins the mirror's reflection pass (a
 * highlighting technique takes part in the reflection technique's pass): it notes the
 * shapes drawn there and, at the end of the pass, while the reflection's depth is in
 * the buffer and the mirror's stencil test holds, strokes their reflected edges. The
 * mirror's surface, drawn over the reflection afterwards, dims them with the rest of
 * the reflection.
 *
 * A CSG solid's shapes are its primitives: their edges are stroked at the end of the
 * pass, from the solid's own image, with the curves where primitives cut each other
 * (solid-edges.ts). In a reflection the solid is drawn when the reflection pass ends
 * (CSG in reflections), so a companion technique that ends the pass after it strokes
 * the reflected solids.
 */
import { mat3, mat4, type ReadonlyMat4 } from 'gl-matrix';
import { srgbColorToLinear } from '../../scene/color.js';
import type { Mirrored } from '../../scene/mirror.js';
import type { Shape } from '../../scene/shape.js';
import { Texture } from '../../scene/texture.js';
import type { TextureEdges } from '../../scene/texture-edges.js';
import { composeTextureEdgesProgram, textureEdgesProgramKey } from '../../shaders/texture-edges-program.js';
import type { EdgeGeometryCache } from './edge-geometry.js';
import { SOLID_SURFACE_TOLERANCE, SolidEdges, type SolidImage } from './solid-edges.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices, MirrorView } from '../core/frame-services.js';
import { color, depth } from '../core/pass-declaration.js';
import type { PassView } from '../core/pass-view.js';
import { isPlacedAt } from '../core/draw-item.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';

const PASS = 'texture-edges';

/**
 * The depth bias in pixels for a stroke of `width` pixels: its half width (plus the
 * anti-aliasing pixel) times 3, so a face inclined up to 70 degrees to the screen
 * (tan 70 = 2.7) beside its edge does not hide the stroke.
 */
export function edgeDepthBias(width: number): number {
  return 3 * (width / 2 + 1);
}

/** A shape drawn in a reflection, whose edges are stroked at the end of the pass. */
interface ReflectedShape {
  readonly shape: Shape;
  readonly worldMatrix: ReadonlyMat4;
  readonly edges: TextureEdges;
}

/** Draws the stroke-textured edges of the shapes that carry TextureEdges. */
export class TextureEdgesTechnique extends Technique {
  /**
   * The reflection passes joined, by pass name, with the shapes noted in the running one:
   * stencil mirrors (with their mirror), texture mirrors and cube faces.
   */
  private readonly reflections = new Map<string, { mirror?: MirrorView; shapes: ReflectedShape[] }>();
  /** The CSG solids under TextureEdges, per view (keyed by pass name). */
  private readonly solids: SolidEdges;

  constructor(
    private readonly services: FrameServices,
    private readonly edges: EdgeGeometryCache,
    private readonly edgeShapes: number,
  ) {
    super();
    this.solids = new SolidEdges(services);
  }

  /** @inheritdoc */
  get label(): string {
    return 'TextureEdgesTechnique for TextureEdges';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    const shapes = `${this.edgeShapes} shape instance${this.edgeShapes === 1 ? '' : 's'} under TextureEdges`;
    frame.requestPass({
      name: PASS,
      type: 'non-shading',
      reads: [depth()],
      writes: [color('overlay')],
      culling: { kind: 'none', why: "strokes are widened in screen space, past the shapes' bounds" },
      reason: `draws the crease, border and silhouette edges of ${shapes} as stroke quads, depth-tested against the frame`,
      drawsSolids: true,
    });
    for (const mirror of this.services.mirrorViews) {
      const name = `mirror:${mirror.name}`;
      this.reflections.set(name, { mirror, shapes: [] });
      frame.joinPass(name);
    }
    // Texture mirrors and cube faces: their owners keep only what the mirror shows.
    for (const name of this.services.reflectionPasses) {
      if (this.reflections.has(name)) continue;
      this.reflections.set(name, { shapes: [] });
      frame.joinPass(name);
    }
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    const reflection = this.reflections.get(pass.name);
    if (reflection) {
      reflection.shapes.length = 0;
      // The reflection technique traverses; this one only watches.
      return false;
    }
    if (pass.name !== PASS) return false;
    this.pushStrokeState();
    return true;
  }

  /** In the reflection passes it joined, stroked shapes just outside the view still stroke into it. */
  override cullingExemption(pass: ActivePass): ((shape: Shape, engine: Engine) => boolean) | null {
    return this.reflections.has(pass.name) ? (_shape, engine) => engine.mono('texture-edges') !== undefined : null;
  }

  /**
   * Only shapes under TextureEdges take part in the technique's own pass. In a reflection
   * a CSG shape is collected with its solid here, before the CSG reflection technique
   * claims it for drawing.
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const reflection = this.reflections.get(pass.name);
    if (reflection) {
      const edges = this.reflectedEdges(reflection, shape, engine);
      if (edges) this.solids.add(pass.name, edges, shape, engine);
      return true;
    }
    return pass.name !== PASS || engine.mono('texture-edges') !== undefined;
  }

  /** The TextureEdges of a shape the reflection shows, if any. */
  private reflectedEdges(reflection: { mirror?: MirrorView }, shape: Shape, engine: Engine): TextureEdges | undefined {
    const edges = engine.mono('texture-edges')?.attribute as TextureEdges | undefined;
    const { mirror } = reflection;
    if (
      edges &&
      (!mirror ||
        (!isPlacedAt(mirror, shape, engine.worldMatrix) &&
          engine.poly('mirrored').some((a) => (a.attribute as Mirrored).mirror === mirror.mirror)))
    )
      return edges;
    return undefined;
  }

  /** Strokes a shape's edges in the own pass; in a reflection, notes the shape and lets the shading draw it. */
  override render(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const reflection = this.reflections.get(pass.name);
    if (reflection) {
      const edges = this.reflectedEdges(reflection, shape, engine);
      // A CSG shape was collected with its solid.
      if (edges && !this.solids.holds(pass.name, shape))
        reflection.shapes.push({ shape, worldMatrix: engine.worldMatrix, edges });
      return false;
    }
    if (pass.name !== PASS) return false;
    const edges = engine.mono('texture-edges')!.attribute as TextureEdges;
    // Part of a CSG solid: stroked with the solid when the pass ends.
    if (this.solids.add(PASS, edges, shape, engine)) return true;
    this.draw(this.services.view, shape, engine.worldMatrix, edges);
    return true;
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    const reflection = this.reflections.get(pass.name);
    if (reflection && reflection.shapes.length > 0) {
      // The reflection's state (a stencil mirror's region, or another target) is still in place: strokes stay inside it.
      const view = pass.declaration.view!;
      this.pushStrokeState(true);
      try {
        for (const s of reflection.shapes) this.draw(view, s.shape, s.worldMatrix, s.edges);
      } finally {
        this.services.resources.device.state.pop();
      }
      return;
    }
    if (pass.name !== PASS) return;
    try {
      this.strokeSolids(PASS, this.services.view);
    } finally {
      this.services.resources.device.state.pop();
    }
  }

  /** @inheritdoc */
  override stop(): void {
    this.solids.release();
  }

  /**
   * The companion that strokes the CSG solids of the reflection passes: it ends them
   * after CSG in reflections has drawn the solids (a technique earlier in the frame's
   * order ends a pass later), so the strokes lie over the reflected solid.
   */
  reflectedSolids(): Technique {
    return new ReflectedSolidEdges(this);
  }

  /** The passes that render reflections: stencil mirrors', texture mirrors' and cube faces'. */
  reflectionPassNames(): string[] {
    return [
      ...new Set([...this.services.mirrorViews.map((m) => `mirror:${m.name}`), ...this.services.reflectionPasses]),
    ];
  }

  /** Strokes the CSG solids collected in reflection pass `pass`, its state (stencil region, target) still in place. */
  strokeReflectedSolids(pass: ActivePass): void {
    const view = pass.declaration.view;
    if (!view || !this.reflections.has(pass.name)) return;
    this.pushStrokeState(true);
    try {
      this.strokeSolids(pass.name, view);
    } finally {
      this.services.resources.device.state.pop();
    }
  }

  /** The CSG solids collected for pass `name`: their primitives' edges on their surface, and their intersection curves. */
  private strokeSolids(name: string, view: PassView): void {
    this.solids.stroke(name, view, (shape, worldMatrix, edges, image) =>
      this.draw(view, shape, worldMatrix, edges, image),
    );
  }

  /** Depth-tested, not written; premultiplied blending; the stencil as it is in a reflection. */
  private pushStrokeState(keepStencil = false): void {
    this.services.resources.device.state.push({
      ...(keepStencil ? {} : { stencil: { test: false } }),
      depth: { test: true, write: false },
      cull: { enabled: false },
      colorMask: [true, true, true, true],
      blend: {
        enabled: true,
        equation: ['add', 'add'],
        func: ['one', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha'],
      },
    });
  }

  private draw(view: PassView, shape: Shape, worldMatrix: ReadonlyMat4, edges: TextureEdges, solid?: SolidImage): void {
    const { resources } = this.services;
    // A stroke texture still loading draws solid strokes meanwhile.
    const strokeTexture = edges.stroke instanceof Texture ? resources.textures.get(edges.stroke) : null;
    const stroke = edges.stroke instanceof Texture ? (strokeTexture ? 'texture' : 'solid') : edges.stroke;
    const features = {
      stroke,
      output: view.output,
      fragmentDepth: view.fragmentDepth,
      ...(solid ? { solidSurface: true } : {}),
    } as const;
    const program = resources.programs.get(textureEdgesProgramKey(features), () =>
      composeTextureEdgesProgram(features),
    );
    program.use();
    if (strokeTexture) program.setTexture('uStroke', strokeTexture.handle);
    if (solid) {
      program.setTexture('uSolidIds', solid.ids);
      program.setTexture('uSolidDepth', solid.depth);
      const p = view.projection;
      program.set({
        uInverseProjection: Float32Array.from(mat4.invert(new Float64Array(16), p) ?? mat4.create()),
        uSolidOrthographic: view.camera.orthographic,
        uPixelSize: 2 / (p[5]! * view.height),
        uSurfaceTolerance: SOLID_SURFACE_TOLERANCE,
      });
    }
    const modelView = mat4.multiply(new Float64Array(16), view.view, worldMatrix);
    program.set({
      uModelView: Float32Array.from(modelView),
      uNormalMatrix: Float32Array.from(mat3.normalFromMat4(new Float64Array(9), modelView) ?? mat3.create()),
      uProjection: view.projection,
      uOrthographic: view.camera.orthographic,
      uViewport: [view.width, view.height],
      // Quads reach past the ends by half the width, so strokes meeting at a corner join.
      uAcross: edges.width / 2 + 1,
      uAlong: edges.width / 2,
      uCreaseCos: Math.cos((edges.creaseAngle * Math.PI) / 180),
      uCreases: true,
      uSilhouettes: edges.silhouettes,
      uDepthBias: edgeDepthBias(edges.width),
      uFragmentDepth: view.fragmentDepthCoefficients,
      uColor: srgbColorToLinear(edges.color),
      uHalfWidth: edges.width / 2,
      uPeriod: edges.period,
    });
    const count = this.edges.draw(shape);
    if (shape.deforms) resources.posedVertices.noteEdgeQuads(shape);
    resources.countDraw(2 * count);
  }
}

/** Ends the reflection passes after CSG in reflections, and strokes their CSG solids under TextureEdges there. */
class ReflectedSolidEdges extends Technique {
  constructor(private readonly owner: TextureEdgesTechnique) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'TextureEdgesTechnique for CSG solids in reflections';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    for (const name of this.owner.reflectionPassNames()) frame.joinPass(name);
  }

  /** @inheritdoc */
  override finishPass(pass: ActivePass): void {
    this.owner.strokeReflectedSolids(pass);
  }
}
