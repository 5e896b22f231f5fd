/**
 * The CPU side of deformation: a shape's pose computed on the CPU (for a baked
 * mesh, picking, and as the tests' reference) and conservative bounds of the pose
 * computed without touching the vertices. The GPU does the same per vertex: morph
 * targets first, then the skin (glTF's order).
 */
import { vec3 } from 'gl-matrix';
import { type Bounds, Mesh } from './mesh.js';
import type { Skeleton } from './skeleton.js';

/** Positions, normals and tangents of a mesh in a pose. */
export interface PosedVertices {
  /** 3 per vertex. */
  readonly positions: Float32Array;
  /** 3 per vertex, unit length, if the mesh has normals. */
  readonly normals: Float32Array | undefined;
  /** 4 per vertex (handedness kept), if the mesh has tangents. */
  readonly tangents: Float32Array | undefined;
}

/**
 * `mesh`'s vertices morphed by `weights` and skinned by `skeleton` (either may be
 * absent). Normals and tangents are moved by the blended joint matrix's linear part,
 * as the vertex shaders do (exact for rotations and uniform scales).
 */
export function poseVertices(
  mesh: Mesh,
  skeleton: Skeleton | undefined,
  weights: ArrayLike<number> | undefined,
): PosedVertices {
  const count = mesh.vertexCount;
  const positions = mesh.positions.slice();
  const normals = mesh.normals?.slice();
  const tangents = mesh.tangents?.slice();
  mesh.morphTargets.forEach((target, k) => {
    const w = weights?.[k] ?? 0;
    if (w === 0) return;
    for (let v = 0; v < count; v++) {
      for (let c = 0; c < 3; c++) {
        positions[3 * v + c]! += w * target.positions[3 * v + c]!;
        if (normals && target.normals) normals[3 * v + c]! += w * target.normals[3 * v + c]!;
        if (tangents && target.tangents) tangents[4 * v + c]! += w * target.tangents[3 * v + c]!;
      }
    }
  });
  const skin = mesh.skin;
  if (skin && skeleton) {
    const matrices = skeleton.jointMatrices();
    const m = new Float64Array(16);
    const p = vec3.create();
    for (let v = 0; v < count; v++) {
      m.fill(0);
      for (let k = 0; k < skin.influences; k++) {
        const w = skin.weights[v * skin.influences + k]!;
        if (w === 0) continue;
        const j = skin.joints[v * skin.influences + k]!;
        for (let i = 0; i < 16; i++) m[i]! += w * matrices[16 * j + i]!;
      }
      vec3.transformMat4(p, [positions[3 * v]!, positions[3 * v + 1]!, positions[3 * v + 2]!], m);
      positions.set(p, 3 * v);
      if (normals) linear(normals, 3 * v, m);
      if (tangents) linear(tangents, 4 * v, m);
    }
  }
  if (normals) for (let v = 0; v < count; v++) normalise(normals, 3 * v);
  if (tangents) for (let v = 0; v < count; v++) normalise(tangents, 4 * v);
  return { positions, normals, tangents };
}

/** The mesh a shape-like pose draws, as a plain mesh (no morph targets, no skin): a baked pose. */
export function posedMesh(
  mesh: Mesh,
  skeleton: Skeleton | undefined,
  weights: ArrayLike<number> | undefined,
  name = `${mesh.name || 'mesh'} (posed)`,
): Mesh {
  const posed = poseVertices(mesh, skeleton, weights);
  return new Mesh({
    name,
    positions: posed.positions,
    ...(posed.normals ? { normals: posed.normals } : {}),
    ...(mesh.uvs ? { uvs: mesh.uvs } : {}),
    ...(mesh.uvs1 ? { uvs1: mesh.uvs1 } : {}),
    ...(posed.tangents ? { tangents: posed.tangents } : {}),
    ...(mesh.indices ? { indices: mesh.indices } : {}),
  });
}

function linear(array: Float32Array, at: number, m: Float64Array): void {
  const x = array[at]!,
    y = array[at + 1]!,
    z = array[at + 2]!;
  array[at] = m[0]! * x + m[4]! * y + m[8]! * z;
  array[at + 1] = m[1]! * x + m[5]! * y + m[9]! * z;
  array[at + 2] = m[2]! * x + m[6]! * y + m[10]! * z;
}

function normalise(array: Float32Array, at: number): void {
  const l = Math.hypot(array[at]!, array[at + 1]!, array[at + 2]!);
  if (l > 0) for (let c = 0; c < 3; c++) array[at + c]! /= l;
}

