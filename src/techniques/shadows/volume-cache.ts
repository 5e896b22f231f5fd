/**
 * Shadow volumes on the GPU, kept while the caster's mesh and the light's position in
 * the caster's object space are unchanged — a static light and caster build their
 * volume once, however the camera moves. A deforming caster (skin, morph targets) has
 * volumes of its own, rebuilt from its pose computed on the CPU whenever the pose
 * changed: the silhouette towards the light is an edge property of the posed triangles,
 * which no vertex stage sees.
 */
import { GpuBuffer } from '../../gl/buffer.js';
import type { GLDevice } from '../../gl/device.js';
import { AttributeLocation } from '../../gl/program.js';
import { GpuVertexArray } from '../../gl/vertex-array.js';
import type { Mesh } from '../../scene/mesh.js';
import type { Shape } from '../../scene/shape.js';
import { cpuPose, poseKey } from '../resources/cpu-pose.js';
import { shadowVolume } from './volume-geometry.js';

interface Entry {
  readonly vao: GpuVertexArray;
  readonly buffer: GpuBuffer;
  vertexCount: number;
  readonly version: number;
  /** A deforming caster's pose the volume was built for. */
  pose: string | undefined;
  lastUsed: number;
}

/** Volumes by caster mesh (by shape for deforming casters) and object-space light. */
export class ShadowVolumeCache {
  private readonly entries = new Map<Mesh | Shape, Map<string, Entry>>();
  /** Volumes built since the renderer was made. */
  builds = 0;

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {}

  /** Draws the volume of `shape` as posed for the object-space `light` (w = 1 point, w = 0 direction); returns its triangle count. */
  draw(shape: Shape, light: readonly [number, number, number, number]): number {
    const mesh = shape.geometry;
    const owner = shape.deforms ? shape : mesh;
    const key = light.join(',');
    let byLight = this.entries.get(owner);
    if (!byLight) this.entries.set(owner, (byLight = new Map()));
    let entry = byLight.get(key);
    if (entry && (entry.version !== mesh.version || !entry.vao.alive)) {
      release(entry);
      byLight.delete(key);
      entry = undefined;
    }
    const pose = shape.deforms ? poseKey(shape) : undefined;
    if (entry && entry.pose !== pose) {
      const positions = shadowVolume(mesh, light, cpuPose(shape).positions);
      entry.buffer.upload(positions);
      entry.vertexCount = positions.length / 4;
      entry.pose = pose;
      this.builds++;
    }
    if (!entry) {
      const positions = shadowVolume(mesh, light, shape.deforms ? cpuPose(shape).positions : mesh.positions);
      const { gl } = this.device;
      const vao = new GpuVertexArray(this.device, `${mesh.name || 'mesh'} shadow volume`);
      vao.bind();
      const buffer = new GpuBuffer(this.device, 'vertex', positions, `${mesh.name || 'mesh'} shadow volume`);
      gl.enableVertexAttribArray(AttributeLocation.position);
      gl.vertexAttribPointer(AttributeLocation.position, 4, gl.FLOAT, false, 0, 0);
      gl.bindVertexArray(null);
      entry = {
        vao,
        buffer,
        vertexCount: positions.length / 4,
        version: mesh.version,
        pose,
        lastUsed: this.clock.frame,
      };
      byLight.set(key, entry);
      this.builds++;
    }
    entry.lastUsed = this.clock.frame;
    if (entry.vertexCount > 0) {
      const { gl } = this.device;
      this.device.state.flush();
      entry.vao.bind();
      gl.drawArrays(gl.TRIANGLES, 0, entry.vertexCount);
      gl.bindVertexArray(null);
    }
    return entry.vertexCount / 3;
  }

  /** Frees volumes no frame has used since `frame`. */
  evictUnusedSince(frame: number): void {
    for (const [owner, byLight] of this.entries) {
      for (const [key, entry] of byLight) {
        if (entry.lastUsed < frame) {
          release(entry);
          byLight.delete(key);
        }
      }
      if (byLight.size === 0) this.entries.delete(owner);
    }
  }

  /** Frees every volume. */
  dispose(): void {
    for (const byLight of this.entries.values()) for (const e of byLight.values()) release(e);
    this.entries.clear();
  }
}

function release(entry: Entry): void {
  entry.vao.dispose();
  entry.buffer.dispose();
}
