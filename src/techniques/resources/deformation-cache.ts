/**
 * The GPU side of deformation: per skeleton a float texture of its joint matrices
 * (refreshed when a joint moved), per mesh a float texture of its morph deltas, and
 * for one draw the features its program needs and the uniforms and textures it reads.
 * Nothing exists for shapes that do not deform.
 */
import type { GLDevice } from '../../gl/device.js';
import type { GpuProgram } from '../../gl/program.js';
import { GpuTexture } from '../../gl/texture.js';
import { GeometryError } from '../../scene/errors.js';
import type { Mesh } from '../../scene/mesh.js';
import type { Shape } from '../../scene/shape.js';
import type { Skeleton } from '../../scene/skeleton.js';
import { type DeformFeatures, morphTangentKind } from '../../shaders/chunks/deform-vertex.js';
import { VertexStreams } from './mesh-buffers.js';

/** Texels per row of a morph-delta texture (2048 is the least MAX_TEXTURE_SIZE WebGL2 allows). */
const MORPH_TEXTURE_WIDTH = 2048;

interface Entry<T> {
  readonly texture: GpuTexture;
  version: number;
  lastUsed: number;
  readonly key: T;
}

/**
 * Runs `upload` and rebinds the 2D texture it found on the active unit: a draw may
 * have bound its own textures to units already, and uploads bind theirs.
 */
function keepingBinding<T>(gl: WebGL2RenderingContext, upload: () => T): T {
  const bound = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
  try {
    return upload();
  } finally {
    gl.bindTexture(gl.TEXTURE_2D, bound);
  }
}

/** Per mesh, its features posed by a skeleton and without one: one object each, so a draw allocates none. */
const featuresOfMesh = new WeakMap<
  Mesh,
  { skinned: DeformFeatures | undefined; unskinned: DeformFeatures | undefined }
>();

/** The features of `shape`'s draw, or undefined when it does not deform (then its programs have none). */
export function deformFeaturesOf(shape: Shape): DeformFeatures | undefined {
  if (!shape.deforms) return undefined;
  const mesh = shape.geometry;
  let cached = featuresOfMesh.get(mesh);
  if (!cached) {
    const targets = mesh.morphTargets;
    const morph = {
      morphTargets: targets.length,
      morphNormals: targets.some((t) => t.normals !== undefined),
      morphTangents: targets.some((t) => t.tangents !== undefined),
    };
    cached = {
      skinned: mesh.skin ? { ...morph, skinInfluences: mesh.skin.influences } : undefined,
      unskinned: targets.length > 0 ? { ...morph, skinInfluences: 0 } : undefined,
    };
    featuresOfMesh.set(mesh, cached);
  }
  return shape.skeleton && cached.skinned ? cached.skinned : cached.unskinned;
}

/** Joint-matrix and morph-delta textures of one renderer. */
export class DeformationCache {
  private readonly joints = new Map<Skeleton, Entry<Skeleton>>();
  private readonly morphs = new Map<Mesh, Entry<Mesh>>();
  /** float32 scratch of one skeleton's matrices. */
  private scratch = new Float32Array(0);
  /** The morph weights padded to whole vec4s. */
  private weights = new Float32Array(0);

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {}

  /**
   * Sets the deformation uniforms and textures of `shape` on `program` (drawn with
   * `features`, from `deformFeaturesOf`); returns the vertex streams to enable besides
   * the program's others (the skin's).
   */
  bind(program: GpuProgram, shape: Shape, features: DeformFeatures | undefined): number {
    if (!features) return 0;
    const mesh = shape.geometry;
    if (features.morphTargets > 0) {
      program.setTexture('uMorphDeltas', this.morphTexture(mesh, features).handle);
      program.setOne('uMorphVertexCount', mesh.vertexCount);
      const weights = shape.currentMorphWeights;
      const padded = 4 * Math.ceil(weights.length / 4);
      if (this.weights.length !== padded) this.weights = new Float32Array(padded);
      this.weights.fill(0);
      this.weights.set(weights);
      program.setOne('uMorphWeights', this.weights);
    }
    if (features.skinInfluences === 0) return 0;
    program.setTexture('uJointMatrices', this.jointTexture(shape.skeleton!).handle);
    return VertexStreams.skin;
  }

