/**
 * Shadow-volume geometry for a closed caster mesh and a light given
 * in the mesh's object space: the triangles facing the light (front cap), the same
 * triangles projected to infinity (back cap; a directional light's back cap is a
 * single point and is left out), and for every silhouette edge — an edge between a
 * lit and an unlit triangle — a quad from the edge to infinity. Points at infinity
 * are homogeneous (w = 0), so with an infinite far plane nothing is ever clipped
 * (z-fail, Everitt & Kilgard). Every face points out of the volume.
 */
import type { Mesh } from '../../scene/mesh.js';

/** Edge adjacency of a closed mesh, over welded positions. */
interface Adjacency {
  /** Per edge: the two triangles and the edge's first and second vertex in the first triangle's winding. */
  readonly edges: Uint32Array;
  readonly edgeCount: number;
}

const adjacencyCache = new WeakMap<Mesh, { version: number; value: Adjacency }>();

function adjacency(mesh: Mesh): Adjacency {
  const cached = adjacencyCache.get(mesh);
  if (cached?.version === mesh.version) return cached.value;
  const weld = mesh.weldedIndices();
  const open = new Map<number, [number, number, number]>();
  let stride = 0;
  for (const w of weld) stride = Math.max(stride, w + 1);
  const edges: number[] = [];
  for (let t = 0; t < mesh.triangleCount; t++) {
    for (let k = 0; k < 3; k++) {
      const from = mesh.vertexIndex(3 * t + k),
        to = mesh.vertexIndex(3 * t + ((k + 1) % 3));
      const a = weld[from]!,
        b = weld[to]!;
      if (a === b) continue;
      const key = Math.min(a, b) * stride + Math.max(a, b);
      const other = open.get(key);
      if (other) {
        edges.push(other[0], t, other[1], other[2]);
        open.delete(key);
      } else {
        open.set(key, [t, from, to]);
      }
    }
  }
  const value = { edges: Uint32Array.from(edges), edgeCount: edges.length / 4 };
  adjacencyCache.set(mesh, { version: mesh.version, value });
  return value;
}

/**
 * The volume of `mesh` for a light at `light` = (x, y, z, 1) (point and spot lights)
 * or travelling along `light` = (x, y, z, 0) (directional), in object space: xyzw
 * triangles. The mesh must be closed (`mesh.topology().closed`). `positions` (3 per
 * vertex) are the mesh's own or a pose of them: the adjacency is the mesh's either way.
 */
export function shadowVolume(
  mesh: Mesh,
  light: readonly [number, number, number, number],
  positions: Float32Array = mesh.positions,
): Float32Array {
  const p = positions;
  const facing = new Uint8Array(mesh.triangleCount);
  const [lx, ly, lz, lw] = light;
  let lit = 0;
  for (let t = 0; t < mesh.triangleCount; t++) {
    const a = 3 * mesh.vertexIndex(3 * t),
      b = 3 * mesh.vertexIndex(3 * t + 1),
      c = 3 * mesh.vertexIndex(3 * t + 2);
    const e1x = p[b]! - p[a]!,
      e1y = p[b + 1]! - p[a + 1]!,
      e1z = p[b + 2]! - p[a + 2]!;
    const e2x = p[c]! - p[a]!,
      e2y = p[c + 1]! - p[a + 1]!,
      e2z = p[c + 2]! - p[a + 2]!;
    const nx = e1y * e2z - e1z * e2y,
      ny = e1z * e2x - e1x * e2z,
      nz = e1x * e2y - e1y * e2x;
    // Towards the light: from the triangle to a point light, against a directional light's travel.
    const tx = lw === 0 ? -lx : lx - p[a]!,
      ty = lw === 0 ? -ly : ly - p[a + 1]!,
      tz = lw === 0 ? -lz : lz - p[a + 2]!;
    if (nx * tx + ny * ty + nz * tz > 0) {
      facing[t] = 1;
      lit++;
    }
  }
  const { edges, edgeCount } = adjacency(mesh);
  let silhouette = 0;
  for (let e = 0; e < edgeCount; e++) if (facing[edges[4 * e]!] !== facing[edges[4 * e + 1]!]) silhouette++;
  const point = lw !== 0;
  const out = new Float32Array((lit * (point ? 2 : 1) + silhouette * (point ? 2 : 1)) * 12);
  let o = 0;
  const finite = (v: number) => {
    out[o++] = p[3 * v]!;
    out[o++] = p[3 * v + 1]!;
    out[o++] = p[3 * v + 2]!;
    out[o++] = 1;
  };
  // Away from the light, at infinity.
  const infinite = (v: number) => {
    if (point) {
      out[o++] = p[3 * v]! - lx;
      out[o++] = p[3 * v + 1]! - ly;
      out[o++] = p[3 * v + 2]! - lz;
    } else {
      out[o++] = lx;
      out[o++] = ly;
      out[o++] = lz;
    }
    out[o++] = 0;
  };
  for (let t = 0; t < mesh.triangleCount; t++) {
    if (!facing[t]) continue;
    const a = mesh.vertexIndex(3 * t),
      b = mesh.vertexIndex(3 * t + 1),
      c = mesh.vertexIndex(3 * t + 2);
    finite(a);
    finite(b);
    finite(c);
    if (point) {
      infinite(a);
      infinite(c);
      infinite(b);
    }
  }
  for (let e = 0; e < edgeCount; e++) {
    const first = edges[4 * e]!,
      second = edges[4 * e + 1]!;
    if (facing[first] === facing[second]) continue;
    // The edge as the lit triangle winds it; the second triangle winds it the other way.
    let from = edges[4 * e + 2]!,
      to = edges[4 * e + 3]!;
    if (!facing[first]) [from, to] = [to, from];
    finite(to);
    finite(from);
    infinite(from);
    if (point) {
      finite(to);
      infinite(from);
      infinite(to);
    }
  }
  return out;
}
