/**
 * The CSG module: CSG trees and partial products found by the pre-inspection,
 * the CSG pass before the main pass (the image-based CSG library of src/csg), CSG in
 * reflections, the CSG clip matrix in light passes, the conventional depth convention
 * of frames with CSG, and the CSG note of `explain()`. Give it to a `CoreRenderer` —
 * `Renderer` has it already.
 */
import type { mat4, ReadonlyMat4 } from 'gl-matrix';
import { renderCSG, shadeCSG } from '../../csg/index.js';
import type { Material } from '../../scene/material.js';
import type { Shape } from '../../scene/shape.js';
import type { CasterSolids } from '../shadows/caster-solids.js';
import { csgMembership, csgSolidLabel, refuseWithCSG, WholeSolidHighlights } from './membership.js';
import { clipFromObject, csgPrimitive, CSGSolids } from './solids.js';
import { CSGReflectionTechnique, CSGTechnique } from './technique.js';
import { tieReflectorsToSolids } from './mirror-solids.js';
import type {
  SceneDeclarations,
  EffectDeclarations,
  EffectEvaluation,
  EffectExplanation,
  EvaluationContext,
  EffectModule,
  TechniqueSlots,
} from '../core/effect-module.js';
import type { DrawItem } from '../core/draw-item.js';
import type { Engine } from '../core/engine.js';
import type { ActivePass } from '../core/technique.js';
import type { FrameServices } from '../core/frame-services.js';
import type { Inspection } from '../core/inspection.js';
import { PassPlanningError } from '../core/pass-planner.js';
import type { PassView } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';

/** CSG trees (`CSGUnion`, `CSGIntersection`, `CSGSubtraction` of `CSGPrimitive`s) and `CSGPartialProduct`s, by image-based CSG. */
export const csgEffects: EffectModule = {
  name: 'csgEffects',
  claimsShapes: true,
  install(resources: RenderResources): void {
    resources.installCasterSolids(() => new CSGCasterSolids(resources));
  },
  inspect: () => new CSGDeclarations(),
};

/** The CSG solids one pre-inspection found. */
class CSGDeclarations implements EffectDeclarations {
  /** Shape instances that are part of CSG solids (trees or partial products). */
  private shapes = 0;
  /** Of those, the ones whose material has alpha < 1 (transparent CSG). */
  private transparentShapes = 0;
  /** The last evaluation's CSG technique, for explain(). */
  private technique: CSGTechnique | null = null;
  private facts: SceneDeclarations | null = null;

  /** The solids as the pre-inspection met them, with each shape's alpha: environment mirrors are tied to solids before any frame. */
  private readonly solids = new CSGSolids<number>();
  private readonly highlights = new WholeSolidHighlights();

  shape(shape: Shape, engine: Engine): boolean {
    const membership = csgMembership(shape, engine);
    if (!membership) return false;
    this.shapes++;
    if (!shape.geometry.isSurface)
      throw new PassPlanningError(
        `${shape.label()} draws ${shape.geometry.primitive} and is a primitive of the CSG solid ${csgSolidLabel(membership)}: a CSG primitive must be a closed surface of triangles; draw the ${shape.geometry.primitive} outside the solid`,
      );
    refuseWithCSG(shape, engine, membership);
    this.highlights.check(shape, engine, membership);
    // The CSG library rasterises primitives with its own position-only programs.
    if (shape.deforms)
      throw new PassPlanningError(
        `${shape.label()} deforms (${shape.skeleton ? 'skinned' : 'morph targets'}) and is a primitive of the CSG solid ${csgSolidLabel(membership)}, which draws its primitives as their meshes store them; bake the pose with posedMesh`,
      );
    const alpha = (engine.mono('material')?.attribute as Material | undefined)?.alpha ?? 1;
    // An Alternative's alpha replaces the material's: a solid under one is not peeled.
    if (alpha < 1 && !engine.mono('alternative')) this.transparentShapes++;
    this.solids.add(membership, {
      shape,
      worldMatrix: Float64Array.from(engine.worldMatrix) as unknown as mat4,
      value: alpha,
    });
    return true;
  }

  get peelsTransparency(): boolean {
    return this.transparentShapes > 0;
  }

  finish(_inspection: Inspection, facts: SceneDeclarations): void {
    this.facts = facts;
    const { products, solidOf, labels } = this.solids.take();
    if (facts.reflectors.length > 0) tieReflectorsToSolids(products, solidOf, labels, facts.reflectors);
  }

  /** The CSG library tests less-than on rasterised depth: frames with CSG use the conventional convention. */
  get depthConvention(): 'conventional' | undefined {
    return this.shapes > 0 ? 'conventional' : undefined;
  }

  readonly lightPasses = false;

