/**
 * Front-to-back order for a recorded list of opaque draws, so that the depth test
 * rejects hidden fragments before they are shaded (early depth rejection) instead of
 * shading them and overwriting them later: a floor drawn after the objects standing
 * on it shades only what they leave visible.
 *
 * Under a depth test with depth writes and no blending, the order of opaque draws
 * changes the image only where two surfaces reach the same stored depth in a pixel;
 * there the first drawn wins. Two draws whose world boxes are apart by more than a
 * few depth steps along every view ray can never tie, so they may swap; draws whose
 * boxes touch or overlap keep their traversal order. Among the draws free to move, the
 * one whose box ends nearest (the smallest farthest view depth) goes first: a draw
 * entirely in front of another goes before it, and large surfaces that other shapes
 * stand on or in front of (floors, walls) go after them.
 */
import type { mat4 } from 'gl-matrix';
import type { Bounds } from '../../scene/mesh.js';

/** One draw to order: its object-space bounds and object → world matrix. */
export interface OrderedDraw {
  readonly bounds: Bounds;
  readonly worldMatrix: mat4;
}

/** What of the pass's view the order needs. */
export interface OrderView {
  /** World → view. */
  readonly view: mat4;
  /** View → clip (only its x and y scale are read). */
  readonly projection: ArrayLike<number>;
  readonly orthographic: boolean;
  /** The camera's clip range. */
  readonly near: number;
  readonly far: number;
}

// Above this many pairs of boxes close along x the order is not worth its cost once.
const MAX_PAIR_TESTS = 4_000_000;
// The depth buffer's steps: 24 bits, the coarsest a context gives.
const DEPTH_STEPS = 2 ** 24;

/**
 * The order in which to draw `draws` (indices into it), or null to keep theirs: when
 * no draw moves, the view's range is degenerate, or the pairs to test are too many.
 */
export function frontToBackOrder(draws: readonly OrderedDraw[], view: OrderView): number[] | null {
  const n = draws.length;
  if (n < 2 || !(view.near > 0) || !(view.far > view.near)) return null;
  const min = new Float64Array(n * 3);
  const max = new Float64Array(n * 3);
  const far = new Float64Array(n);
  const margin = new Float64Array(n);
  // Two points on one view ray are at most `slope` times their view-depth difference apart
  // (the steepest ray, through the screen's corner).
  const slope = view.orthographic ? 1 : Math.sqrt(1 + 1 / view.projection[0]! ** 2 + 1 / view.projection[5]! ** 2);
  const range = Number.isFinite(view.far) ? view.far - view.near : 0;
  for (let k = 0; k < n; k++) {
    const { bounds, worldMatrix: m } = draws[k]!;
    let farthest = -Infinity;
    for (let c = 0; c < 3; c++) {
      min[k * 3 + c] = Infinity;
      max[k * 3 + c] = -Infinity;
    }
    for (let corner = 0; corner < 8; corner++) {
      const x = corner & 1 ? bounds.max[0]! : bounds.min[0]!;
      const y = corner & 2 ? bounds.max[1]! : bounds.min[1]!;
      const z = corner & 4 ? bounds.max[2]! : bounds.min[2]!;
      const w = [
        m[0]! * x + m[4]! * y + m[8]! * z + m[12]!,
        m[1]! * x + m[5]! * y + m[9]! * z + m[13]!,
        m[2]! * x + m[6]! * y + m[10]! * z + m[14]!,
      ] as const;
      for (let c = 0; c < 3; c++) {
        if (w[c] < min[k * 3 + c]!) min[k * 3 + c] = w[c];
        if (w[c] > max[k * 3 + c]!) max[k * 3 + c] = w[c];
      }
      const v = view.view;
      const depth = -(v[2]! * w[0] + v[6]! * w[1] + v[10]! * w[2] + v[14]!);
      if (depth > farthest) farthest = depth;
    }
    if (!Number.isFinite(farthest)) return null;
    far[k] = farthest;
    // A depth step where the box ends, whether depth is stored projectively, linearly or
    // logarithmically, eight times over, plus float rounding of the positions.
    const d = Math.max(farthest, view.near);
    const logarithmic = range > 0 ? d * Math.log(view.far / view.near) : 0;
    const step = Math.max(view.orthographic ? 0 : (d * d) / view.near, range, logarithmic) / DEPTH_STEPS;
    margin[k] = slope * (8 * step + 1e-5 * d);
  }

  // Which earlier draw each draw must follow: boxes closer than their margin, found by a sweep along x.
  const byX = Array.from({ length: n }, (_, k) => k).sort((a, b) => min[a * 3]! - min[b * 3]!);
  let widest = 0;
  for (let k = 0; k < n; k++) widest = Math.max(widest, margin[k]!);
  const after: number[][] = Array.from({ length: n }, () => []);
  const waiting = new Int32Array(n);
  let tests = 0;
  for (let i = 0; i < n; i++) {
    const a = byX[i]!;
    for (let j = i + 1; j < n; j++) {
      const b = byX[j]!;
      if (min[b * 3]! > max[a * 3]! + widest) break;
      if (++tests > MAX_PAIR_TESTS) return null;
      const gap = Math.max(margin[a]!, margin[b]!);
      let apart = false;
      for (let c = 0; c < 3 && !apart; c++)
        apart = min[b * 3 + c]! > max[a * 3 + c]! + gap || min[a * 3 + c]! > max[b * 3 + c]! + gap;
      if (apart) continue;
      const [first, second] = a < b ? [a, b] : [b, a];
      after[first]!.push(second);
      waiting[second]!++;
    }
  }

  // Kahn's order, the free draw with the nearest far end first (ties: traversal order).
  const heap: number[] = [];
  const before = (a: number, b: number) => far[a]! < far[b]! || (far[a] === far[b] && a < b);
  const push = (k: number) => {
    heap.push(k);
    for (let i = heap.length - 1; i > 0; ) {
      const p = (i - 1) >> 1;
      if (!before(heap[i]!, heap[p]!)) break;
      [heap[i], heap[p]] = [heap[p]!, heap[i]!];
      i = p;
    }
  };
  const pop = (): number => {
    const top = heap[0]!;
    const last = heap.pop()!;
    if (heap.length > 0) {
      heap[0] = last;
      for (let i = 0; ; ) {
        const l = 2 * i + 1,
          r = l + 1;
        let s = i;
        if (l < heap.length && before(heap[l]!, heap[s]!)) s = l;
        if (r < heap.length && before(heap[r]!, heap[s]!)) s = r;
        if (s === i) break;
        [heap[i], heap[s]] = [heap[s]!, heap[i]!];
        i = s;
      }
    }
    return top;
  };
  for (let k = 0; k < n; k++) if (waiting[k] === 0) push(k);
  const order: number[] = [];
  let moved = false;
  while (heap.length > 0) {
    const k = pop();
    if (k !== order.length) moved = true;
    order.push(k);
    for (const next of after[k]!) if (--waiting[next]! === 0) push(next);
  }
  return moved ? order : null;
}
