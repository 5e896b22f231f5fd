/**
 * CSG in the scene graph (§7.4.2): the shapes of CSG trees and partial products are
 * drawn by image-based CSG, not as themselves. One pass, planned before the main pass,
 * collects them during its traversal (the analysis pass of the seed's CSGShader), then
 * per product lets `renderCSG` lay down its depth and shades its primitives with depth
 * test EQUAL — with the surface shading each primitive is under, so CSG looks
 * bump-mapped or toon-shaded as its shapes declare (§7.4.4), and with the shadows it
 * receives. Everything else in the frame then depth-tests against the CSG as against
 * any opaque geometry. Light passes draw CSG shapes with depth EQUAL too (the CSG depth
 * is in the buffer by then), and shadow-map passes evaluate the solids from the light
 * themselves; every other pass leaves CSG shapes out (§7.4.3).
 */
import { renderCSG, shadeCSG, type CSGReport } from '../csg/index.js';
import type { Shape } from '../scene/shape.js';
import { csgMembership } from './csg-membership.js';
import { clipFromObject, csgPrimitive, CSGSolids } from './csg-solids.js';
import type { DrawItem } from './draw-item.js';
import type { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import { color, depth, stencil, type PassResource } from './pass-declaration.js';
import { Technique, type ActivePass, type TechniqueFrame } from './technique.js';

/** What the CSG pass did, for `explain()`. */
export interface CSGFrameSummary {
  readonly solids: number;
  readonly products: number;
  readonly pruned: number;
  readonly algorithms: ReadonlyMap<CSGReport['algorithm'], number>;
}

const PASS = 'csg';

/** Evaluates the frame's CSG solids in the camera's view. */
export class CSGTechnique extends Technique {
  private readonly solids = new CSGSolids<DrawItem>();
  private summary: CSGFrameSummary = { solids: 0, products: 0, pruned: 0, algorithms: new Map() };

  constructor(private readonly services: FrameServices, private readonly shapes: number, private readonly reads: readonly PassResource[]) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'CSGTechnique for CSG nodes and CSGPartialProduct';
  }

  /** What the last CSG pass drew. */
  get lastSummary(): CSGFrameSummary {
    return this.summary;
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.filterEveryPass();
    frame.requestPass({
      name: PASS, type: 'full-shading', reads: [...this.reads], writes: [color('replace'), depth(), stencil(PASS, 8)],
      reason: `${this.shapes} shape instance${this.shapes === 1 ? ' is' : 's are'} part of CSG solids: normalised into partial products, each rendered into depth by renderCSG and shaded with depth EQUAL`,
    });
  }

  /**
   * CSG shapes are collected in the CSG pass; light passes and shadow-map passes draw
   * them in their own way; every other pass leaves them out (they are not themselves).
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const membership = csgMembership(shape, engine);
    if (pass.name !== PASS) return membership === undefined || pass.type === 'single-light' || pass.type === 'geometry-only';
    if (!membership) return false;
    this.solids.add(membership, { shape, worldMatrix: engine.worldMatrix, value: this.services.items.collect(shape, engine) });
    return false;
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    return pass.name === PASS;
  }

  /** After the traversal: every solid's products, rendered and shaded. */
  override finishPass(pass: ActivePass): void {
    if (pass.name !== PASS) return;
    const { device } = this.services.resources;
    const { view, claimedLights } = this.services;
    const algorithms = new Map<CSGReport['algorithm'], number>();
    const { solids, products, dropped } = this.solids.take();
    for (const product of products) {
      const clip = new Map<DrawItem, Float32Array>();
      for (const p of product) for (const { value } of p.entries) clip.set(value, clipFromObject(view, value));
      const report = renderCSG(device, product.map((p) => csgPrimitive(p, clip.get(p.entries[0]!.value)!, this.services.resources)));
      algorithms.set(report.algorithm, (algorithms.get(report.algorithm) ?? 0) + 1);
      shadeCSG(device, () => {
        for (const p of product) {
          for (const { value: item } of p.entries) {
            const merged = this.services.mergedShadowsOf(item);
            // As the main pass: lights that light passes add are left out here.
            this.services.shade(item, pass, { opaque: true, csg: { clipFromObject: clip.get(item)! }, excludedLights: claimedLights, ...(merged ? { shadowedLights: merged } : {}) });
          }
        }
      });
      pass.noteDrawn(product.reduce((n, p) => n + p.entries.length, 0));
    }
    this.summary = { solids, products: products.length, pruned: dropped, algorithms };
  }
}