  /** Transparent CSG is peeled: its layers blend over the opaque image and read its depth back. */
  get blends(): boolean {
    return this.transparentShapes > 0;
  }

  get copiesDepth(): boolean {
    return this.transparentShapes > 0;
  }

  evaluate(context: EvaluationContext): EffectEvaluation | null {
    if (this.shapes === 0) return null;
    return {
      infiniteFar: false,
      neverCulled: (shape: Shape, engine: Engine) => csgMembership(shape, engine) !== undefined,
      techniques: (services: FrameServices, slots: TechniqueSlots) => {
        // Before the main pass: the CSG library's stencil use ends before anyone else's begins.
        this.technique = new CSGTechnique(services, this.shapes, slots.mainReads);
        slots.beforeMain.push(this.technique);
        if (this.transparentShapes > 0) slots.peeled = this.technique;
        // After transparency, which joins the same reflection passes: CSG ends a reflection pass before glass does.
        // The overlays are filled by modules after this one (edge enhancement), before any pass runs.
        if (slots.reflected)
          slots.afterTransparency.push(
            new CSGReflectionTechnique(services, context.scene.transparency, slots.peeledOverlays),
          );
      },
      singleLightShading(item: DrawItem, shape: Shape, engine: Engine, _pass: ActivePass, view: PassView) {
        // A CSG shape's surface is in the depth buffer already: drawn as the CSG pass drew it, depth EQUAL keeps just that.
        return csgMembership(shape, engine) ? { csg: { clipFromObject: clipFromObject(view, item) } } : undefined;
      },
    };
  }

  explain(): EffectExplanation {
    if (this.shapes === 0 || !this.technique) return { header: [], notes: [], omissions: [] };
    const { solids, products, pruned, algorithms, shadedInTransfer } = this.technique.lastSummary;
    const ran = [...algorithms].map(([name, n]) => `${name} ×${n}`).join(', ') || 'none';
    const notes = [
      `note: CSG: ${solids} solid${solids === 1 ? '' : 's'} as ${products} partial product${products === 1 ? '' : 's'} (${pruned} dropped: their bounding boxes cannot meet); renderCSG ran ${ran}; ${shadedInTransfer} opaque product${shadedInTransfer === 1 ? '' : 's'} shaded during the visibility transfer, the others with depth EQUAL after it; the frame uses the conventional depth convention, as the CSG library tests less-than on rasterised depth`,
    ];
    if (this.transparentShapes > 0) {
      const peeled = this.technique.peeledProducts;
      const how = [...this.technique.peelSummary].map(([what, n]) => `${what} ×${n}`).join(', ') || 'nothing peeled';
      const asked =
        this.facts && this.facts.transparency === 'sorted' && this.facts.transparentShapes > 0
          ? '; the scene asks for sorted transparency, but transparent CSG exists per pixel only, so all its transparent shapes are peeled with it'
          : '';
      const reflected =
        this.facts && (this.facts.mirrors.length > 0 || this.facts.reflectors.length > 0)
          ? '; peeled the same way in every reflected view (stencil and texture mirrors, cube faces)'
          : '';
      const n = this.transparentShapes;
      notes.push(
        `note: transparent CSG: ${n} shape instance${n === 1 ? '' : 's'} in ${peeled} partial product${peeled === 1 ? '' : 's'}, peeled by depth layers: ${how}${asked}${reflected}`,
      );
    }
    return { header: [], notes, omissions: [] };
  }
}

/** CSG shadow casters, drawn from the light as solids: their depth is the map's. */
class CSGCasterSolids implements CasterSolids {
  private readonly solids = new CSGSolids<null>();

  constructor(private readonly resources: RenderResources) {}

  get empty(): boolean {
    return this.solids.empty;
  }

  add(shape: Shape, engine: Engine): boolean {
    const membership = csgMembership(shape, engine);
    if (!membership) return false;
    this.solids.add(membership, {
      shape,
      worldMatrix: Float64Array.from(engine.worldMatrix) as unknown as mat4,
      value: null,
    });
    return true;
  }

  draw(
    transform: (worldMatrix: ReadonlyMat4) => Float32Array,
    shadeEqual?: (worldMatrix: ReadonlyMat4, shapes: readonly Shape[]) => void,
  ): void {
    for (const product of this.solids.take().products) {
      renderCSG(
        this.resources.device,
        product.map((p) => csgPrimitive(p, transform(p.entries[0]!.worldMatrix), this.resources)),
      );
      if (shadeEqual) {
        shadeCSG(this.resources.device, () => {
          for (const p of product)
            shadeEqual(
              p.entries[0]!.worldMatrix,
              p.entries.map((e) => e.shape),
            );
        });
        // The library restores the program bound before it, behind the program cache's back.
        this.resources.device.boundProgram = undefined;
      }
    }
  }
}
