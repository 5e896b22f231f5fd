/**
 * What a mesh carries for deformation: morph targets (per-vertex deltas blended by
 * weights) and a skin (per-vertex joint indices and weights, 4 or 8 influences).
 * Validated and copied into typed arrays once, when the mesh is made.
 */
import { GeometryError } from './errors.js';

/** One morph target of `MeshData`: deltas added to the base attributes, 3 per vertex each. */
export interface MorphTargetData {
  /** Position deltas, 3 per vertex. */
  positions: Float32Array | readonly number[];
  /** Normal deltas, 3 per vertex; omitted = the normals do not change. */
  normals?: Float32Array | readonly number[];
  /** Tangent deltas (xyz only; the handedness stays), 3 per vertex; omitted = unchanged. */
  tangents?: Float32Array | readonly number[];
}

/** A validated morph target. */
export interface MorphTarget {
  /** Position deltas, 3 per vertex. */
  readonly positions: Float32Array;
  /** Normal deltas, 3 per vertex, if any. */
  readonly normals: Float32Array | undefined;
  /** Tangent deltas, 3 per vertex, if any. */
  readonly tangents: Float32Array | undefined;
}

/** The skin streams of `MeshData`: for each vertex 4 or 8 joint indices and as many weights. */
export interface SkinData {
  /** Joint indices into the shape's `Skeleton.joints`, 4 or 8 per vertex (glTF JOINTS_0, then JOINTS_1). */
  joints: Uint8Array | Uint16Array | readonly number[];
  /** Weights ≥ 0, as many per vertex as joints; each vertex's are scaled to sum to 1. */
  weights: Float32Array | readonly number[];
}

/** A validated skin: joint indices and weights summing to 1 per vertex. */
export interface MeshSkin {
  /** Influences per vertex: 4 or 8. */
  readonly influences: 4 | 8;
  /** Joint indices, `influences` per vertex. */
  readonly joints: Uint16Array;
  /** Weights, `influences` per vertex, summing to 1. */
  readonly weights: Float32Array;
  /** One more than the largest joint index a vertex with a non-zero weight uses. */
  readonly jointCount: number;
  /**
   * Influences the vertex stage reads per vertex: 4 when `influences` is 8 but no
   * vertex gives its second four a weight (a glTF JOINTS_1/WEIGHTS_1 of zeros), else
   * `influences`. The data keeps all of them.
   */
  readonly drawnInfluences: 4 | 8;
}

/** The largest number of morph targets a mesh may have (weights travel as uniforms). */
export const MAX_MORPH_TARGETS = 256;

function deltas(label: string, what: string, value: unknown, count: number): Float32Array {
  if (!(value instanceof Float32Array) && !Array.isArray(value))
    throw new GeometryError(`${label}: ${what} must be a Float32Array or array of numbers`);
  const array = value instanceof Float32Array ? value : Float32Array.from(value as number[]);
  if (array.length !== 3 * count)
    throw new GeometryError(`${label}: ${what} has ${array.length} values; expected 3 per vertex (${3 * count})`);
  for (let i = 0; i < array.length; i++)
    if (!Number.isFinite(array[i]))
      throw new GeometryError(`${label}: ${what} of vertex ${Math.floor(i / 3)} is ${array[i]}`);
  return array;
}

/** Validates morph targets of a mesh with `count` vertices; `hasNormals`/`hasTangents` say what the base has. */
export function morphTargetsOf(
  label: string,
  data: readonly MorphTargetData[] | undefined,
  count: number,
  hasNormals: boolean,
  hasTangents: boolean,
): readonly MorphTarget[] {
  if (data === undefined) return [];
  if (!Array.isArray(data)) throw new GeometryError(`${label}: morphTargets must be an array of targets`);
  if (data.length > MAX_MORPH_TARGETS)
    throw new GeometryError(`${label}: has ${data.length} morph targets; at most ${MAX_MORPH_TARGETS} are supported`);
  const targets = data.map((t, i): MorphTarget => {
    if (typeof t !== 'object' || t === null || t.positions === undefined)
      throw new GeometryError(`${label}: morph target ${i} has no positions`);
    if (t.normals !== undefined && !hasNormals)
      throw new GeometryError(`${label}: morph target ${i} moves normals, but the mesh has none`);
    if (t.tangents !== undefined && !hasTangents)
      throw new GeometryError(`${label}: morph target ${i} moves tangents, but the mesh has none`);
    return {
      positions: deltas(label, `morph target ${i} positions`, t.positions, count),
      normals: t.normals === undefined ? undefined : deltas(label, `morph target ${i} normals`, t.normals, count),
      tangents: t.tangents === undefined ? undefined : deltas(label, `morph target ${i} tangents`, t.tangents, count),
    };
  });
  return targets;
}

