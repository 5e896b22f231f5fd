/**
 * Transform: a 4×4 matrix that composes with the current transform for the
 * siblings that follow it (current = current × matrix), inside its group only.
 */
import { mat4, quat, type vec3, type ReadonlyMat4, type ReadonlyQuat } from 'gl-matrix';
import { SceneNode, type NodeOptions } from './node.js';
import {
  direction3,
  finiteNumber,
  finiteNumberList,
  finiteNumbers,
  invalid,
  vector3,
  type Vector3,
} from './validation.js';

/** The parts of `Transform.compose`, applied as translation × rotation × scale. */
export interface TransformParts {
  /** A translation `[x, y, z]`. */
  translation?: Vector3;
  /** A unit quaternion `[x, y, z, w]`; normalised if it is not. */
  rotation?: ReadonlyQuat;
  /** A per-axis scale, or one number for a uniform scale. */
  scale?: Vector3 | number;
}

/**
 * A fresh float64 matrix. Transforms are kept in double precision so that a scene far
 * from the origin keeps its small offsets exact until the renderer subtracts the
 * camera position (camera-relative rendering).
 */
export function matrix64(): mat4 {
  return new Float64Array(16);
}

/** A node holding a column-major 4×4 matrix (gl-matrix `mat4`, float64). */
export class Transform extends SceneNode {
  #matrix: mat4;

  /** Creates a transform from a matrix (16 numbers, column-major); identity by default. */
  constructor(matrix?: ReadonlyMat4 | readonly number[], options: NodeOptions = {}) {
    super(options);
    this.#matrix = matrix === undefined ? mat4.identity(matrix64()) : this.#validate(matrix);
  }

  /** A translation by `(x, y, z)`. */
  static translate(x: number, y: number, z: number, options?: NodeOptions): Transform {
    const t = vector3('Transform.translate', 'offset', [x, y, z]);
    return new Transform(mat4.fromTranslation(matrix64(), t), options);
  }

  /** A rotation by `angle` radians about `axis` (any non-zero length), right-handed. */
  static rotate(angle: number, axis: Vector3, options?: NodeOptions): Transform {
    finiteNumber('Transform.rotate', 'angle', angle);
    const unit = direction3('Transform.rotate', 'axis', axis);
    return new Transform(mat4.fromRotation(matrix64(), angle, unit), options);
  }

  /** A scale by `(x, y, z)`; `scale(s)` scales uniformly. */
  static scale(x: number, y: number = x, z: number = x, options?: NodeOptions): Transform {
    const s = vector3('Transform.scale', 'factors', [x, y, z]);
    return new Transform(mat4.fromScaling(matrix64(), s), options);
  }

  /** translation × rotation × scale, the order in which glTF and three.js compose. */
  static compose(parts: TransformParts, options?: NodeOptions): Transform {
    const t =
      parts.translation === undefined ? [0, 0, 0] : vector3('Transform.compose', 'translation', parts.translation);
    const r = quat.create();
    if (parts.rotation !== undefined) {
      const q = finiteNumbers('Transform.compose', 'rotation', parts.rotation, 4);
      if (Math.hypot(...q) === 0)
        invalid('Transform.compose', 'rotation', 'non-zero quaternion [x, y, z, w]', parts.rotation);
      quat.normalize(r, q as unknown as quat);
    }
    const s =
      parts.scale === undefined
        ? [1, 1, 1]
        : typeof parts.scale === 'number'
          ? vector3('Transform.compose', 'scale', [parts.scale, parts.scale, parts.scale])
          : vector3('Transform.compose', 'scale', parts.scale);
    return new Transform(mat4.fromRotationTranslationScale(matrix64(), r, t as vec3, s as vec3), options);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Transform';
  }

  /** The matrix (read-only; assign a new one to change it, so the change is tracked). */
  get matrix(): ReadonlyMat4 {
    return this.#matrix;
  }

  set matrix(value: ReadonlyMat4 | readonly number[]) {
    this.#matrix = this.#validate(value);
    this.touch();
  }

  // One copy by `set`: an animation player assigns hundreds of matrices a frame.
  #validate(value: ReadonlyMat4 | readonly number[]): mat4 {
    const matrix = new Float64Array(16);
    matrix.set(finiteNumberList(this, 'matrix', value, 16));
    return matrix;
  }
}