/** Per mesh: each morph target's delta box, and each joint's box of the bind-pose vertices it moves. */
interface DeformationBoxes {
  readonly version: number;
  /** 6 per target: min xyz, max xyz of its position deltas. */
  readonly deltas: Float64Array;
  /** 6 per joint (min, max); +Infinity min where the joint moves no vertex. */
  readonly joints: Float64Array;
}

const boxes = new WeakMap<Mesh, DeformationBoxes>();

function boxesOf(mesh: Mesh): DeformationBoxes {
  const cached = boxes.get(mesh);
  if (cached?.version === mesh.version) return cached;
  const count = mesh.vertexCount;
  const targets = mesh.morphTargets;
  const deltas = new Float64Array(6 * targets.length);
  targets.forEach((t, k) => {
    for (let c = 0; c < 3; c++) {
      let lo = 0,
        hi = 0;
      for (let v = 0; v < count; v++) {
        const d = t.positions[3 * v + c]!;
        if (d < lo) lo = d;
        if (d > hi) hi = d;
      }
      deltas[6 * k + c] = lo;
      deltas[6 * k + 3 + c] = hi;
    }
  });
  const skin = mesh.skin;
  const joints = new Float64Array(6 * (skin?.jointCount ?? 0));
  if (skin) {
    for (let j = 0; j < skin.jointCount; j++)
      joints.set([Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity], 6 * j);
    const p = mesh.positions;
    for (let v = 0; v < count; v++) {
      for (let k = 0; k < skin.influences; k++) {
        if (skin.weights[v * skin.influences + k] === 0) continue;
        const j = skin.joints[v * skin.influences + k]!;
        for (let c = 0; c < 3; c++) {
          const x = p[3 * v + c]!;
          if (x < joints[6 * j + c]!) joints[6 * j + c] = x;
          if (x > joints[6 * j + 3 + c]!) joints[6 * j + 3 + c] = x;
        }
      }
    }
  }
  const result = { version: mesh.version, deltas, joints };
  boxes.set(mesh, result);
  return result;
}

/**
 * A box holding every vertex of `mesh` in the pose: the morph deltas' extremes scaled
 * by the weights widen the bind-pose box (per joint for a skin), and each joint's box
 * is carried by its skinning matrix. A skinned vertex is a convex combination of its
 * joints' transforms of it (weights sum to 1), so it lies in the union: conservative.
 */
export function deformedBounds(mesh: Mesh, skeleton: Skeleton | undefined, weights: ArrayLike<number>): Bounds {
  const { deltas, joints } = boxesOf(mesh);
  const grow = [0, 0, 0, 0, 0, 0];
  for (let k = 0; k < mesh.morphTargets.length; k++) {
    const w = weights[k] ?? 0;
    for (let c = 0; c < 3; c++) {
      const a = w * deltas[6 * k + c]!,
        b = w * deltas[6 * k + 3 + c]!;
      grow[c]! += Math.min(a, b);
      grow[3 + c]! += Math.max(a, b);
    }
  }
  const min = new Float64Array([Infinity, Infinity, Infinity]) as unknown as vec3;
  const max = new Float64Array([-Infinity, -Infinity, -Infinity]) as unknown as vec3;
  if (!mesh.skin || !skeleton) {
    const b = mesh.bounds;
    for (let c = 0; c < 3; c++) {
      min[c] = b.min[c]! + grow[c]!;
      max[c] = b.max[c]! + grow[3 + c]!;
    }
    return { min, max };
  }
  const matrices = skeleton.jointMatrices();
  // Each joint's box as centre and half extents, carried by its matrix: the box of the
  // moved box's corners (|M| × extents), in float64, since a box rounded inward by
  // float32 could cut off a vertex; one transform per joint instead of eight corners.
  for (let j = 0; j < joints.length / 6; j++) {
    if (joints[6 * j]! === Infinity) continue;
    const at = 16 * j;
    for (let r = 0; r < 3; r++) {
      let centre = matrices[at + 12 + r]!,
        extent = 0;
      for (let c = 0; c < 3; c++) {
        const lo = joints[6 * j + c]! + grow[c]!,
          hi = joints[6 * j + 3 + c]! + grow[3 + c]!;
        const m = matrices[at + 4 * c + r]!;
        centre += m * 0.5 * (lo + hi);
        extent += Math.abs(m) * 0.5 * (hi - lo);
      }
      if (centre - extent < min[r]!) min[r] = centre - extent;
      if (centre + extent > max[r]!) max[r] = centre + extent;
    }
  }
  return { min, max };
}
