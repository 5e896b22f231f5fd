/**
 * Skeleton: the joints that pose a skinned shape. Joints are ordinary `Transform`
 * nodes (an animation writes their `matrix`); the skeleton knows each joint's parent
 * joint and inverse bind matrix, and composes the joint matrices from the joints'
 * current matrices.
 *
 * Joint matrices live in the space of the skeleton's root: joint j's matrix is
 * `local(root) × … × local(parent(j)) × local(j) × inverseBind(j)`, and the skinned
 * vertices are then placed by the shape's own transform in the scene. A joint's
 * frame above the root is not the skeleton's business, so one skeleton may pose
 * shapes in several places (a shared subgraph) and its matrices are computed once
 * per change, not per instance. glTF's rule, that a skinned node's own transform is
 * ignored, is the importer's business: it places the shape where the root's parent is.
 */
import { mat4, type ReadonlyMat4 } from 'gl-matrix';
import { type ChangeListener, Dependents, dependents, partChanged } from './change-tracking.js';
import { InvalidValueError } from './errors.js';
import { Transform } from './transform.js';
import { stringValue } from './validation.js';

/** How a skeleton is made. */
export interface SkeletonOptions {
  /** The joints; a mesh's skin indexes into this list. */
  joints: readonly Transform[];
  /** For each joint the index of its parent joint, or -1 for a root; default all roots. */
  parents?: readonly number[];
  /** 16 numbers (column-major) per joint: bind-pose mesh space → joint space; default identities. */
  inverseBindMatrices?: Float32Array | readonly number[];
  /** A name for messages. */
  name?: string;
}

let nextSkeletonId = 1;

/** How far row 3 of a joint matrix may be from 0 0 0 1 (float32 inverse bind matrices round) and still count as affine. */
const AFFINE_TOLERANCE = 1e-5;

/** Whether `(a, b, c, d)`, row 3 of a column-major 4×4 matrix, is 0 0 0 1 within `AFFINE_TOLERANCE`. */
export function isAffineRow(a: number, b: number, c: number, d: number): boolean {
  return (
    Math.abs(a) <= AFFINE_TOLERANCE &&
    Math.abs(b) <= AFFINE_TOLERANCE &&
    Math.abs(c) <= AFFINE_TOLERANCE &&
    Math.abs(d - 1) <= AFFINE_TOLERANCE
  );
}

/** The joints of a skinned shape, their hierarchy and inverse bind matrices. Not a node: shapes reference it. */
export class Skeleton implements ChangeListener {
  /** Identity used in messages of unnamed skeletons. */
  readonly id: number = nextSkeletonId++;
  /** @internal Shapes posed by this skeleton. */
  readonly [dependents] = new Dependents();
  /** The name used in messages. */
  readonly name: string;
  readonly #joints: readonly Transform[];
  readonly #parents: Int32Array;
  readonly #inverseBind: Float64Array;
  /** Joints in an order where every parent comes before its children. */
  readonly #order: Int32Array;
  #stamp = 0;
  #version = 0;
  #matrices: { version: number; value: Float64Array } | undefined;

