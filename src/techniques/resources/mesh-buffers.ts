import type { GLDevice } from '../../gl/device.js';
import { GpuBuffer } from '../../gl/buffer.js';
import { AttributeLocation } from '../../gl/program.js';
import { GpuVertexArray } from '../../gl/vertex-array.js';
import type { Mesh } from '../../scene/mesh.js';
import { SkinLocation } from '../../shaders/chunks/deform-vertex.js';

/**
 * Vertex streams beside the positions, as bits: a program reads some of them, and only
 * those are enabled in the vertex array it draws with (an enabled stream is fetched per
 * vertex whether or not the program reads it).
 */
export const VertexStreams = {
  normals: 1,
  uvs: 2,
  tangents: 4,
  colors: 8,
  all: 15,
  skin: 16,
  outlineNormals: 32,
} as const;

/** A mesh on the GPU: its vertex streams and index buffer, and a VAO per set of streams drawn with. */
export interface MeshBuffers {
  readonly positions: GpuBuffer;
  readonly normals: GpuBuffer | undefined;
  readonly uvs: GpuBuffer | undefined;
  /** Floats per vertex of `uvs`: 2, or 4 where the mesh's second set rides along (`uvStream`). */
  readonly uvComponents: 2 | 4;
  readonly tangents: GpuBuffer | undefined;
  /** Joint indices (uint16) and weights of a skinned mesh, 4 or 8 per vertex each, of which `drawn` are read. */
  readonly skin: { joints: GpuBuffer; weights: GpuBuffer; influences: 4 | 8; drawn: 4 | 8 } | undefined;
  readonly colors: GpuBuffer | undefined;
  /**
   * Bytes per vertex where `positions`, `normals` and `tangents` are one buffer, a vec4
   * each from offset 0 on (a shape's posed copy); undefined where each is a buffer of its own.
   */
  readonly posedStride?: number;
  /** Byte offset of the normals in a posed copy's vertex (default 16); an outline's view reads its outline normals there. */
  readonly posedNormalOffset?: number;
  /**
   * Welded outline normals read at the uv location (`VertexStreams.outlineNormals`): only
   * the source a posing program reads when it poses a shape's outline normals too.
   */
  readonly outlineNormals?: GpuBuffer;
  readonly indices: GpuBuffer | undefined;
  /** Vertex arrays by stream bits (of those the mesh has), made on first use. */
  readonly vaos: Map<number, GpuVertexArray>;
  readonly label: string;
  /** TRIANGLES, LINES or POINTS: what the mesh's indices draw. */
  readonly mode: GLenum;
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
  readonly colors?: Float32Array | undefined;
}

/**
 * The uv stream of a mesh: its uvs, or with a second set (`uvs1`) both interleaved as
 * (u, v, u1, v1), since every other attribute location is taken. Meshes without a
 * second set upload 2 floats per vertex as before.
 */
export function uvStream(mesh: Mesh): Float32Array | undefined {
  const { uvs, uvs1: second } = mesh;
  if (!uvs || !second) return uvs;
  const both = new Float32Array(uvs.length * 2);
  for (let v = 0; v < uvs.length / 2; v++) {
    both[4 * v] = uvs[2 * v]!;
    both[4 * v + 1] = uvs[2 * v + 1]!;
    both[4 * v + 2] = second[2 * v]!;
    both[4 * v + 3] = second[2 * v + 1]!;
  }
  return both;
}

/** Uploads `mesh`'s positions, the given streams and its indices; vertex arrays are made as draws ask. */
export function uploadMesh(device: GLDevice, mesh: Mesh, streams: MeshStreams, label: string): MeshBuffers {
  const { gl } = device;
  const buffer = (data: Float32Array | undefined, name: string) =>
    data ? new GpuBuffer(device, 'vertex', data, `${label} ${name}`) : undefined;
  // An index buffer binds to a VAO; none may be bound while it is created.
  gl.bindVertexArray(null);
  const indices = mesh.indices ? new GpuBuffer(device, 'index', mesh.indices, `${label} indices`) : undefined;
  return {
    positions: buffer(mesh.positions, 'positions')!,
    normals: buffer(streams.normals, 'normals'),
    uvs: buffer(streams.uvs, 'uvs'),
    uvComponents: streams.uvs && streams.uvs.length === 4 * mesh.vertexCount ? 4 : 2,
    tangents: buffer(streams.tangents, 'tangents'),
    skin: mesh.skin && {
      joints: new GpuBuffer(device, 'vertex', mesh.skin.joints, `${label} joints`),
      weights: new GpuBuffer(device, 'vertex', mesh.skin.weights, `${label} weights`),
      influences: mesh.skin.influences,
      drawn: mesh.skin.drawnInfluences,
    },
    colors: buffer(streams.colors, 'colors'),
    indices,
    vaos: new Map(),
    label,
    mode: mesh.primitive === 'lines' ? gl.LINES : mesh.primitive === 'points' ? gl.POINTS : gl.TRIANGLES,
    indexType: mesh.indices ? (mesh.indices instanceof Uint32Array ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT) : null,
    count: mesh.indices ? mesh.indices.length : mesh.vertexCount,
    epoch: device.epoch,
    version: mesh.version,
  };
}

