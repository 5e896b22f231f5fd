/**
 * The GPU side of deformation: one float texture of every skeleton's joint matrices
 * (the rows of those whose joints moved refreshed once a frame), per mesh a float texture of its morph deltas, and
 * for one draw the features its program needs and the uniforms and textures it reads.
 * Nothing exists for shapes that do not deform.
 */
import type { GLDevice } from '../../gl/device.js';
import type { GpuProgram } from '../../gl/program.js';
import { GpuTexture } from '../../gl/texture.js';
import { GeometryError } from '../../scene/errors.js';
import type { Mesh } from '../../scene/mesh.js';
import type { Shape } from '../../scene/shape.js';
import { isAffineRow, type Skeleton } from '../../scene/skeleton.js';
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
 * have bound its own textures to units already, and uploads bind theirs. `replaced`
 * names what stands in for a texture the upload deleted (a grown joint texture), which
 * cannot be bound again.
 */
function keepingBinding<T>(
  gl: WebGL2RenderingContext,
  upload: () => T,
  replaced?: (bound: WebGLTexture | null) => WebGLTexture | null,
): T {
  const bound = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
  try {
    return upload();
  } finally {
    gl.bindTexture(gl.TEXTURE_2D, replaced ? replaced(bound) : bound);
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
      skinned: mesh.skin ? { ...morph, skinInfluences: mesh.skin.drawnInfluences } : undefined,
      unskinned: targets.length > 0 ? { ...morph, skinInfluences: 0 } : undefined,
    };
    featuresOfMesh.set(mesh, cached);
  }
  return shape.skeleton && cached.skinned ? cached.skinned : cached.unskinned;
}

/** One skeleton's place in the shared joint texture. */
interface JointSlot {
  /** Index of its first joint among all joints of the texture. */
  readonly base: number;
  /** The skeleton version its texels hold; -1 before the first upload. */
  version: number;
  lastUsed: number;
}

/**
 * The joint-matrix texture of all skeletons: each joint the top three rows of its affine
 * matrix in three RGBA32F texels, 256 joints to a row (768 texels; WebGL2 guarantees
 * 2048), skeletons one after another, so a
 * frame uploads the joints of every skeleton that moved with one `texSubImage2D` and
 * binds one texture for every skinned draw (one upload and texture per skeleton cost
 * a texture upload, two binds and a state query per skeleton and frame).
 */
class JointTexture {
  private texture: GpuTexture | undefined;
  private readonly slots = new Map<Skeleton, JointSlot>();
  /** The texels as uploaded (or about to be), 12 float32 per joint. */
  private texels = new Float32Array(0);
  /** Joints placed so far (the next slot's base). */
  private placed = 0;
  /** The last frame whose first skinned draw uploaded every skeleton that had moved. */
  private sweptFrame = -1;

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {}

  /** The texture holding `skeleton`'s current joint matrices, and the index of its first joint there. */
  bind(skeleton: Skeleton): { texture: GpuTexture; base: number } {
    if (this.texture && !this.texture.alive) this.reset();
    let slot = this.slots.get(skeleton);
    // Making the texture binds it on the active unit, where a draw may have bound its own.
    if (!slot) slot = keepingBinding(this.device.gl, () => this.place(skeleton), this.grownFrom());
    slot.lastUsed = this.clock.frame;
    if (slot.version !== skeleton.version) {
      // The frame's first stale skeleton uploads all that moved since their last upload, at once.
      if (this.sweptFrame !== this.clock.frame) {
        this.sweptFrame = this.clock.frame;
        this.upload([...this.slots].filter(([s, at]) => at.version !== s.version));
      } else this.upload([[skeleton, slot]]);
    }
    return { texture: this.texture!, base: slot.base };
  }

  /** For `keepingBinding` around placing: the present texture, if placing grows it, is bound as the grown one. */
  private grownFrom(): (bound: WebGLTexture | null) => WebGLTexture | null {
    const before = this.texture?.handle;
    return (bound) =>
      bound !== null && bound === before && this.texture?.handle !== before ? this.texture!.handle : bound;
  }

  private place(skeleton: Skeleton): JointSlot {
    const n = skeleton.joints.length;
    const rows = Math.ceil((this.placed + n) / JOINTS_PER_ROW);
    const maxRows = this.device.capabilities.maxTextureSize;
    if (rows > maxRows)
      throw new GeometryError(
        `${skeleton.label()}: its ${n} joints with the ${this.placed} of the other skeletons drawn exceed what this context's textures hold (${JOINTS_PER_ROW * maxRows} joints)`,
      );
    if (!this.texture || this.texture.height < rows)
      this.grow(Math.min(maxRows, Math.max(rows, 2 * (this.texture?.height ?? 0))));
    const slot: JointSlot = { base: this.placed, version: -1, lastUsed: this.clock.frame };
    this.placed += n;
    this.slots.set(skeleton, slot);
    return slot;
  }

