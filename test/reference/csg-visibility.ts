/**
 * Reference CSG visibility (DESIGN §5, §7): per pixel, the front-most surface point
 * of a CSG result over closed primitives. All hits along the camera ray are
 * collected; whether a point is inside a primitive follows from the parity of that
 * primitive's surface crossings between the point and infinity (so a primitive cut
 * by the near plane or containing the eye is still counted right). Rays start at the
 * near plane: where the result contains the ray's start, the near plane cuts it, and
 * with `nearCaps` that pixel shows the cap (id {@link NEAR_PLANE_CAP}, window depth 0).
 * The CSG library's tests (test/csg-reference.ts) use this with the scenes' own triangles.
 */
import type { Camera } from '../../src/scene/camera.js';
import { CameraRays } from './camera-rays.js';
import type { RayHit, ReferenceRayTracer } from './ray-tracer.js';

/** A CSG tree over shape instances (by depth-first number). */
export type CsgExpression =
  | { readonly instance: number }
  | { readonly operation: 'union' | 'intersection' | 'subtraction'; readonly operands: readonly CsgExpression[] };

/** A primitive of one partial product (OpenCSG's form, DESIGN §4). */
export interface CsgPrimitive {
  readonly instance: number;
  readonly operation: 'intersection' | 'subtraction';
}

/** The visible CSG surface per pixel, rows bottom to top. */
export interface CsgImage {
  readonly width: number;
  readonly height: number;
  /** Instance whose surface is visible, −1 where the result is not seen. */
  readonly ids: Int32Array;
  /** Distance along the view axis; Infinity where nothing is seen. */
  readonly viewDepth: Float64Array;
  /** Window depth in [0, 1]; 1 where nothing is seen. */
  readonly windowDepth: Float64Array;
}

/** The id of a pixel whose visible surface is the near plane's cut through the result. */
export const NEAR_PLANE_CAP = -2;

/** Options of {@link csgVisibility}. */
export interface CsgVisibilityOptions {
  /** Report where the near plane cuts the result (id {@link NEAR_PLANE_CAP}) instead of looking behind the cut; default false. */
  readonly nearCaps?: boolean;
}

/** The partial product ⋂ intersections − ⋃ subtractions as a tree. */
export function partialProduct(primitives: readonly CsgPrimitive[]): CsgExpression {
  const intersected = primitives.filter((p) => p.operation === 'intersection').map((p) => ({ instance: p.instance }));
  const subtracted = primitives.filter((p) => p.operation === 'subtraction').map((p) => ({ instance: p.instance }));
  if (intersected.length === 0) throw new Error('a partial product needs at least one intersected primitive');
  return { operation: 'subtraction', operands: [{ operation: 'intersection', operands: intersected }, ...subtracted] };
}

/** Traces the CSG result of `expression` (or of a partial product) at every pixel centre of `camera`. */
export function csgVisibility(
  tracer: ReferenceRayTracer, camera: Camera, width: number, height: number,
  expression: CsgExpression | readonly CsgPrimitive[], options: CsgVisibilityOptions = {},
): CsgImage {
  const tree = Array.isArray(expression) ? partialProduct(expression as readonly CsgPrimitive[]) : expression as CsgExpression;
  const members = new Set<number>();
  collectInstances(tree, members);
  const membership = membershipOf(tree);
  const rays = new CameraRays(camera, width, height);
  const ids = new Int32Array(width * height).fill(-1);
  const viewDepth = new Float64Array(width * height).fill(Infinity);
  const windowDepth = new Float64Array(width * height).fill(1);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const ray = rays.pixel(i, j);
      const hits = crossings(tracer.traceAll(ray.origin, ray.direction).filter((h) => members.has(h.instance)), tracer.epsilon);
      const surface = frontMostEntry(membership, hits, options.nearCaps ?? false);
      if (!surface || surface.distance > ray.length) continue;
      const p = j * width + i;
      if (surface === cap) {
        ids[p] = NEAR_PLANE_CAP;
        viewDepth[p] = rays.viewDepth(ray.origin);
        windowDepth[p] = 0;
        continue;
      }
      const point = ray.origin.map((o, k) => o + surface.distance * ray.direction[k]!) as [number, number, number];
      ids[p] = surface.instance;
      viewDepth[p] = rays.viewDepth(point);
      windowDepth[p] = rays.windowDepth(point);
    }
  }
  return { width, height, ids, viewDepth, windowDepth };
}

const cap: RayHit = { instance: NEAR_PLANE_CAP, triangle: -1, distance: 0, frontFacing: true };

/**
 * Whether points are in the result, as instances' inside-ness changes one at a time.
 * A partial product is kept as a count of members on the wrong side, touching only
 * the instances a ray meets (O(1) per crossing: products of hundreds of primitives);
 * other trees are evaluated whole.
 */
interface Membership {
  /** Starts a ray: every instance outside except those listed, which are inside. */
  reset(insideAtStart: Iterable<number>): void;
  toggle(instance: number): void;
  readonly value: boolean;
}

function membershipOf(tree: CsgExpression): Membership {
  const product = asPartialProduct(tree);
  const inside = new Set<number>();
  if (product) {
    let intersected = 0;
    for (const required of product.values()) if (required) intersected++;
    let wrong = intersected;
    return {
      reset(insideAtStart) {
        inside.clear();
        wrong = intersected;
        for (const instance of insideAtStart) this.toggle(instance);
      },
      toggle(instance) {
        const required = product.get(instance);
        if (required === undefined) return;
        const now = !inside.has(instance);
        if (now) inside.add(instance); else inside.delete(instance);
        wrong += now === required ? -1 : 1;
      },
      get value() { return wrong === 0; },
    };
  }
  let value = false;
  const get = (instance: number) => inside.has(instance);
  return {
    reset(insideAtStart) {
      inside.clear();
      for (const instance of insideAtStart) inside.add(instance);
      value = evaluate(tree, get);
    },
    toggle(instance) {
      if (inside.has(instance)) inside.delete(instance); else inside.add(instance);
      value = evaluate(tree, get);
    },
    get value() { return value; },
  };
}