/** The VAO of `entry` enabling positions and the streams of `streams` the mesh has. */
export function meshVertexArray(device: GLDevice, entry: MeshBuffers, streams: number): GpuVertexArray {
  const { gl } = device;
  const bits =
    (entry.normals ? streams & VertexStreams.normals : 0) |
    (entry.uvs ? streams & VertexStreams.uvs : 0) |
    (entry.tangents ? streams & VertexStreams.tangents : 0) |
    (entry.colors ? streams & VertexStreams.colors : 0) |
    (entry.skin ? streams & VertexStreams.skin : 0) |
    (entry.outlineNormals ? streams & VertexStreams.outlineNormals : 0);
  const cached = entry.vaos.get(bits);
  if (cached) return cached;
  const vao = new GpuVertexArray(device, `${entry.label} (streams ${bits})`);
  vao.bind();
  const stream = (buffer: GpuBuffer | undefined, location: number, size: number, stride = 0, offset = 0) => {
    if (!buffer) return;
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer.handle);
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, size, gl.FLOAT, false, stride, offset);
  };
  const posed = entry.posedStride ?? 0;
  stream(entry.positions, AttributeLocation.position, 3, posed);
  if (bits & VertexStreams.normals)
    stream(entry.normals, AttributeLocation.normal, 3, posed, posed && (entry.posedNormalOffset ?? 16));
  if (bits & VertexStreams.uvs) stream(entry.uvs, AttributeLocation.uv, entry.uvComponents);
  if (bits & VertexStreams.tangents) stream(entry.tangents, AttributeLocation.tangent, 4, posed, posed && 32);
  if (bits & VertexStreams.colors) stream(entry.colors, AttributeLocation.vertexColor, 4);
  if (bits & VertexStreams.outlineNormals) stream(entry.outlineNormals, AttributeLocation.uv, 3);
  if (bits & VertexStreams.skin) skinStreams(gl, entry.skin!);
  if (entry.indices) gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, entry.indices.handle);
  gl.bindVertexArray(null);
  entry.vaos.set(bits, vao);
  return vao;
}

/**
 * Joints (uint16, read as floats) and weights at the skin locations; 8 influences take
 * two of each, 8 of which only 4 weigh (`drawn`) the first set alone.
 */
function skinStreams(gl: WebGL2RenderingContext, skin: NonNullable<MeshBuffers['skin']>): void {
  const sets = skin.drawn / 4;
  for (let set = 0; set < sets; set++) {
    const [joints, weights] =
      set === 0 ? [SkinLocation.joints0, SkinLocation.weights0] : [SkinLocation.joints1, SkinLocation.weights1];
    gl.bindBuffer(gl.ARRAY_BUFFER, skin.joints.handle);
    gl.enableVertexAttribArray(joints);
    gl.vertexAttribPointer(joints, 4, gl.UNSIGNED_SHORT, false, 2 * skin.influences, 8 * set);
    gl.bindBuffer(gl.ARRAY_BUFFER, skin.weights.handle);
    gl.enableVertexAttribArray(weights);
    gl.vertexAttribPointer(weights, 4, gl.FLOAT, false, 4 * skin.influences, 16 * set);
  }
}

/**
 * Binds the VAO of `streams` and issues the draw call, with the face culling of the
 * state in effect (see `StateCache.popKeepingCull`). The VAO stays bound, so a run of
 * mesh draws binds one VAO per draw and unbinds none: code that draws without a VAO of
 * its own binds null first, and index buffers are uploaded with none bound (GpuBuffer).
 */