  /** A texture of `rows` rows, the present texels copied, uploaded in full at the next upload. */
  private grow(rows: number): void {
    this.texture?.dispose();
    this.texture = new GpuTexture(this.device, {
      width: TEXELS_PER_JOINT * JOINTS_PER_ROW,
      height: rows,
      format: 'rgba32f',
      filter: 'nearest',
      label: 'joint matrices',
    });
    const texels = new Float32Array(4 * TEXELS_PER_JOINT * JOINTS_PER_ROW * rows);
    texels.set(this.texels.subarray(0, Math.min(this.texels.length, texels.length)));
    this.texels = texels;
    for (const slot of this.slots.values()) slot.version = -1;
  }

  /** Writes the skeletons' matrices into the texels and uploads the rows they span. */
  private upload(stale: readonly (readonly [Skeleton, JointSlot])[]): void {
    if (stale.length === 0) return;
    let first = Number.POSITIVE_INFINITY,
      last = -1;
    for (const [skeleton, slot] of stale) {
      writeJointRows(skeleton, this.texels, 4 * TEXELS_PER_JOINT * slot.base);
      slot.version = skeleton.version;
      first = Math.min(first, Math.floor(slot.base / JOINTS_PER_ROW));
      last = Math.max(last, Math.floor((slot.base + skeleton.joints.length - 1) / JOINTS_PER_ROW));
    }
    const { gl } = this.device;
    const texture = this.texture!;
    const width = TEXELS_PER_JOINT * JOINTS_PER_ROW;
    keepingBinding(gl, () => {
      gl.bindTexture(gl.TEXTURE_2D, texture.handle);
      gl.texSubImage2D(
        gl.TEXTURE_2D,
        0,
        0,
        first,
        width,
        last - first + 1,
        gl.RGBA,
        gl.FLOAT,
        this.texels.subarray(4 * width * first, 4 * width * (last + 1)),
      );
    });
  }

  /** Forgets every slot (the next binds place the skeletons anew and upload them). */
  private reset(): void {
    this.slots.clear();
    this.placed = 0;
    if (this.texture && !this.texture.alive) {
      this.texture = undefined;
      this.texels = new Float32Array(0);
    }
  }

  /** Frees the slots of skeletons no frame used since `frame` (packing the rest anew), and the texture when none is left. */
  evictUnusedSince(frame: number): void {
    let evicted = false;
    for (const [skeleton, slot] of this.slots)
      if (slot.lastUsed < frame) {
        this.slots.delete(skeleton);
        evicted = true;
      }
    if (!evicted) return;
    const kept = [...this.slots.keys()];
    this.reset();
    if (kept.length === 0) this.dispose();
    else
      keepingBinding(
        this.device.gl,
        () => {
          for (const skeleton of kept) this.place(skeleton);
        },
        this.grownFrom(),
      );
  }

  dispose(): void {
    this.texture?.dispose();
    this.texture = undefined;
    this.texels = new Float32Array(0);
    this.slots.clear();
    this.placed = 0;
  }
}

/** Joints per row of the shared joint texture; the vertex stage's `i & 255` and `i >> 8`. */
const JOINTS_PER_ROW = 256;

/** Texels per joint: rows 0–2 of its matrix (row 3 of an affine matrix is 0 0 0 1); the vertex stage's `* 3`. */
const TEXELS_PER_JOINT = 3;

/**
 * Writes `skeleton`'s joint matrices into `texels` from `at` on, rows 0–2 of each
 * (column-major in, rows out). A joint matrix whose row 3 is not 0 0 0 1 (a joint
 * given a projective matrix) would be skinned wrongly: refused by name.
 */
function writeJointRows(skeleton: Skeleton, texels: Float32Array, at: number): void {
  const m = skeleton.jointMatrices();
  for (let j = 0, o = at; j < m.length; j += 16, o += 12) {
    if (!isAffineRow(m[j + 3]!, m[j + 7]!, m[j + 11]!, m[j + 15]!))
      throw new GeometryError(
        `${skeleton.label()}: joint ${j / 16}'s skinning matrix is not affine (row 3 is ${[m[j + 3], m[j + 7], m[j + 11], m[j + 15]].join(' ')}, expected 0 0 0 1): a joint's transform must be affine`,
      );
    for (let r = 0; r < 3; r++) {
      texels[o + 4 * r] = m[j + r]!;
      texels[o + 4 * r + 1] = m[j + 4 + r]!;
      texels[o + 4 * r + 2] = m[j + 8 + r]!;
      texels[o + 4 * r + 3] = m[j + 12 + r]!;
    }
  }
}

/** Joint-matrix and morph-delta textures of one renderer. */
export class DeformationCache {
  private readonly joints: JointTexture;
  private readonly morphs = new Map<Mesh, Entry<Mesh>>();
  /** The morph weights padded to whole vec4s. */
  private weights = new Float32Array(0);

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {
    this.joints = new JointTexture(device, clock);
  }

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
    const { texture, base } = this.joints.bind(shape.skeleton!);
    program.setTexture('uJointMatrices', texture.handle);
    program.setOne('uJointBase', base);
    return VertexStreams.skin;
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
    this.joints.evictUnusedSince(frame);
    for (const [key, entry] of this.morphs) {
      if (entry.lastUsed < frame) {
        entry.texture.dispose();
        this.morphs.delete(key);
      }
    }
  }

  /** Frees every texture. */
  dispose(): void {
    this.joints.dispose();
    for (const entry of this.morphs.values()) entry.texture.dispose();
    this.morphs.clear();
  }
}
