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
import type { Shape } from '../../scene/shape.js';
import { cpuPose, poseKey } from '../resources/cpu-pose.js';

/** Floats per edge instance: A, B, face normal 1, face normal 2 (zero for an open border). */
export const EDGE_FLOATS = 12;

/** Vertices per edge instance: two triangles of the quad, picked by gl_VertexID. */
export const EDGE_QUAD_VERTICES = 6;

/** Unit face normals of `mesh`'s triangles at `positions` (NaN for a triangle without area). */
function faceNormals(
  mesh: Mesh,
  p: ArrayLike<number>,
  out: Float64Array = new Float64Array(mesh.triangleCount * 3),
): Float64Array {
  for (let t = 0; t < mesh.triangleCount; t++) {
    const a = mesh.vertexIndex(3 * t),
      b = mesh.vertexIndex(3 * t + 1),
      c = mesh.vertexIndex(3 * t + 2);
    const e1 = [p[3 * b]! - p[3 * a]!, p[3 * b + 1]! - p[3 * a + 1]!, p[3 * b + 2]! - p[3 * a + 2]!];
    const e2 = [p[3 * c]! - p[3 * a]!, p[3 * c + 1]! - p[3 * a + 1]!, p[3 * c + 2]! - p[3 * a + 2]!];
    const n = [e1[1]! * e2[2]! - e1[2]! * e2[1]!, e1[2]! * e2[0]! - e1[0]! * e2[2]!, e1[0]! * e2[1]! - e1[1]! * e2[0]!];
    const length = Math.hypot(n[0]!, n[1]!, n[2]!);
    // A triangle without area (a pole of a UV sphere) has no facing: it takes no part in the adjacency.
    for (let k = 0; k < 3; k++) out[3 * t + k] = length > 0 ? n[k]! / length : NaN;
  }
  return out;
}

/** The edges of a mesh's welded adjacency: the two ends (vertex indices) and the one or two faces of each. */
interface EdgeTopology {
  readonly from: Uint32Array;
  readonly to: Uint32Array;
  readonly face1: Uint32Array;
  /** The second face, −1 for an open border (one face, or more than two). */
  readonly face2: Int32Array;
}

/**
 * The edges that can be drawn; with `keepFlat` false those between coplanar faces (as
 * `faces` stand) are left out, which only a mesh that never deforms may do.
 */
function edgeTopology(mesh: Mesh, faces: Float64Array, keepFlat: boolean): EdgeTopology {
  const weld = mesh.weldedIndices();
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
  const kept: { from: number; to: number; t1: number; t2: number }[] = [];
  for (const { from, to, triangles } of edges.values()) {
    const [t1, t2] = triangles as [number, number | undefined];
    // Two faces: an edge of a 2-manifold. One face, or more than two: a border, always drawn.
    const manifold = triangles.length === 2;
    if (manifold && !keepFlat) {
      let dot = 0;
      for (let k = 0; k < 3; k++) dot += faces[3 * t1 + k]! * faces[3 * t2! + k]!;
      if (dot > 1 - 1e-9) continue;
    }
    kept.push({ from, to, t1, t2: manifold ? t2! : -1 });
  }
  return {
    from: Uint32Array.from(kept, (e) => e.from),
    to: Uint32Array.from(kept, (e) => e.to),
    face1: Uint32Array.from(kept, (e) => e.t1),
    face2: Int32Array.from(kept, (e) => e.t2),
  };
}

/** Instance data of `edges` at `positions` with face normals `faces`. */
function edgeInstances(
  edges: EdgeTopology,
  p: ArrayLike<number>,
  faces: Float64Array,
  out: Float32Array = new Float32Array(edges.from.length * EDGE_FLOATS),
): Float32Array {
  for (let e = 0; e < edges.from.length; e++) {
    const o = e * EDGE_FLOATS,
      from = edges.from[e]!,
      to = edges.to[e]!,
      t1 = edges.face1[e]!,
      t2 = edges.face2[e]!;
    for (let k = 0; k < 3; k++) {
      out[o + k] = p[3 * from + k]!;
      out[o + 3 + k] = p[3 * to + k]!;
      // A face that lost its area in this pose faces nowhere: zero, which draws the edge as a border.
      out[o + 6 + k] = faces[3 * t1 + k]! || 0;
      out[o + 9 + k] = t2 < 0 ? 0 : faces[3 * t2 + k]! || 0;
    }
  }
  return out;
}

