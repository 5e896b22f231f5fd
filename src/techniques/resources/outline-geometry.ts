/**
 * Geometry for outlines: positions with normals averaged over all vertices that share
 * a position. Made only for meshes that carry a highlight (no vertex stream for an
 * effect the scene does not declare), and remade when the mesh changes.
 */
import type { GLDevice } from '../../gl/device.js';
import type { Mesh } from '../../scene/mesh.js';
import { MeshBufferCache } from './mesh-buffers.js';

/** Welded-normal vertex arrays of highlighted meshes. */
export class OutlineGeometryCache extends MeshBufferCache {
  constructor(device: GLDevice, clock: { readonly frame: number }) {
    super(device, clock, (mesh) => ({ normals: weldedNormals(mesh) }), ' outline');
  }
}

/** Area-weighted face normals summed per distinct position, normalised. */
export function weldedNormals(mesh: Mesh): Float32Array {
  const p = mesh.positions;
  const groups = new Map<string, number>();
  const groupOf = new Int32Array(mesh.vertexCount);
  for (let v = 0; v < mesh.vertexCount; v++) {
    const key = `${p[3 * v]},${p[3 * v + 1]},${p[3 * v + 2]}`;
    let g = groups.get(key);
    if (g === undefined) groups.set(key, (g = groups.size));
    groupOf[v] = g;
  }
  const sums = new Float64Array(groups.size * 3);
  for (let t = 0; t < mesh.triangleCount; t++) {
    const [a, b, c] = [mesh.vertexIndex(3 * t), mesh.vertexIndex(3 * t + 1), mesh.vertexIndex(3 * t + 2)];
    const e1 = [p[3 * b]! - p[3 * a]!, p[3 * b + 1]! - p[3 * a + 1]!, p[3 * b + 2]! - p[3 * a + 2]!];
    const e2 = [p[3 * c]! - p[3 * a]!, p[3 * c + 1]! - p[3 * a + 1]!, p[3 * c + 2]! - p[3 * a + 2]!];
    const n = [e1[1]! * e2[2]! - e1[2]! * e2[1]!, e1[2]! * e2[0]! - e1[0]! * e2[2]!, e1[0]! * e2[1]! - e1[1]! * e2[0]!];
    for (const v of [a, b, c]) for (let k = 0; k < 3; k++) sums[3 * groupOf[v]! + k]! += n[k]!;
  }
  const out = new Float32Array(mesh.vertexCount * 3);
  for (let v = 0; v < mesh.vertexCount; v++) {
    const g = groupOf[v]!;
    const len = Math.hypot(sums[3 * g]!, sums[3 * g + 1]!, sums[3 * g + 2]!) || 1;
    for (let k = 0; k < 3; k++) out[3 * v + k] = sums[3 * g + k]! / len;
  }
  return out;
}
