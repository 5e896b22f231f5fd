/**
 * Edge geometry for TextureEdges and Halo: every edge of a mesh's welded
 * adjacency that can ever be drawn — a crease, an open border, or a potential
 * silhouette — as one instance of (end A, end B, normal of face 1, normal of face 2).
 * Edges inside a plane (the diagonals of a quad) are left out: they are never a crease
 * and never a silhouette. The vertex program expands each instance into a screen-space
 * quad and decides per frame, from the two face normals, whether it is shown. One GPU
 * buffer per mesh, made only for meshes under an effect that draws edges.
 */
import type { GLDevice } from '../../gl/device.js';
import { GpuBuffer } from '../../gl/buffer.js';
import { GpuVertexArray } from '../../gl/vertex-array.js';
import type { Mesh } from '../../scene/mesh.js';

/** Floats per edge instance: A, B, face normal 1, face normal 2 (zero for an open border). */
export const EDGE_FLOATS = 12;

/** Vertices per edge instance: two triangles of the quad, picked by gl_VertexID. */
export const EDGE_QUAD_VERTICES = 6;

/** The drawable edges of `mesh` as instance data, and how many there are. */
export function meshEdges(mesh: Mesh): { data: Float32Array; count: number; open: number } {
  const weld = mesh.weldedIndices();
  const p = mesh.positions;
  const faces = new Float64Array(mesh.triangleCount * 3);
  for (let t = 0; t < mesh.triangleCount; t++) {
    const a = mesh.vertexIndex(3 * t),
      b = mesh.vertexIndex(3 * t + 1),
      c = mesh.vertexIndex(3 * t + 2);
    const e1 = [p[3 * b]! - p[3 * a]!, p[3 * b + 1]! - p[3 * a + 1]!, p[3 * b + 2]! - p[3 * a + 2]!];
    const e2 = [p[3 * c]! - p[3 * a]!, p[3 * c + 1]! - p[3 * a + 1]!, p[3 * c + 2]! - p[3 * a + 2]!];
    const n = [e1[1]! * e2[2]! - e1[2]! * e2[1]!, e1[2]! * e2[0]! - e1[0]! * e2[2]!, e1[0]! * e2[1]! - e1[1]! * e2[0]!];
    const length = Math.hypot(n[0]!, n[1]!, n[2]!);
    // A triangle without area (a pole of a UV sphere) has no facing: it takes no part in the adjacency.
    for (let k = 0; k < 3; k++) faces[3 * t + k] = length > 0 ? n[k]! / length : NaN;
  }
  // Per welded edge: its first vertex pair and the triangles that share it.
  const edges = new Map<string, { from: number; to: number; triangles: number[] }>();
  for (let t = 0; t < mesh.triangleCount; t++) {
    if (Number.isNaN(faces[3 * t]!)) continue;
    for (let k = 0; k < 3; k++) {
      const from = mesh.vertexIndex(3 * t + k),
        to = mesh.vertexIndex(3 * t + ((k + 1) % 3));
      const a = weld[from]!,
        b = weld[to]!;
      if (a === b) continue;
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      const entry = edges.get(key);
      if (entry) entry.triangles.push(t);
      else edges.set(key, { from, to, triangles: [t] });
    }
  }
  const out: number[] = [];
  let open = 0;
  for (const { from, to, triangles } of edges.values()) {
    const [t1, t2] = triangles;
    // Two faces: an edge of a 2-manifold. One face, or more than two: a border, always drawn.
    const manifold = triangles.length === 2;
    const n1 = [faces[3 * t1!]!, faces[3 * t1! + 1]!, faces[3 * t1! + 2]!];
    const n2 = manifold ? [faces[3 * t2!]!, faces[3 * t2! + 1]!, faces[3 * t2! + 2]!] : [0, 0, 0];
    if (manifold && n1[0]! * n2[0]! + n1[1]! * n2[1]! + n1[2]! * n2[2]! > 1 - 1e-9) continue;
    if (!manifold) open++;
    out.push(
      p[3 * from]!,
      p[3 * from + 1]!,
      p[3 * from + 2]!,
      p[3 * to]!,
      p[3 * to + 1]!,
      p[3 * to + 2]!,
      ...n1,
      ...n2,
    );
  }
  return { data: Float32Array.from(out), count: out.length / EDGE_FLOATS, open };
}

interface EdgeEntry {
  readonly vao: GpuVertexArray;
  readonly buffer: GpuBuffer;
  readonly count: number;
  readonly epoch: number;
  readonly version: number;
  lastUsed: number;
}

/** Edge instance buffers of the meshes that need them, remade when a mesh changes. */
export class EdgeGeometryCache {
  private readonly entries = new Map<Mesh, EdgeEntry>();

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {}

  /** Draws the edge quads of `mesh` (instanced); returns how many edges were sent. */
  draw(mesh: Mesh): number {
    const entry = this.get(mesh);
    if (entry.count === 0) return 0;
    const { gl } = this.device;
    this.device.state.flush();
    entry.vao.bind();
    gl.drawArraysInstanced(gl.TRIANGLES, 0, EDGE_QUAD_VERTICES, entry.count);
    gl.bindVertexArray(null);
    return entry.count;
  }

  private get(mesh: Mesh): EdgeEntry {
    const cached = this.entries.get(mesh);
    if (cached && cached.epoch === this.device.epoch && cached.version === mesh.version && cached.vao.alive) {
      cached.lastUsed = this.clock.frame;
      return cached;
    }
    if (cached) this.release(cached);
    const { gl } = this.device;
    const { data, count } = meshEdges(mesh);
    const label = `${mesh.name || 'mesh'} edges`;
    const vao = new GpuVertexArray(this.device, label);
    vao.bind();
    const buffer = new GpuBuffer(this.device, 'vertex', data, label);
    const stride = EDGE_FLOATS * 4;
    for (let location = 0; location < 4; location++) {
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, stride, location * 12);
      gl.vertexAttribDivisor(location, 1);
    }
    gl.bindVertexArray(null);
    const entry = { vao, buffer, count, epoch: this.device.epoch, version: mesh.version, lastUsed: this.clock.frame };
    this.entries.set(mesh, entry);
    return entry;
  }

  /** Frees meshes no frame has used since `frame`. */
  evictUnusedSince(frame: number): void {
    for (const [mesh, entry] of this.entries) {
      if (entry.lastUsed < frame) {
        this.release(entry);
        this.entries.delete(mesh);
      }
    }
  }

  /** Frees every buffer. */
  dispose(): void {
    for (const e of this.entries.values()) this.release(e);
    this.entries.clear();
  }

  private release(entry: EdgeEntry): void {
    entry.vao.dispose();
    entry.buffer.dispose();
  }
}