  private jointTexture(skeleton: Skeleton): GpuTexture {
    const entry = this.joints.get(skeleton);
    if (entry?.texture.alive && entry.version === skeleton.version) {
      entry.lastUsed = this.clock.frame;
      return entry.texture;
    }
    return keepingBinding(this.device.gl, () => this.refreshJoints(skeleton));
  }

  private refreshJoints(skeleton: Skeleton): GpuTexture {
    const { gl } = this.device;
    let entry = this.joints.get(skeleton);
    if (entry && !entry.texture.alive) {
      this.joints.delete(skeleton);
      entry = undefined;
    }
    const n = skeleton.joints.length;
    if (n > this.device.capabilities.maxTextureSize)
      throw new GeometryError(
        `${skeleton.label()}: has ${n} joints; this context's textures hold at most ${this.device.capabilities.maxTextureSize}`,
      );
    if (!entry) {
      const texture = new GpuTexture(this.device, {
        width: 4,
        height: n,
        format: 'rgba32f',
        filter: 'nearest',
        label: `${skeleton.label()} joint matrices`,
      });
      entry = { texture, version: -1, lastUsed: 0, key: skeleton };
      this.joints.set(skeleton, entry);
    }
    entry.lastUsed = this.clock.frame;
    if (entry.version !== skeleton.version) {
      if (this.scratch.length !== 16 * n) this.scratch = new Float32Array(16 * n);
      this.scratch.set(skeleton.jointMatrices());
      gl.bindTexture(gl.TEXTURE_2D, entry.texture.handle);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, 4, n, gl.RGBA, gl.FLOAT, this.scratch);
      gl.bindTexture(gl.TEXTURE_2D, null);
      entry.version = skeleton.version;
    }
    return entry.texture;
  }

  private morphTexture(mesh: Mesh, features: DeformFeatures): GpuTexture {
    const entry = this.morphs.get(mesh);
    if (entry?.texture.alive && entry.version === mesh.version) {
      entry.lastUsed = this.clock.frame;
      return entry.texture;
    }
    return keepingBinding(this.device.gl, () => this.uploadMorphs(mesh, features));
  }

  private uploadMorphs(mesh: Mesh, features: DeformFeatures): GpuTexture {
    let entry = this.morphs.get(mesh);
    if (entry && (!entry.texture.alive || entry.version !== mesh.version)) {
      entry.texture.dispose();
      this.morphs.delete(mesh);
      entry = undefined;
    }
    if (!entry) {
      const kinds = 1 + +features.morphNormals + +features.morphTangents;
      const count = mesh.vertexCount;
      const texels = features.morphTargets * kinds * count;
      const width = Math.min(MORPH_TEXTURE_WIDTH, texels);
      const height = Math.ceil(texels / width);
      if (height > this.device.capabilities.maxTextureSize)
        throw new GeometryError(
          `${mesh.label()}: ${features.morphTargets} morph targets of ${count} vertices need ${texels} texels, more than this context's textures hold`,
        );
      const data = new Float32Array(4 * width * height);
      mesh.morphTargets.forEach((target, k) => {
        const put = (deltas: Float32Array | undefined, kind: number) => {
          if (!deltas) return;
          const base = (k * kinds + kind) * count;
          for (let v = 0; v < count; v++) data.set(deltas.subarray(3 * v, 3 * v + 3), 4 * (base + v));
        };
        put(target.positions, 0);
        if (features.morphNormals) put(target.normals, 1);
        if (features.morphTangents) put(target.tangents, morphTangentKind(features));
      });
      const texture = new GpuTexture(this.device, {
        width,
        height,
        format: 'rgba32f',
        filter: 'nearest',
        data,
        label: `${mesh.label()} morph deltas`,
      });
      entry = { texture, version: mesh.version, lastUsed: 0, key: mesh };
      this.morphs.set(mesh, entry);
    }
    entry.lastUsed = this.clock.frame;
    return entry.texture;
  }

  /** Frees textures no frame has used since `frame`. */
  evictUnusedSince(frame: number): void {
    for (const map of [this.joints, this.morphs] as Map<unknown, Entry<unknown>>[]) {
      for (const [key, entry] of map) {
        if (entry.lastUsed < frame) {
          entry.texture.dispose();
          map.delete(key);
        }
      }
    }
  }

  /** Frees every texture. */
  dispose(): void {
    for (const map of [this.joints, this.morphs] as Map<unknown, Entry<unknown>>[]) {
      for (const entry of map.values()) entry.texture.dispose();
      map.clear();
    }
  }
}
