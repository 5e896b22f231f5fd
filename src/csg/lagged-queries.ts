import type { RenderState } from '../gl/render-state.js';
import type { ResourceOwner } from '../gl/resources.js';
import type { CSGFrame } from './csg-frame.js';
import type { FragmentProbe } from './occlusion-probe.js';
import type { Primitive } from './primitive.js';

/**
 * Frame-lagged occlusion queries (for browsers, where query results arrive
 * one or two animation frames late). A frame that has no usable results renders
 * correctly without them — depth complexity by stencil counting — and wraps each
 * subtraction (SCS) or layer extraction (layered Goldfeather) in a query. When a
 * later call renders *identical input* (same primitives' operations, convexities,
 * bounds, transforms and geometry keys, same viewport, depth range, clip-space depth, polygon offset, front-face
 * winding and options), the answers tell
 * exactly which steps changed the image: SCS runs the subtractions up to the last
 * one that wrote depth, layered Goldfeather the layers that had fragments — the same
 * image, without the counting passes and their synchronous readback. Any change of
 * input misses the cache and falls back, so a stale schedule is never used.
 */

/** What the queried frame ran and what its queries say. */
export interface LaggedPlan {
  readonly algorithm: 'goldfeather' | 'scs';
  readonly variant?: 'per-primitive' | 'layered';
  /** SCS: the depth complexity its sequence was planned for; layered: the layer count run. */
  readonly planned: number;
  readonly reason: string;
}

interface Entry {
  readonly plan: LaggedPlan;
  /** One query per subtraction or layer, in order; null once read. */
  queries: WebGLQuery[] | null;
  /** Subtractions (SCS) or layers (layered Goldfeather) needed; undefined until the queries answer. */
  steps?: number;
  /** Frames (calls) since the queries were issued, for the report. */
  age: number;
}

const cacheSize = 32;
const caches = new WeakMap<ResourceOwner, { epoch: number; entries: Map<string, Entry> }>();

function entries(owner: ResourceOwner): Map<string, Entry> {
  let cache = caches.get(owner);
  if (!cache || cache.epoch !== owner.epoch) {
    cache = { epoch: owner.epoch, entries: new Map() };
    caches.set(owner, cache);
  }
  return cache.entries;
}

// Two 32-bit FNV-1a hashes over the input's bytes: a 64-bit key, so different input never shares an entry in practice.
function hashInput(primitives: readonly Primitive[], extra: readonly number[], options: string): string {
  const floats: number[] = [...extra];
  for (const p of primitives) {
    floats.push(
      p.operation === 'intersection' ? 1 : 2,
      p.convexity,
      ...p.bounds.min,
      ...p.bounds.max,
      ...Array.from(p.transform),
    );
  }
  const bytes = new Uint8Array(new Float32Array(floats).buffer);
  let a = 0x811c9dc5,
    b = 0x050c5d1f;
  for (const byte of bytes) {
    a = Math.imul(a ^ byte, 0x01000193);
    b = Math.imul(b ^ byte, 0x01000193) ^ (b >>> 15);
  }
  // The geometry keys, each ended by a code beyond UTF-16's, so that neighbouring keys cannot run into each other.
  for (const p of primitives) {
    const geometry = p.geometryKey === undefined ? '' : `${typeof p.geometryKey}:${p.geometryKey}`;
    for (let i = 0; i <= geometry.length; i++) {
      const unit = i < geometry.length ? geometry.charCodeAt(i) : 0x10000;
      a = Math.imul(a ^ unit, 0x01000193);
      b = Math.imul(b ^ unit, 0x01000193) ^ (b >>> 15);
    }
  }
  return `${options}:${primitives.length}:${(a >>> 0).toString(16)}${(b >>> 0).toString(16)}`;
}

/**
 * The cache key of one renderCSG call's input: the primitives, and of the inherited
 * render state what the offscreen passes honour — viewport, depth range, clip-space
 * depth and polygon offset (each changes the ID texture). The front-face winding is
 * the transforms' (hashed with the primitives), not the caller's.
 */
export function laggedKey(primitives: readonly Primitive[], state: RenderState, options: string): string {
  const { depth, polygonOffset } = state;
  return hashInput(
    primitives,
    [
      ...state.viewport,
      ...depth.range,
      depth.clip === 'zero-to-one' ? 1 : 0,
      polygonOffset.enabled ? 1 : 0,
      polygonOffset.enabled ? polygonOffset.factor : 0,
      polygonOffset.enabled ? polygonOffset.units : 0,
    ],
    options,
  );
}

/**
 * The schedule for `key` if earlier queries on identical input have answered (reading
 * them when they just have), with the number of calls since they were issued; else
 * null, and `pending` says whether queries for this input are still in flight.
 */
export function laggedSchedule(
  owner: ResourceOwner,
  key: string,
): { plan: LaggedPlan; steps: number; age: number } | { pending: boolean } {
  const map = entries(owner);
  const entry = map.get(key);
  if (!entry) return { pending: false };
  // Most recently used last, so the oldest entry is evicted first.
  map.delete(key);
  map.set(key, entry);
  entry.age++;
  if (entry.steps === undefined && entry.queries) {
    const { gl } = owner;
    if (!entry.queries.every((q) => gl.getQueryParameter(q, gl.QUERY_RESULT_AVAILABLE))) return { pending: true };
    let steps = 0;
    entry.queries.forEach((q, i) => {
      if (gl.getQueryParameter(q, gl.QUERY_RESULT)) steps = i + 1;
    });
    if (entry.plan.variant === 'layered') {
      // Layers: the first empty one ends the run.
      const first = entry.queries.findIndex((q) => !gl.getQueryParameter(q, gl.QUERY_RESULT));
      steps = first === -1 ? entry.queries.length : first;
    }
    for (const q of entry.queries) gl.deleteQuery(q);
    entry.queries = null;
    entry.steps = steps;
  }
  return entry.steps === undefined ? { pending: true } : { plan: entry.plan, steps: entry.steps, age: entry.age };
}

/**
 * A probe that wraps each draw in an ANY_SAMPLES_PASSED query without waiting for
 * it, and the function that files the queries under `key` once the frame's plan is
 * known. The probe answers `undefined`, so the caller runs its full schedule.
 */
export function recordingProbe(frame: CSGFrame): { probe: FragmentProbe; file(key: string, plan: LaggedPlan): void } {
  const { gl } = frame;
  const queries: WebGLQuery[] = [];
  return {
    probe: (draw) => {
      const query = gl.createQuery();
      if (!query) {
        draw();
        return undefined;
      }
      gl.beginQuery(gl.ANY_SAMPLES_PASSED, query);
      draw();
      gl.endQuery(gl.ANY_SAMPLES_PASSED);
      frame.queries++;
      queries.push(query);
      return undefined;
    },
    file(key, plan) {
      const map = entries(frame.owner);
      const old = map.get(key);
      if (old?.queries) for (const q of old.queries) gl.deleteQuery(q);
      map.delete(key);
      map.set(key, { plan, queries: [...queries], age: 0 });
      while (map.size > cacheSize) {
        const [oldestKey, oldest] = map.entries().next().value as [string, Entry];
        if (oldest.queries) for (const q of oldest.queries) gl.deleteQuery(q);
        map.delete(oldestKey);
      }
    },
  };
}
