import type { GLDevice } from '../gl/device.js';
import { GpuBuffer } from '../gl/buffer.js';
import { AttributeLocation } from '../gl/program.js';
import { GpuVertexArray } from '../gl/vertex-array.js';
import type { Mesh } from '../scene/mesh.js';

/** A mesh on the GPU: one VAO over its vertex streams and index buffer. */
export interface MeshBuffers {
  readonly vao: GpuVertexArray;
  readonly buffers: readonly GpuBuffer[];
  readonly count: number;
  readonly indexType: GLenum | null;
  readonly epoch: number;
  readonly version: number;
}

/**
 * Uploads meshes on first use and again when their version changes or the context
 * was restored. Only the streams a mesh has are uploaded; programs that need fewer
 * (depth passes read positions only) simply leave the others unread.
 */
export class MeshBufferCache {
  private readonly entries = new Map<Mesh, MeshBuffers>();

  constructor(private readonly device: GLDevice) {}

  /** Buffers for `mesh`, uploading when missing or stale. */
  get(mesh: Mesh): MeshBuffers {
    const cached = this.entries.get(mesh);
    if (cached && cached.epoch === this.device.epoch && cached.version === mesh.version && cached.vao.alive) return cached;
    if (cached) release(cached);
    const entry = this.upload(mesh);
    this.entries.set(mesh, entry);
    return entry;
  }

  /** Binds the mesh's VAO and issues its draw call. */
  draw(mesh: Mesh): void {
    const entry = this.get(mesh);
    const { gl } = this.device;
    entry.vao.bind();
    if (entry.indexType !== null) gl.drawElements(gl.TRIANGLES, entry.count, entry.indexType, 0);
    else gl.drawArrays(gl.TRIANGLES, 0, entry.count);
    gl.bindVertexArray(null);
  }

  /** Frees every uploaded mesh. */
  dispose(): void {
    for (const e of this.entries.values()) release(e);
    this.entries.clear();
  }

  private upload(mesh: Mesh): MeshBuffers {
    const { gl } = this.device;
    const label = mesh.name || 'mesh';
    const vao = new GpuVertexArray(this.device, label);
    vao.bind();
    const buffers: GpuBuffer[] = [];
    const stream = (data: Float32Array | undefined, location: number, size: number, name: string) => {
      if (!data) return;
      const buffer = new GpuBuffer(this.device, 'vertex', data, `${label} ${name}`);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
      buffers.push(buffer);
    };
    stream(mesh.positions, AttributeLocation.position, 3, 'positions');
    stream(mesh.normals, AttributeLocation.normal, 3, 'normals');
    stream(mesh.uvs, AttributeLocation.uv, 2, 'uvs');
    stream(mesh.tangents, AttributeLocation.tangent, 4, 'tangents');
    let indexType: GLenum | null = null;
    let count = mesh.vertexCount;
    if (mesh.indices) {
      buffers.push(new GpuBuffer(this.device, 'index', mesh.indices, `${label} indices`));
      indexType = mesh.indices instanceof Uint32Array ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;
      count = mesh.indices.length;
    }
    gl.bindVertexArray(null);
    return { vao, buffers, count, indexType, epoch: this.device.epoch, version: mesh.version };
  }
}

function release(entry: MeshBuffers): void {
  entry.vao.dispose();
  for (const b of entry.buffers) b.dispose();
}
