/**
 * A bounding-volume hierarchy over the world bounds of a frame's shape instances, for
 * view-frustum culling of large scenes. Built top-down by splitting at
 * the median of the box centres along the longest axis; flat typed arrays, no node
 * objects. When transforms change but the instances stay the same, `refit` recomputes
 * the node boxes bottom-up in one sweep and keeps the tree; `build` starts anew.
 * A query tests a node only against the planes its parent was not inside of already,
 * and marks every instance of a node wholly inside without testing it.
 */
import type { Bounds } from '../../scene/mesh.js';
import { OUTSIDE, type ViewFrustum } from './view-frustum.js';

/** Instances per leaf at most. */
const LEAF_SIZE = 4;

/** The hierarchy over a list of boxes (indices into that list). */
export class BoundsHierarchy {
  /** Node boxes: min xyz, max xyz per node. */
  private readonly boxes: Float64Array;
  /** Every item's own box, in the same layout, for the tests inside leaves. */
  private readonly itemBoxes: Float64Array;
  /** Per node: its first child (inner node; the second is next to it) or its first item position (leaf). */
  private readonly first: Int32Array;
  /** Per node: items in the leaf; 0 for an inner node. */
  private readonly counts: Int32Array;
  /** Item indices in leaf order. */
  private readonly items: Int32Array;
  /** Nodes in use. */
  readonly nodes: number;
  /** Boxes the hierarchy was built over. */
  readonly size: number;

  private constructor(
    boxes: Float64Array,
    itemBoxes: Float64Array,
    first: Int32Array,
    counts: Int32Array,
    items: Int32Array,
    nodes: number,
  ) {
    this.boxes = boxes;
    this.itemBoxes = itemBoxes;
    this.first = first;
    this.counts = counts;
    this.items = items;
    this.nodes = nodes;
    this.size = items.length;
  }

  /** Builds the hierarchy over `bounds`. */
  static build(bounds: readonly Bounds[]): BoundsHierarchy {
    const n = bounds.length;
    const capacity = Math.max(1, 2 * n);
    const boxes = new Float64Array(6 * capacity);
    const first = new Int32Array(capacity);
    const counts = new Int32Array(capacity);
    const items = new Int32Array(n);
    const centres = new Float64Array(3 * n);
    const itemBoxes = new Float64Array(6 * n);
    for (let i = 0; i < n; i++) {
      items[i] = i;
      for (let k = 0; k < 3; k++) centres[3 * i + k] = 0.5 * (bounds[i]!.min[k]! + bounds[i]!.max[k]!);
    }
    copyBoxes(itemBoxes, bounds);
    let nodes = 1;
    // An explicit stack of (node, start, end): deep trees must not exhaust the call stack.
    const stack: number[] = [0, 0, n];
    while (stack.length > 0) {
      const end = stack.pop()!,
        start = stack.pop()!,
        node = stack.pop()!;
      enclose(boxes, node, itemBoxes, items, start, end);
      if (end - start <= LEAF_SIZE) {
        first[node] = start;
        counts[node] = end - start;
        continue;
      }
      const axis = longestCentreAxis(centres, items, start, end);
      const middle = (start + end) >> 1;
      selectByCentre(items, centres, axis, start, end, middle);
      first[node] = nodes;
      counts[node] = 0;
      stack.push(nodes, start, middle, nodes + 1, middle, end);
      nodes += 2;
    }
    return new BoundsHierarchy(boxes, itemBoxes, first, counts, items, nodes);
  }

  /** The same tree over new boxes of the same instances (transforms changed): node boxes recomputed bottom-up. */
  refit(bounds: readonly Bounds[]): void {
    if (bounds.length !== this.size)
      throw new RangeError(`BoundsHierarchy.refit: ${bounds.length} boxes for a hierarchy over ${this.size}`);
    copyBoxes(this.itemBoxes, bounds);
    const box = this.boxes;
    // Children have higher indices than their parent: a reverse sweep meets children first.
    for (let node = this.nodes - 1; node >= 0; node--) {
      const count = this.counts[node]!;
      if (count > 0 || (node === 0 && this.size === 0)) {
        enclose(box, node, this.itemBoxes, this.items, this.first[node]!, this.first[node]! + count);
        continue;
      }
      const a = this.first[node]!,
        b = a + 1;
      for (let k = 0; k < 3; k++) {
        box[6 * node + k] = Math.min(box[6 * a + k]!, box[6 * b + k]!);
        box[6 * node + 3 + k] = Math.max(box[6 * a + 3 + k]!, box[6 * b + 3 + k]!);
      }
    }
  }