/** Validates morph weights against the number of targets; `subject` names the owner in messages. */
export function morphWeightsOf(subject: string, value: ArrayLike<number> | undefined, targets: number): Float32Array {
  if (value === undefined) return new Float32Array(targets);
  if (typeof value !== 'object' || value === null || typeof value.length !== 'number')
    throw new GeometryError(`${subject}: morphWeights must be an array of numbers`);
  if (value.length !== targets)
    throw new GeometryError(
      `${subject}: morphWeights has ${value.length} values; the mesh has ${targets} morph targets`,
    );
  const weights = new Float32Array(targets);
  for (let i = 0; i < targets; i++) {
    const w = value[i];
    if (typeof w !== 'number' || !Number.isFinite(w))
      throw new GeometryError(`${subject}: morphWeights[${i}] is ${String(w)}; expected a finite number`);
    weights[i] = w;
  }
  return weights;
}

/** Validates a skin of a mesh with `count` vertices and normalises its weights. */
export function skinOf(label: string, data: SkinData | undefined, count: number): MeshSkin | undefined {
  if (data === undefined) return undefined;
  if (typeof data !== 'object' || data === null || data.joints === undefined || data.weights === undefined)
    throw new GeometryError(`${label}: skin needs joints and weights`);
  const influences = data.joints.length / count;
  if (influences !== 4 && influences !== 8)
    throw new GeometryError(
      `${label}: skin joints has ${data.joints.length} values; expected 4 or 8 per vertex (${4 * count} or ${8 * count})`,
    );
  if (data.weights.length !== data.joints.length)
    throw new GeometryError(
      `${label}: skin weights has ${data.weights.length} values; expected one per joint index (${data.joints.length})`,
    );
  const joints = Uint16Array.from(data.joints as ArrayLike<number>);
  const weights = Float32Array.from(data.weights as ArrayLike<number>);
  let jointCount = 0;
  let secondSetWeighted = false;
  for (let v = 0; v < count; v++) {
    let sum = 0;
    for (let k = 0; k < influences; k++) {
      const i = v * influences + k;
      const w = weights[i]!;
      const j = (data.joints as ArrayLike<number>)[i]!;
      if (!Number.isInteger(j) || j < 0 || j > 65535)
        throw new GeometryError(`${label}: skin joint index ${k} of vertex ${v} is ${j}; expected an integer 0…65535`);
      if (!Number.isFinite(w) || w < 0)
        throw new GeometryError(`${label}: skin weight ${k} of vertex ${v} is ${w}; expected a finite number ≥ 0`);
      sum += w;
      if (w > 0 && j + 1 > jointCount) jointCount = j + 1;
      if (w > 0 && k >= 4) secondSetWeighted = true;
    }
    if (!(sum > 0)) throw new GeometryError(`${label}: vertex ${v} has skin weights summing to 0; give it a joint`);
    // Weights that sum to 1 within float32 rounding are already scaled (as a saved scene file holds them):
    // left as they are, so that saving and loading again keeps every bit.
    if (Math.abs(sum - 1) <= influences * 2 ** -24) continue;
    for (let k = 0; k < influences; k++) weights[v * influences + k]! /= sum;
  }
  return { influences, joints, weights, jointCount, drawnInfluences: secondSetWeighted ? 8 : 4 };
}