  constructor(options: SkeletonOptions) {
    this.name = options.name === undefined ? '' : stringValue('Skeleton', 'name', options.name);
    const joints = options.joints;
    if (!Array.isArray(joints) || joints.length === 0)
      throw new InvalidValueError(this.label(), 'joints', 'expected a non-empty array of Transform nodes');
    joints.forEach((j, i) => {
      if (!(j instanceof Transform))
        throw new InvalidValueError(this.label(), `joints[${i}]`, 'expected a Transform node');
    });
    const n = joints.length;
    this.#joints = [...joints];
    this.#parents = new Int32Array(n).fill(-1);
    if (options.parents !== undefined) {
      if (options.parents.length !== n)
        throw new InvalidValueError(
          this.label(),
          'parents',
          `has ${options.parents.length} entries; expected one per joint (${n})`,
        );
      options.parents.forEach((p, i) => {
        if (!Number.isInteger(p) || p < -1 || p >= n || p === i)
          throw new InvalidValueError(this.label(), `parents[${i}]`, `is ${p}; expected -1 or another joint's index`);
        this.#parents[i] = p;
      });
    }
    this.#order = this.#sortParentsFirst();
    this.#inverseBind = new Float64Array(16 * n);
    const ibm = options.inverseBindMatrices;
    if (ibm === undefined) for (let j = 0; j < n; j++) mat4.identity(this.#inverseBind.subarray(16 * j, 16 * j + 16));
    else {
      if (ibm.length !== 16 * n)
        throw new InvalidValueError(
          this.label(),
          'inverseBindMatrices',
          `has ${ibm.length} values; expected 16 per joint (${16 * n})`,
        );
      for (let i = 0; i < ibm.length; i++) {
        if (!Number.isFinite(ibm[i]))
          throw new InvalidValueError(this.label(), 'inverseBindMatrices', `value ${i} is ${ibm[i]}`);
        this.#inverseBind[i] = ibm[i]!;
      }
      // The GPU reads three rows of a joint matrix: row 3 must be 0 0 0 1 (glTF's are affine too).
      for (let j = 0; j < n; j++) {
        const row = [3, 7, 11, 15].map((k) => this.#inverseBind[16 * j + k]!);
        if (!isAffineRow(row[0]!, row[1]!, row[2]!, row[3]!))
          throw new InvalidValueError(
            this.label(),
            `inverseBindMatrices[${j}]`,
            `is not affine: row 3 is ${row.join(' ')}, expected 0 0 0 1`,
          );
      }
    }
    for (const joint of this.#joints) joint[dependents].add(this);
  }

  /** `Skeleton "name"`, or `Skeleton #id` when unnamed. */
  label(): string {
    return this.name ? `Skeleton "${this.name}"` : `Skeleton #${this.id}`;
  }

  /** The joints in skin order. */
  get joints(): readonly Transform[] {
    return this.#joints;
  }

  /** Each joint's parent joint index, -1 for roots. */
  get parents(): readonly number[] {
    return [...this.#parents];
  }

  /** The inverse bind matrix of joint `j` (float64, column-major). */
  inverseBindMatrix(j: number): ReadonlyMat4 {
    return this.#inverseBind.subarray(16 * j, 16 * j + 16);
  }

  /** Increases whenever a joint's matrix changes. */
  get version(): number {
    return this.#version;
  }

  /**
   * The joints' transforms in the root's space (`local(root) × … × local(j)`),
   * 16 float64 per joint: where each joint is, for bounds and placement.
   */
  jointFrames(): Float64Array {
    const n = this.#joints.length;
    const frames = new Float64Array(16 * n);
    for (const j of this.#order) {
      const out = frames.subarray(16 * j, 16 * j + 16);
      const p = this.#parents[j]!;
      if (p < 0) mat4.copy(out, this.#joints[j]!.matrix);
      else mat4.multiply(out, frames.subarray(16 * p, 16 * p + 16), this.#joints[j]!.matrix);
    }
    return frames;
  }

  /**
   * The skinning matrices, 16 float64 per joint: `jointFrame(j) × inverseBind(j)`,
   * bind-pose mesh space → skeleton root space. Cached until a joint changes.
   */
  jointMatrices(): Float64Array {
    if (this.#matrices?.version !== this.#version) {
      const frames = this.jointFrames();
      for (let j = 0; j < this.#joints.length; j++) {
        const m = frames.subarray(16 * j, 16 * j + 16);
        mat4.multiply(m, m, this.#inverseBind.subarray(16 * j, 16 * j + 16));
      }
      this.#matrices = { version: this.#version, value: frames };
    }
    return this.#matrices.value;
  }

  /** @internal A joint changed: the skeleton and the shapes it poses did too. */
  [partChanged](stamp: number): Dependents | undefined {
    if (this.#stamp === stamp) return undefined;
    this.#stamp = stamp;
    this.#version++;
    return this[dependents];
  }

  #sortParentsFirst(): Int32Array {
    const n = this.#parents.length;
    const order: number[] = [];
    const state = new Uint8Array(n);
    const visit = (j: number): void => {
      if (state[j] === 2) return;
      if (state[j] === 1)
        throw new InvalidValueError(this.label(), 'parents', `joint ${j} is its own ancestor (a cycle)`);
      state[j] = 1;
      const p = this.#parents[j]!;
      if (p >= 0) visit(p);
      state[j] = 2;
      order.push(j);
    };
    for (let j = 0; j < n; j++) visit(j);
    return Int32Array.from(order);
  }
}