  /**
   * Sets `visible[i]` to 1 for every box `i` that may intersect `frustum` (0 for the
   * others) and returns how many; `tests` counts box-plane tests, for measurements.
   */
  query(frustum: ViewFrustum, visible: Uint8Array, tests?: { count: number }): number {
    visible.fill(0);
    if (this.size === 0) return 0;
    const { boxes, itemBoxes, first, counts, items } = this;
    const all = frustum.allInside;
    let found = 0,
      tested = 0;
    const stack: number[] = [0, 0];
    while (stack.length > 0) {
      const inside = stack.pop()!,
        node = stack.pop()!;
      let mask = inside;
      if (inside !== all) {
        const o = 6 * node;
        mask = frustum.test(
          boxes[o]!,
          boxes[o + 1]!,
          boxes[o + 2]!,
          boxes[o + 3]!,
          boxes[o + 4]!,
          boxes[o + 5]!,
          inside,
        );
        tested++;
        if (mask === OUTSIDE) continue;
      }
      const count = counts[node]!;
      const start = first[node]!;
      if (count === 0) {
        stack.push(start, mask, start + 1, mask);
        continue;
      }
      for (let j = start; j < start + count; j++) {
        const item = items[j]!;
        if (mask !== all && count > 1) {
          const o = 6 * item;
          tested++;
          if (
            frustum.test(
              itemBoxes[o]!,
              itemBoxes[o + 1]!,
              itemBoxes[o + 2]!,
              itemBoxes[o + 3]!,
              itemBoxes[o + 4]!,
              itemBoxes[o + 5]!,
              mask,
            ) === OUTSIDE
          )
            continue;
        }
        visible[item] = 1;
        found++;
      }
    }
    if (tests) tests.count += tested;
    return found;
  }
}

function copyBoxes(into: Float64Array, bounds: readonly Bounds[]): void {
  for (let i = 0; i < bounds.length; i++) {
    const { min, max } = bounds[i]!;
    const o = 6 * i;
    into[o] = min[0]!;
    into[o + 1] = min[1]!;
    into[o + 2] = min[2]!;
    into[o + 3] = max[0]!;
    into[o + 4] = max[1]!;
    into[o + 5] = max[2]!;
  }
}

function enclose(
  boxes: Float64Array,
  node: number,
  itemBoxes: Float64Array,
  items: Int32Array,
  start: number,
  end: number,
): void {
  let x0 = Infinity,
    y0 = Infinity,
    z0 = Infinity,
    x1 = -Infinity,
    y1 = -Infinity,
    z1 = -Infinity;
  for (let j = start; j < end; j++) {
    const o = 6 * items[j]!;
    x0 = Math.min(x0, itemBoxes[o]!);
    y0 = Math.min(y0, itemBoxes[o + 1]!);
    z0 = Math.min(z0, itemBoxes[o + 2]!);
    x1 = Math.max(x1, itemBoxes[o + 3]!);
    y1 = Math.max(y1, itemBoxes[o + 4]!);
    z1 = Math.max(z1, itemBoxes[o + 5]!);
  }
  const o = 6 * node;
  boxes[o] = x0;
  boxes[o + 1] = y0;
  boxes[o + 2] = z0;
  boxes[o + 3] = x1;
  boxes[o + 4] = y1;
  boxes[o + 5] = z1;
}

function longestCentreAxis(centres: Float64Array, items: Int32Array, start: number, end: number): number {
  const lo = [Infinity, Infinity, Infinity],
    hi = [-Infinity, -Infinity, -Infinity];
  for (let j = start; j < end; j++) {
    for (let k = 0; k < 3; k++) {
      const c = centres[3 * items[j]! + k]!;
      if (c < lo[k]!) lo[k] = c;
      if (c > hi[k]!) hi[k] = c;
    }
  }
  const spans = [hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!];
  return spans[0]! >= spans[1]! && spans[0]! >= spans[2]! ? 0 : spans[1]! >= spans[2]! ? 1 : 2;
}

/** Reorders items[start, end) so that the one at `k` has the k-th smallest centre along `axis` (quickselect). */
function selectByCentre(
  items: Int32Array,
  centres: Float64Array,
  axis: number,
  start: number,
  end: number,
  k: number,
): void {
  let lo = start,
    hi = end - 1;
  const key = (j: number) => centres[3 * items[j]! + axis]!;
  while (lo < hi) {
    const pivot = key((lo + hi) >> 1);
    let i = lo,
      j = hi;
    while (i <= j) {
      while (key(i) < pivot) i++;
      while (key(j) > pivot) j--;
      if (i <= j) {
        const t = items[i]!;
        items[i] = items[j]!;
        items[j] = t;
        i++;
        j--;
      }
    }
    if (k <= j) hi = j;
    else if (k >= i) lo = i;
    else return;
  }
}