/** The drawable edges of `mesh` as instance data, and how many there are. */
export function meshEdges(mesh: Mesh): { data: Float32Array; count: number; open: number } {
  const faces = faceNormals(mesh, mesh.positions);
  const edges = edgeTopology(mesh, faces, false);
  const open = edges.face2.reduce((n, t) => n + (t < 0 ? 1 : 0), 0);
  return { data: edgeInstances(edges, mesh.positions, faces), count: edges.from.length, open };
}

/** The edges of a deforming shape, kept with the arrays its poses are written into. */
interface PosedEdges {
  readonly edges: EdgeTopology;
  readonly faces: Float64Array;
  readonly data: Float32Array;
}

interface EdgeEntry {
  /** The mesh the edges were made of: a shape given another mesh at the same version needs new ones. */
  readonly mesh: Mesh;
  readonly vao: GpuVertexArray;
  readonly buffer: GpuBuffer;
  readonly count: number;
  readonly epoch: number;
  readonly version: number;
  lastUsed: number;
  /** A deforming shape's edges, and the pose they were last written for. */
  posed?: PosedEdges & { pose: string };
}

/**
 * Edge instance buffers of the meshes that need them, remade when a mesh changes. A
 * deforming shape has its own, rewritten from its pose computed on the CPU whenever
 * the pose changes: the edge quads need both faces' normals of the posed mesh, which the
 * vertex stage of one edge instance cannot compute from per-vertex skin attributes.
 */
export class EdgeGeometryCache {
  private readonly entries = new Map<Mesh | Shape, EdgeEntry>();

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {}

  /** Draws the edge quads of `shape` as posed (instanced); returns how many edges were sent. */
  draw(shape: Shape): number {
    const entry = shape.deforms ? this.getPosed(shape) : this.get(shape.geometry);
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
    const { data, count } = meshEdges(mesh);
    const entry = this.upload(mesh, data, count, mesh.version);
    this.entries.set(mesh, entry);
    return entry;
  }

  /** A deforming shape's edges at its current pose; all edges kept, as faces flat at rest may bend. */
  private getPosed(shape: Shape): EdgeEntry {
    const mesh = shape.geometry;
    const pose = poseKey(shape);
    let entry = this.entries.get(shape);
    if (entry?.posed?.pose === pose && entry.epoch === this.device.epoch && entry.vao.alive) {
      entry.lastUsed = this.clock.frame;
      return entry;
    }
    const { positions } = cpuPose(shape);
    const fresh =
      !entry ||
      entry.mesh !== mesh ||
      entry.epoch !== this.device.epoch ||
      !entry.vao.alive ||
      entry.version !== mesh.version;
    if (fresh) {
      if (entry) this.release(entry);
      const faces = faceNormals(mesh, positions);
      const edges = edgeTopology(mesh, faceNormals(mesh, mesh.positions), true);
      const data = edgeInstances(edges, positions, faces);
      entry = this.upload(mesh, data, edges.from.length, mesh.version);
      entry.posed = { edges, faces, data, pose };
      this.entries.set(shape, entry);
      return entry;
    }
    const posed = entry!.posed!;
    faceNormals(mesh, positions, posed.faces);
    edgeInstances(posed.edges, positions, posed.faces, posed.data);
    entry!.buffer.upload(posed.data);
    posed.pose = pose;
    entry!.lastUsed = this.clock.frame;
    return entry!;
  }

  private upload(mesh: Mesh, data: Float32Array, count: number, version: number): EdgeEntry {
    const { gl } = this.device;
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
    return { mesh, vao, buffer, count, epoch: this.device.epoch, version, lastUsed: this.clock.frame };
  }

  /** Frees meshes no frame has used since `frame`. */
  evictUnusedSince(frame: number): void {
    for (const [owner, entry] of this.entries) {
      if (entry.lastUsed < frame) {
        this.release(entry);
        this.entries.delete(owner);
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
