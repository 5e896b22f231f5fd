/**
 * The CSG solids a pass meets, gathered shape by shape during its traversal and turned
 * into the partial products to draw: trees normalised, products and
 * subtrahends whose world bounding boxes cannot meet dropped. Shared by the camera's
 * CSG pass and the shadow-map passes, which draw the same solids from the light.
 */
import { mat4, vec3, type ReadonlyMat4 } from 'gl-matrix';
import type { Primitive } from '../../csg/index.js';
import { csgNormalForm } from '../../scene/csg-normal-form.js';
import type { CSGPrimitive } from '../../scene/csg.js';
import type { Shape } from '../../scene/shape.js';
import type { CSGMembership } from './membership.js';
import type { DrawItem } from '../core/draw-item.js';
import type { ActiveAttribute } from '../core/engine.js';
import { PassPlanningError } from '../core/pass-planner.js';
import type { PassView } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';

/** One shape of a solid as a pass met it, with what the pass keeps about it. */
export interface CSGEntry<T> {
  readonly shape: Shape;
  readonly worldMatrix: ReadonlyMat4;
  readonly value: T;
}

/** One primitive of a product: its shapes (one solid), how it joins, and its convexity. */
export interface CSGPrimitiveGroup<T> {
  readonly entries: readonly CSGEntry<T>[];
  readonly operation: 'intersection' | 'subtraction';
  readonly convexity: number;
  readonly label: string;
}

/** A world-space axis-aligned box. */
interface Box {
  min: [number, number, number];
  max: [number, number, number];
}

/** The solids of one pass. */
export class CSGSolids<T> {
  private readonly trees = new Map<
    string,
    { root: CSGMembership & { form: 'tree' }; leaves: Map<CSGPrimitive, CSGEntry<T>[]> }
  >();
  private readonly products = new Map<
    ActiveAttribute,
    { membership: CSGMembership & { form: 'attributes' }; entry: CSGEntry<T> }[]
  >();

  /** Whether no shape was added. */
  get empty(): boolean {
    return this.trees.size === 0 && this.products.size === 0;
  }

  /** Adds a shape of the solid `membership` names. */
  add(membership: CSGMembership, entry: CSGEntry<T>): void {
    if (membership.form === 'tree') {
      let tree = this.trees.get(membership.instance);
      if (!tree) this.trees.set(membership.instance, (tree = { root: membership, leaves: new Map() }));
      const list = tree.leaves.get(membership.leaf) ?? [];
      list.push(entry);
      tree.leaves.set(membership.leaf, list);
    } else {
      const list = this.products.get(membership.product) ?? [];
      list.push({ membership, entry });
      this.products.set(membership.product, list);
    }
  }

  /**
   * The products to draw, the solid each came from (an index, parallel to
   * `products`), and how many were dropped; forgets the solids.
   */
  take(): { solids: number; products: CSGPrimitiveGroup<T>[][]; solidOf: number[]; labels: string[]; dropped: number } {
    const solids: CSGPrimitiveGroup<T>[][][] = [];
    const labels: string[] = [];
    for (const { root, leaves } of this.trees.values()) {
      labels.push(root.root.label());
      solids.push(
        csgNormalForm(root.root).map((product) =>
          product.map((literal) => ({
            entries: leaves.get(literal.primitive) ?? [],
            operation: literal.complemented ? ('subtraction' as const) : ('intersection' as const),
            convexity: literal.primitive.convexity,
            label: literal.primitive.label(),
          })),
        ),
      );
    }
    for (const [product, list] of this.products) {
      labels.push(product.attribute.label());
      solids.push([
        list.map(({ membership, entry }) => ({
          entries: [entry],
          operation: membership.operation,
          convexity: membership.convexity,
          label: entry.shape.label(),
        })),
      ]);
    }
    this.trees.clear();
    this.products.clear();
    const products: CSGPrimitiveGroup<T>[][] = [];
    const solidOf: number[] = [];
    let dropped = 0;
    solids.forEach((solid, index) => {
      for (const product of solid) {
        const kept = prune(product);
        if (kept) {
          products.push(kept);
          solidOf.push(index);
        } else dropped++;
      }
    });
    return { solids: solids.length, products, solidOf, labels, dropped };
  }
}

/** The clip-from-object matrix of `item` in `view`: the one renderCSG and the shading pass both rasterise with. */
export function clipFromObject(view: PassView, item: DrawItem): Float32Array {
  const projection = Float64Array.from(view.projection) as unknown as mat4;
  return Float32Array.from(mat4.multiply(new Float64Array(16) as unknown as mat4, projection, item.modelView));
}

/**
 * The CSG library's view of a primitive: its shapes drawn with `transform` (one matrix,
 * so they must share their placement), positions only.
 */