export function drawMeshBuffers(device: GLDevice, entry: MeshBuffers, streams: number = VertexStreams.all): void {
  const { gl } = device;
  device.state.flush();
  meshVertexArray(device, entry, streams).bind();
  if (entry.indexType !== null) gl.drawElements(entry.mode, entry.count, entry.indexType, 0);
  else gl.drawArrays(entry.mode, 0, entry.count);
}

/**
 * One mesh draw as a recorded draw list keeps it: the vertex array and call of a mesh's
 * buffers, drawn again by {@link MeshBufferCache.drawRecorded} without looking the mesh up.
 */
export interface RecordedMeshDraw {
  /** The mesh. */
  readonly mesh: Mesh;
  /** Its buffers when the draw was recorded. */
  readonly buffers: MeshBuffers;
  /** The cache's entry of those buffers, stamped when the draw is replayed so that they are not evicted. */
  readonly entry: { lastUsed: number };
  /** The vertex array of the streams drawn with. */
  readonly vao: GpuVertexArray;
}

/** Frees the VAOs and buffers. */
export function releaseMeshBuffers(entry: MeshBuffers): void {
  for (const vao of entry.vaos.values()) vao.dispose();
  for (const b of [entry.positions, entry.normals, entry.uvs, entry.tangents, entry.colors, entry.indices])
    b?.dispose();
  entry.skin?.joints.dispose();
  entry.skin?.weights.dispose();
}

/** Floats per instance of an instanced draw: a model-view matrix and a normal matrix. */
export const INSTANCE_FLOATS = 25;

/**
 * Uploads meshes on first use and again when their version changes or the context
 * was restored. Only the streams a mesh has are uploaded, and a draw enables only the
 * streams its program reads (depth passes read positions only).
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
      cached.buffers.positions.alive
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

  /** Binds the mesh's VAO of `streams` (the streams the program reads; default all it has) and issues its draw call. */
  draw(mesh: Mesh, streams: number = VertexStreams.all): void {
    drawMeshBuffers(this.device, this.get(mesh), streams);
  }

  /** `draw`, kept for {@link drawRecorded}: it draws the same again while the buffers stand. */
  recordDraw(mesh: Mesh, streams: number = VertexStreams.all): RecordedMeshDraw {
    const buffers = this.get(mesh);
    drawMeshBuffers(this.device, buffers, streams);
    return { mesh, buffers, entry: this.entries.get(mesh)!, vao: meshVertexArray(this.device, buffers, streams) };
  }

  /**
   * Binds the VAO of a draw `recordDraw` returned and issues its call, with the face
   * culling GL holds (the caller sent it); false, drawing nothing, when the mesh was
   * edited, re-uploaded or evicted since, or the context was lost.
   */
  drawRecorded(draw: RecordedMeshDraw): boolean {
    const { buffers, vao } = draw;
    if (!vao.alive || buffers.version !== draw.mesh.version) return false;
    draw.entry.lastUsed = this.clock.frame;
    const { gl } = this.device;
    gl.bindVertexArray(vao.handle);
    if (buffers.indexType !== null) gl.drawElements(buffers.mode, buffers.count, buffers.indexType, 0);
    else gl.drawArrays(buffers.mode, 0, buffers.count);
    return true;
  }

  /**
   * One draw of `count` instances of `mesh`: `matrices` holds per instance a model-view
   * matrix (16 floats) and a normal matrix (9), read at locations 4–7 and 8–10. The
   * instance streams are switched off again afterwards, so other programs see the
   * mesh's VAO as before.
   */
  drawInstanced(mesh: Mesh, matrices: Float32Array, count: number, streams: number = VertexStreams.all): void {
    const { gl } = this.device;
    const entry = this.get(mesh);
    const vao = meshVertexArray(this.device, entry, streams);
    if (!this.instances?.alive)
      this.instances = new GpuBuffer(this.device, 'vertex', matrices, `instance matrices${this.suffix}`);
    else this.instances.upload(matrices);
    this.device.state.flush();
    vao.bind();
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
    if (entry.indexType !== null) gl.drawElementsInstanced(entry.mode, entry.count, entry.indexType, 0, count);
    else gl.drawArraysInstanced(entry.mode, 0, entry.count, count);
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
