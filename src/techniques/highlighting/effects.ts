/**
 * The highlighting module: shapes under `Silhouette`, `Halo` and
 * `TextureEdges` (declared, or through a `Highlight`'s style) get their outline, glow
 * or strokes drawn over the finished image. Give it to a `CoreRenderer` — `Renderer`
 * has it already.
 */
import { CSGPrimitive } from '../../scene/csg.js';
import type { Shape } from '../../scene/shape.js';
import type { Engine } from '../core/engine.js';
import type {
  EffectDeclarations,
  EffectEvaluation,
  EffectExplanation,
  EffectModule,
  TechniqueSlots,
} from '../core/effect-module.js';
import type { FrameServices } from '../core/frame-services.js';
import { PassPlanningError } from '../core/pass-planner.js';
import type { OmissionNote } from '../core/explain.js';
import type { RenderResources } from '../resources/render-resources.js';
import { EdgeGeometryCache } from './edge-geometry.js';
import { HaloTechnique } from './halo-technique.js';
import { SilhouetteTechnique } from './silhouette-technique.js';
import { TextureEdgesTechnique } from './texture-edges-technique.js';

/** Silhouettes, halos and texture edges. */
export const highlightEffects: EffectModule = {
  name: 'highlightEffects',
  install(resources: RenderResources): void {
    resources.addCache('edges', new EdgeGeometryCache(resources.device, resources.clock));
  },
  inspect: () => new HighlightDeclarations(),
};

/** How many shape instances each highlighting technique draws. */
class HighlightDeclarations implements EffectDeclarations {
  private silhouettes = 0;
  private halos = 0;
  private edges = 0;
  /** Of those, shape instances of CSG solids (their strokes in reflections need a technique of their own). */
  private solidEdges = 0;
  readonly peelsTransparency = false;
  readonly depthConvention = undefined;
  readonly lightPasses = false;
  readonly copiesDepth = false;

  /** A halo's glow and texture edges' strokes blend over the image. */
  get blends(): boolean {
    return this.halos + this.edges > 0;
  }

  shape(shape: Shape, engine: Engine): boolean {
    const silhouette = engine.mono('silhouette');
    if (silhouette) this.silhouettes++;
    const halo = engine.mono('halo');
    if (halo) this.halos++;
    const edges = engine.mono('texture-edges');
    if (edges) this.edges++;
    const highlight = silhouette ?? halo ?? edges;
    // Outlines, glows and strokes follow a surface's silhouette and edges, which a line or a point has not.
    if (highlight && !shape.geometry.isSurface)
      throw new PassPlanningError(
        `${highlight.attribute.label()} is on ${shape.label()}, which draws ${shape.geometry.primitive}: Silhouette, Halo and TextureEdges outline surfaces of triangles; keep the highlight off the ${shape.geometry.primitive}, or give them a colour of their own`,
      );
    if (edges && (engine.mono('csg-product') || engine.path.some((n) => n instanceof CSGPrimitive))) this.solidEdges++;
    return false;
  }

  finish(): void {}

  evaluate(): EffectEvaluation | null {
    if (this.silhouettes + this.halos + this.edges === 0) return null;
    return {
      infiniteFar: false,
      techniques: (services: FrameServices, slots: TechniqueSlots) => {
        const { outlines, edges } = services.resources;
        // The glow goes under the outline, the strokes over both.
        if (this.halos > 0) slots.overlay.push(new HaloTechnique(services, outlines, edges, this.halos));
        if (this.silhouettes > 0) slots.overlay.push(new SilhouetteTechnique(services, outlines, this.silhouettes));
        if (this.edges > 0) {
          const strokes = new TextureEdgesTechnique(services, edges, this.edges);
          slots.overlay.push(strokes);
          // CSG solids in reflections are drawn as their passes end: their strokes must come after.
          if (slots.reflected && this.solidEdges > 0) slots.overOpaque.push(strokes.reflectedSolids());
        }
      },
      singleLightShading: () => undefined,
    };
  }

  explain(): EffectExplanation {
    const omissions: OmissionNote[] = [];
    if (this.silhouettes === 0) omissions.push({ what: 'SilhouetteTechnique', why: 'no shape is under a Silhouette' });
    if (this.halos === 0) omissions.push({ what: 'HaloTechnique', why: 'no shape is under a Halo' });
    if (this.edges === 0) omissions.push({ what: 'TextureEdgesTechnique', why: 'no shape is under TextureEdges' });
    return { header: [], notes: [], omissions };
  }
}