export function csgPrimitive<T>(
  group: CSGPrimitiveGroup<T>,
  transform: Float32Array,
  resources: RenderResources,
): Primitive {
  const first = group.entries[0]!;
  if (group.entries.some((e) => !mat4.exactEquals(e.worldMatrix, first.worldMatrix))) {
    throw new PassPlanningError(
      `the shapes of ${group.label} have different transforms; a CSG leaf is drawn with one: put the transforms outside the CSGPrimitive`,
    );
  }
  const boxes = group.entries.map((e) => e.shape.geometry.bounds);
  return {
    operation: group.operation,
    convexity: group.convexity,
    transform,
    // What the mesh upload cache trusts: a mesh edited in place is drawn anew only after markChanged().
    geometryKey: group.entries.map((e) => `${e.shape.geometry.id}.${e.shape.geometry.version}`).join(' '),
    bounds: {
      min: [
        Math.min(...boxes.map((b) => b.min[0])),
        Math.min(...boxes.map((b) => b.min[1])),
        Math.min(...boxes.map((b) => b.min[2])),
      ],
      max: [
        Math.max(...boxes.map((b) => b.max[0])),
        Math.max(...boxes.map((b) => b.max[1])),
        Math.max(...boxes.map((b) => b.max[2])),
      ],
    },
    draw: () => {
      for (const { shape } of group.entries) {
        resources.meshes.draw(shape.geometry);
        resources.countDraw(shape.geometry.triangleCount);
      }
    },
  };
}

/**
 * Footprints on world bounding boxes: a product whose intersected primitives' boxes do not
 * overlap is empty, and a subtracted primitive outside that overlap carves nothing.
 * A leaf with no shapes in this pass (a Switch hid them) is the empty solid.
 */
function prune<T>(product: readonly CSGPrimitiveGroup<T>[]): CSGPrimitiveGroup<T>[] | null {
  const intersected = product.filter((p) => p.operation === 'intersection');
  if (intersected.length === 0 || intersected.some((p) => p.entries.length === 0)) return null;
  let overlap: Box | null = worldBox(intersected[0]!);
  for (const p of intersected.slice(1)) {
    overlap = intersect(overlap, worldBox(p));
    if (!overlap) return null;
  }
  const within = overlap!;
  return [
    ...intersected,
    ...product.filter(
      (p) => p.operation === 'subtraction' && p.entries.length > 0 && intersect(within, worldBox(p)) !== null,
    ),
  ];
}

/** Whether the world boxes of two products (their intersected primitives' common box) meet. */
export function productsMeet<T>(a: readonly CSGPrimitiveGroup<T>[], b: readonly CSGPrimitiveGroup<T>[]): boolean {
  const box = (product: readonly CSGPrimitiveGroup<T>[]) =>
    product
      .filter((p) => p.operation === 'intersection')
      .reduce<Box | null>((acc, p) => (acc ? intersect(acc, worldBox(p)) : null), {
        min: [-Infinity, -Infinity, -Infinity],
        max: [Infinity, Infinity, Infinity],
      });
  const boxA = box(a),
    boxB = box(b);
  return boxA !== null && boxB !== null && intersect(boxA, boxB) !== null;
}

function worldBox<T>(p: CSGPrimitiveGroup<T>): Box {
  const box: Box = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
  const corner = new Float64Array(3) as unknown as vec3;
  for (const { shape, worldMatrix } of p.entries) {
    const { min, max } = shape.geometry.bounds;
    for (let c = 0; c < 8; c++) {
      vec3.set(corner, c & 1 ? max[0] : min[0], c & 2 ? max[1] : min[1], c & 4 ? max[2] : min[2]);
      vec3.transformMat4(corner, corner, worldMatrix);
      for (let a = 0; a < 3; a++) {
        box.min[a] = Math.min(box.min[a]!, corner[a]!);
        box.max[a] = Math.max(box.max[a]!, corner[a]!);
      }
    }
  }
  return box;
}

function intersect(a: Box, b: Box): Box | null {
  const min: [number, number, number] = [
    Math.max(a.min[0], b.min[0]),
    Math.max(a.min[1], b.min[1]),
    Math.max(a.min[2], b.min[2]),
  ];
  const max: [number, number, number] = [
    Math.min(a.max[0], b.max[0]),
    Math.min(a.max[1], b.max[1]),
    Math.min(a.max[2], b.max[2]),
  ];
  return min.every((v, i) => v <= max[i]!) ? { min, max } : null;
}

/**
 * The products of a frame's transparent solids in the groups their layers are peeled in:
 * the products of one solid whose boxes meet, directly or through others, form a group
 * (a union whose surfaces may lie inside each other); every other product is a group
 * alone. `solidOf` gives each product's solid (from {@link CSGSolids.take}).
 */
export function peelGroups<P>(
  products: readonly P[],
  solidOf: readonly number[],
  meet: (a: P, b: P) => boolean,
): P[][] {
  const group = products.map((_, i) => i);
  const root = (i: number): number => (group[i] === i ? i : (group[i] = root(group[i]!)));
  for (let a = 0; a < products.length; a++)
    for (let b = a + 1; b < products.length; b++)
      if (solidOf[a] === solidOf[b] && root(a) !== root(b) && meet(products[a]!, products[b]!))
        group[root(b)] = root(a);
  const groups = new Map<number, P[]>();
  products.forEach((p, i) => {
    const list = groups.get(root(i)) ?? [];
    list.push(p);
    groups.set(root(i), list);
  });
  return [...groups.values()];
}
