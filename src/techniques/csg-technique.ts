/**
 * CSG in the scene graph (§7.4.2): the shapes of CSG trees and partial products are
 * drawn by image-based CSG, not as themselves. One pass, planned before the main pass,
 * collects them during its traversal (the analysis pass of the seed's CSGShader), then
 * per solid normalises the tree into partial products (§7.1), drops products and
 * subtrahends whose world bounding boxes cannot meet (§7.2.3), and per product lets
 * `renderCSG` lay down its depth and shades its primitives with depth test EQUAL — with
 * the surface shading each primitive is under, so CSG looks bump-mapped or toon-shaded
 * as its shapes declare (§7.4.4). Everything else in the frame then depth-tests against
 * the CSG as against any opaque geometry. Every other pass leaves CSG shapes out.
 */
import { mat4, vec3 } from 'gl-matrix';
import { renderCSG, shadeCSG, type CSGReport, type Primitive } from '../csg/index.js';
import { csgNormalForm } from '../scene/csg-normal-form.js';
import type { CSGPrimitive } from '../scene/csg.js';
import type { Shape } from '../scene/shape.js';
import { PassPlanningError } from './pass-planner.js';
import { csgMembership, type CSGMembership } from './csg-membership.js';
import type { DrawItem } from './draw-item.js';
import type { ActiveAttribute, Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import { color, depth, stencil, type PassResource } from './pass-declaration.js';
import { Technique, type ActivePass, type TechniqueFrame } from './technique.js';

/** A primitive's draw items with the clip-from-object matrix both the CSG and the shading pass use. */
interface PrimitiveItems {
  readonly items: readonly { readonly item: DrawItem; readonly clipFromObject: Float32Array }[];
  readonly operation: 'intersection' | 'subtraction';
  readonly convexity: number;
  readonly label: string;
}

/** A world-space axis-aligned box. */
interface Box { min: [number, number, number]; max: [number, number, number] }

/** What the CSG pass did, for `explain()`. */
export interface CSGFrameSummary {
  readonly solids: number;
  readonly products: number;
  readonly pruned: number;
  readonly algorithms: ReadonlyMap<CSGReport['algorithm'], number>;
}

const PASS = 'csg';

/** Evaluates the frame's CSG solids. */
export class CSGTechnique extends Technique {
  private readonly trees = new Map<string, { root: CSGMembership & { form: 'tree' }; leaves: Map<CSGPrimitive, DrawItem[]> }>();
  private readonly products = new Map<ActiveAttribute, { membership: CSGMembership & { form: 'attributes' }; item: DrawItem }[]>();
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

  /** CSG shapes are collected in the CSG pass and left out of every pass (they are not themselves). */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    const membership = csgMembership(shape, engine);
    if (pass.name !== PASS) return membership === undefined;
    if (!membership) return false;
    const item = this.services.items.collect(shape, engine);
    if (membership.form === 'tree') {
      let tree = this.trees.get(membership.instance);
      if (!tree) this.trees.set(membership.instance, (tree = { root: membership, leaves: new Map() }));
      const list = tree.leaves.get(membership.leaf) ?? [];
      list.push(item);
      tree.leaves.set(membership.leaf, list);
    } else {
      const list = this.products.get(membership.product) ?? [];
      list.push({ membership, item });
      this.products.set(membership.product, list);
    }
    return false;
  }

  /** @inheritdoc */
  override preparePass(pass: ActivePass): boolean {
    return pass.name === PASS;
  }

  /** After the traversal: every solid's products, rendered and shaded. */
  override finishPass(pass: ActivePass): void {
    if (pass.name !== PASS) return;
    const algorithms = new Map<CSGReport['algorithm'], number>();
    let products = 0, pruned = 0;
    const solids: PrimitiveItems[][][] = [];
    for (const { root, leaves } of this.trees.values()) {
      solids.push(csgNormalForm(root.root).map((product) => product.flatMap((literal): PrimitiveItems[] => {
        const items = leaves.get(literal.primitive) ?? [];
        return [{ items: items.map((item) => this.withClip(item)), operation: literal.complemented ? 'subtraction' : 'intersection', convexity: literal.primitive.convexity, label: literal.primitive.label() }];
      })));
    }
    for (const entries of this.products.values()) {
      solids.push([entries.map(({ membership, item }) => ({ items: [this.withClip(item)], operation: membership.operation, convexity: membership.convexity, label: item.shape.label() }))]);
    }
    for (const solid of solids) {
      for (const product of solid) {
        const kept = prune(product);
        if (!kept) { pruned++; continue; }
        products++;
        const report = renderCSG(this.services.resources.device, kept.map((p) => this.primitive(p)));
        algorithms.set(report.algorithm, (algorithms.get(report.algorithm) ?? 0) + 1);
        shadeCSG(this.services.resources.device, () => {
          for (const p of kept) for (const { item, clipFromObject } of p.items) this.services.shade(item, pass, { opaque: true, csg: { clipFromObject } });
        });
        pass.noteDrawn(kept.reduce((n, p) => n + p.items.length, 0));
      }
    }
    this.summary = { solids: solids.length, products, pruned, algorithms };
    this.trees.clear();
    this.products.clear();
  }

  private withClip(item: DrawItem): { item: DrawItem; clipFromObject: Float32Array } {
    const projection = Float64Array.from(this.services.view.projection) as unknown as mat4;
    return { item, clipFromObject: Float32Array.from(mat4.multiply(new Float64Array(16) as unknown as mat4, projection, item.modelView)) };
  }

  private primitive(p: PrimitiveItems): Primitive {
    const [first] = p.items;
    // One primitive is drawn with one transform: its shapes must share their placement.
    if (p.items.some(({ item }) => !mat4.exactEquals(item.worldMatrix, first!.item.worldMatrix))) {
      throw new PassPlanningError(`the shapes of ${p.label} have different transforms; a CSG leaf is drawn with one: put the transforms outside the CSGPrimitive`);
    }
    const boxes = p.items.map(({ item }) => item.shape.geometry.bounds);
    const { resources } = this.services;
    return {
      operation: p.operation, convexity: p.convexity, transform: first!.clipFromObject,
      bounds: {
        min: [Math.min(...boxes.map((b) => b.min[0])), Math.min(...boxes.map((b) => b.min[1])), Math.min(...boxes.map((b) => b.min[2]))],
        max: [Math.max(...boxes.map((b) => b.max[0])), Math.max(...boxes.map((b) => b.max[1])), Math.max(...boxes.map((b) => b.max[2]))],
      },
      draw: () => {
        for (const { item } of p.items) {
          resources.meshes.draw(item.shape.geometry);
          resources.countDraw(item.shape.geometry.triangleCount);
        }
      },
    };
  }
}