/** instance → must be inside (intersected) or outside (subtracted), if `tree` is a partial product of instances. */
function asPartialProduct(tree: CsgExpression): Map<number, boolean> | null {
  if ('instance' in tree || tree.operation !== 'subtraction') return null;
  const [first, ...rest] = tree.operands;
  if (!first || 'instance' in first || first.operation !== 'intersection') return null;
  const out = new Map<number, boolean>();
  for (const e of first.operands) { if (!('instance' in e) || out.has(e.instance)) return null; out.set(e.instance, true); }
  for (const e of rest) { if (!('instance' in e) || out.has(e.instance)) return null; out.set(e.instance, false); }
  return out;
}

/**
 * The first crossing where the ray enters the result: outside just before it,
 * inside just after. Inside-ness of each primitive is the parity of its crossings
 * beyond the point. With `nearCaps`, a ray starting inside the result meets the cap.
 */
function frontMostEntry(membership: Membership, hits: readonly RayHit[], nearCaps: boolean): RayHit | null {
  const beyond = new Map<number, number>();
  for (const h of hits) beyond.set(h.instance, (beyond.get(h.instance) ?? 0) + 1);
  membership.reset([...beyond].filter(([, n]) => (n & 1) === 1).map(([instance]) => instance));
  let before = membership.value;
  if (before && nearCaps) return cap;
  for (const hit of hits) {
    membership.toggle(hit.instance);
    const after = membership.value;
    if (!before && after) return hit;
    before = after;
  }
  return null;
}

/** Merges hits of one instance that are one crossing counted twice (a ray through a shared edge or vertex). */
function crossings(hits: readonly RayHit[], epsilon: number): RayHit[] {
  const out: RayHit[] = [];
  for (const hit of hits) {
    const twin = out.some((h) => h.instance === hit.instance && h.frontFacing === hit.frontFacing
      && Math.abs(h.distance - hit.distance) <= epsilon * (1 + hit.distance));
    if (!twin) out.push(hit);
  }
  return out;
}

function evaluate(tree: CsgExpression, inside: (instance: number) => boolean): boolean {
  if ('instance' in tree) return inside(tree.instance);
  const values = tree.operands.map((e) => evaluate(e, inside));
  switch (tree.operation) {
    case 'union': return values.some(Boolean);
    case 'intersection': return values.every(Boolean);
    case 'subtraction': return values[0] === true && !values.slice(1).some(Boolean);
  }
}

function collectInstances(tree: CsgExpression, into: Set<number>): void {
  if ('instance' in tree) into.add(tree.instance);
  else for (const e of tree.operands) collectInstances(e, into);
}

/**
 * Where a ray from `origin` along `direction` first enters the result of `tree` (no
 * near plane: the origin is a surface point, a mirror's, outside the solid), or null.
 */
export function csgRayEntry(tracer: ReferenceRayTracer, tree: CsgExpression, origin: readonly [number, number, number], direction: readonly [number, number, number]): RayHit | null {
  const members = new Set<number>();
  collectInstances(tree, members);
  const hits = crossings(tracer.traceAll([...origin], [...direction]).filter((h) => members.has(h.instance) && h.distance > tracer.epsilon * 1e3), tracer.epsilon);
  return frontMostEntry(membershipOf(tree), hits, false);
}

/** One place where a ray crosses the boundary of a CSG result. */
export interface CsgCrossing {
  /** The instance whose surface it is. */
  readonly instance: number;
  /** Distance along the ray from its start at the near plane. */
  readonly distance: number;
  /** Whether the ray enters the result there (else it leaves). */
  readonly entering: boolean;
}

/**
 * Every boundary crossing of `expression`'s result along each pixel's ray, nearest
 * first (rows bottom to top): the depth layers transparent CSG shows (§7.5). A hit
 * is a crossing where the result's membership changes across it; surfaces inside or
 * outside the result (a subtracted primitive's faces away from the material) are not.
 */
export function csgCrossings(tracer: ReferenceRayTracer, camera: Camera, width: number, height: number, expression: CsgExpression): CsgCrossing[][] {
  const members = new Set<number>();
  collectInstances(expression, members);
  const membership = membershipOf(expression);
  const rays = new CameraRays(camera, width, height);
  const out: CsgCrossing[][] = [];
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const ray = rays.pixel(i, j);
      const hits = crossings(tracer.traceAll(ray.origin, ray.direction).filter((h) => members.has(h.instance)), tracer.epsilon);
      const beyond = new Map<number, number>();
      for (const h of hits) beyond.set(h.instance, (beyond.get(h.instance) ?? 0) + 1);
      membership.reset([...beyond].filter(([, n]) => (n & 1) === 1).map(([instance]) => instance));
      let before = membership.value;
      const list: CsgCrossing[] = [];
      for (const hit of hits) {
        membership.toggle(hit.instance);
        const after = membership.value;
        if (after !== before && hit.distance <= ray.length) list.push({ instance: hit.instance, distance: hit.distance, entering: after });
        before = after;
      }
      out.push(list);
    }
  }
  return out;
}
