import type { GLDevice } from '../../gl/device.js';
import { GpuBuffer } from '../../gl/buffer.js';
import { AttributeLocation } from '../../gl/program.js';
import { GpuVertexArray } from '../../gl/vertex-array.js';
import type { Mesh } from '../../scene/mesh.js';

/** A mesh on the GPU: one VAO over its vertex streams and index buffer. */
export interface MeshBuffers {
  readonly vao: GpuVertexArray;
  readonly buffers: readonly GpuBuffer[];
  readonly count: number;
  readonly indexType: GLenum | null;
  readonly epoch: number;
  readonly version: number;
}

/** The vertex streams to upload beside the positions. */
export interface MeshStreams {
  readonly normals?: Float32Array | undefined;
  readonly uvs?: Float32Array | undefined;
  readonly tangents?: Float32Array | undefined;
}

/** Uploads `mesh`'s positions, the given streams and its indices under one VAO. */
export function uploadMesh(device: GLDevice, mesh: Mesh, streams: MeshStreams, label: string): MeshBuffers {
  const { gl } = device;
  const vao = new GpuVertexArray(device, label);
  vao.bind();
  const buffers: GpuBuffer[] = [];
  const stream = (data: Float32Array | undefined, location: number, size: number, name: string) => {
    if (!data) return;
    buffers.push(new GpuBuffer(device, 'vertex', data, `${label} ${name}`));
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
  };
  stream(mesh.positions, AttributeLocation.position, 3, 'positions');
  stream(streams.normals, AttributeLocation.normal, 3, 'normals');
  stream(streams.uvs, AttributeLocation.uv, 2, 'uvs');
  stream(streams.tangents, AttributeLocation.tangent, 4, 'tangents');
  let indexType: GLenum | null = null;
  let count = mesh.vertexCount;
  if (mesh.indices) {
    buffers.push(new GpuBuffer(device, 'index', mesh.indices, `${label} indices`));
    indexType = mesh.indices instanceof Uint32Array ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;
    count = mesh.indices.length;
  }
  gl.bindVertexArray(null);
  return { vao, buffers, count, indexType, epoch: device.epoch, version: mesh.version };
}

/** Binds the VAO and issues the draw call. */
export function drawMeshBuffers(device: GLDevice, entry: MeshBuffers): void {
  const { gl } = device;
  entry.vao.bind();
  if (entry.indexType !== null) gl.drawElements(gl.TRIANGLES, entry.count, entry.indexType, 0);
  else gl.drawArrays(gl.TRIANGLES, 0, entry.count);
  gl.bindVertexArray(null);
}

/** Frees the VAO and buffers. */
export function releaseMeshBuffers(entry: MeshBuffers): void {
  entry.vao.dispose();
  for (const b of entry.buffers) b.dispose();
}

/** Floats per instance of an instanced draw: a model-view matrix and a normal matrix. */
export const INSTANCE_FLOATS = 25;

/**
 * Uploads meshes on first use and again when their version changes or the context
 * was restored. Only the streams a mesh has are uploaded; programs that need fewer
 * (depth passes read positions only) simply leave the others unread.
 */
export class MeshBufferCache {
  private readonly entries = new Map<Mesh, { buffers: MeshBuffers; lastUsed: number }>();
  /** The per-instance matrices of instanced draws, refilled for each. */
  private instances: GpuBuffer | undefined;

  /** `streams` picks the vertex streams of a mesh (the outline cache swaps in welded normals). */
  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
    private readonly streams: (mesh: Mesh) => MeshStreams = (mesh) => mesh,
    private readonly suffix = '',
  ) {}

  /** Buffers for `mesh`, uploading when missing or stale. */
  get(mesh: Mesh): MeshBuffers {
    const cached = this.entries.get(mesh);
    if (
      cached &&
      cached.buffers.epoch === this.device.epoch &&
      cached.buffers.version === mesh.version &&
      cached.buffers.vao.alive
    ) {
      cached.lastUsed = this.clock.frame;
      return cached.buffers;
    }
    if (cached) releaseMeshBuffers(cached.buffers);
    const buffers = uploadMesh(this.device, mesh, this.streams(mesh), `${mesh.name || 'mesh'}${this.suffix}`);
    this.entries.set(mesh, { buffers, lastUsed: this.clock.frame });
    return buffers;
  }

  /** Frees meshes no frame has used since `frame` (shapes removed from the scene, say). */
  evictUnusedSince(frame: number): void {
    for (const [mesh, entry] of this.entries) {
      if (entry.lastUsed < frame) {
        releaseMeshBuffers(entry.buffers);
        this.entries.delete(mesh);
      }
    }
  }

  /** Binds the mesh's VAO and issues its draw call. */
  draw(mesh: Mesh): void {
    drawMeshBuffers(this.device, this.get(mesh));
  }

  /**
   * One draw of `count` instances of `mesh`: `matrices` holds per instance a model-view
   * matrix (16 floats) and a normal matrix (9), read at locations 4–7 and 8–10. The
   * instance streams are switched off again afterwards, so other programs see the
   * mesh's VAO as before.
   */
  drawInstanced(mesh: Mesh, matrices: Float32Array, count: number): void {
    const { gl } = this.device;
    const entry = this.get(mesh);
    if (!this.instances?.alive)
      this.instances = new GpuBuffer(this.device, 'vertex', matrices, `instance matrices${this.suffix}`);
    else this.instances.upload(matrices);
    entry.vao.bind();
    gl.bindBuffer(gl.ARRAY_BUFFER, this.instances.handle);
    const stride = INSTANCE_FLOATS * 4;
    const columns: [number, number, number][] = [
      [4, 4, 0],
      [5, 4, 16],
      [6, 4, 32],
      [7, 4, 48],
      [8, 3, 64],
      [9, 3, 76],
      [10, 3, 88],
    ];
    for (const [location, size, offset] of columns) {
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, size, gl.FLOAT, false, stride, offset);
      gl.vertexAttribDivisor(location, 1);
    }
    if (entry.indexType !== null) gl.drawElementsInstanced(gl.TRIANGLES, entry.count, entry.indexType, 0, count);
    else gl.drawArraysInstanced(gl.TRIANGLES, 0, entry.count, count);
    for (const [location] of columns) {
      gl.vertexAttribDivisor(location, 0);
      gl.disableVertexAttribArray(location);
    }
    gl.bindVertexArray(null);
  }

  /** Frees every uploaded mesh. */
  dispose(): void {
    for (const e of this.entries.values()) releaseMeshBuffers(e.buffers);
    this.entries.clear();
    this.instances?.dispose();
    this.instances = undefined;
  }
}