/**
 * §7.2.3 on world bounding boxes: a product whose intersected primitives' boxes do not
 * overlap is empty, and a subtracted primitive outside that overlap carves nothing.
 * A leaf with no shapes in this frame (a Switch hid them) is the empty solid.
 */
function prune(product: readonly PrimitiveItems[]): PrimitiveItems[] | null {
  const intersected = product.filter((p) => p.operation === 'intersection');
  if (intersected.some((p) => p.items.length === 0)) return null;
  let overlap: Box | null = null;
  for (const p of intersected) {
    const box = worldBox(p);
    overlap = overlap ? intersect(overlap, box) : box;
    if (!overlap) return null;
  }
  if (!overlap) return null;
  const within = overlap;
  return [...intersected, ...product.filter((p) => p.operation === 'subtraction' && p.items.length > 0 && intersect(within, worldBox(p)) !== null)];
}

function worldBox(p: PrimitiveItems): Box {
  const box: Box = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
  const corner = vec3.create();
  for (const { item } of p.items) {
    const { min, max } = item.shape.geometry.bounds;
    for (let c = 0; c < 8; c++) {
      vec3.set(corner, c & 1 ? max[0] : min[0], c & 2 ? max[1] : min[1], c & 4 ? max[2] : min[2]);
      vec3.transformMat4(corner, corner, item.worldMatrix);
      for (let a = 0; a < 3; a++) {
        box.min[a] = Math.min(box.min[a]!, corner[a]!);
        box.max[a] = Math.max(box.max[a]!, corner[a]!);
      }
    }
  }
  return box;
}

function intersect(a: Box, b: Box): Box | null {
  const min: [number, number, number] = [Math.max(a.min[0], b.min[0]), Math.max(a.min[1], b.min[1]), Math.max(a.min[2], b.min[2])];
  const max: [number, number, number] = [Math.min(a.max[0], b.max[0]), Math.min(a.max[1], b.max[1]), Math.min(a.max[2], b.max[2])];
  return min.every((v, i) => v <= max[i]!) ? { min, max } : null;
}
