/**
 * glTF skins and morph targets: a primitive's JOINTS_n/WEIGHTS_n and targets become
 * a Mesh's skin and morph targets, a glTF skin a `Skeleton` over the nodes'
 * Transforms, and a skinned node's shapes are placed where glTF puts skinned
 * vertices: in the space of the joints' common ancestor, ignoring the skinned node's
 * own transform (the glTF rule).
 */
import type { Node as GLTFNode, Primitive, Skin } from '@gltf-transform/core';
import { accessorFloats } from './gltf-accessors.js';
import { GLTFImportError } from './gltf-errors.js';
import type { Group } from './group.js';
import type { MorphTargetData, SkinData } from './mesh-deformation.js';
import type { Shape } from './shape.js';
import { Skeleton } from './skeleton.js';
import type { Transform } from './transform.js';

/** A primitive's skin and morph targets, per vertex as its other attributes. */
export interface PrimitiveDeformation {
  skin?: SkinData;
  morphTargets?: MorphTargetData[];
}

/**
 * The skin (JOINTS_0/WEIGHTS_0, and JOINTS_1/WEIGHTS_1 for 8 influences) and the morph
 * targets of `primitive`; target normals and tangents only where the base has them.
 */
export function primitiveDeformation(
  primitive: Primitive,
  subject: string,
  base: { normals: boolean; tangents: boolean },
  warn: (message: string) => void,
): PrimitiveDeformation {
  const result: PrimitiveDeformation = {};
  const joints0 = primitive.getAttribute('JOINTS_0');
  const weights0 = primitive.getAttribute('WEIGHTS_0');
  if (joints0 && weights0) {
    const sets: [Float32Array, Float32Array][] = [
      [accessorFloats(joints0, 4, subject, 'JOINTS_0'), accessorFloats(weights0, 4, subject, 'WEIGHTS_0')],
    ];
    const joints1 = primitive.getAttribute('JOINTS_1');
    const weights1 = primitive.getAttribute('WEIGHTS_1');
    if (joints1 && weights1)
      sets.push([accessorFloats(joints1, 4, subject, 'JOINTS_1'), accessorFloats(weights1, 4, subject, 'WEIGHTS_1')]);
    const extra = primitive.listSemantics().filter((s) => /^(JOINTS|WEIGHTS)_([2-9]|\d\d)/.test(s));
    if (extra.length > 0)
      warn(`${subject}: attributes ${extra.join(', ')} are not imported (at most 8 joints per vertex)`);
    const influences = 4 * sets.length;
    const count = joints0.getCount();
    const joints = new Array<number>(count * influences);
    const weights = new Array<number>(count * influences);
    sets.forEach(([j, w], set) => {
      for (let v = 0; v < count; v++) {
        for (let k = 0; k < 4; k++) {
          joints[v * influences + 4 * set + k] = j[4 * v + k]!;
          weights[v * influences + 4 * set + k] = w[4 * v + k]!;
        }
      }
    });
    result.skin = { joints, weights };
  } else if (joints0 || weights0) {
    throw new GLTFImportError(subject, `has ${joints0 ? 'JOINTS_0 without WEIGHTS_0' : 'WEIGHTS_0 without JOINTS_0'}`);
  }
  const targets = primitive.listTargets();
  if (targets.length > 0) {
    result.morphTargets = targets.map((target, t) => {
      const position = target.getAttribute('POSITION');
      const normal = target.getAttribute('NORMAL');
      const tangent = target.getAttribute('TANGENT');
      const count = primitive.getAttribute('POSITION')!.getCount();
      const data: MorphTargetData = {
        positions: position
          ? accessorFloats(position, 3, subject, `targets[${t}] POSITION`)
          : new Float32Array(3 * count),
      };
      if (normal && base.normals) data.normals = accessorFloats(normal, 3, subject, `targets[${t}] NORMAL`);
      if (tangent && base.tangents) data.tangents = accessorFloats(tangent, 3, subject, `targets[${t}] TANGENT`);
      return data;
    });
  }
  return result;
}

/** The same deformation with every corner its own vertex (for primitives unindexed to flat normals). */
export function unindexedDeformation(
  deformation: PrimitiveDeformation,
  indices: Uint16Array | Uint32Array,
  vertexCount: number,
): PrimitiveDeformation {
  const spread = (array: ArrayLike<number>, size: number): number[] => {
    const out = new Array<number>(indices.length * size);
    for (const [corner, v] of indices.entries())
      for (let k = 0; k < size; k++) out[corner * size + k] = array[v * size + k]!;
    return out;
  };
  const result: PrimitiveDeformation = {};
  const skin = deformation.skin;
  if (skin) {
    const influences = skin.joints.length / vertexCount;
    result.skin = { joints: spread(skin.joints, influences), weights: spread(skin.weights, influences) };
  }
  if (deformation.morphTargets)
    result.morphTargets = deformation.morphTargets.map((t) => ({
      positions: spread(t.positions, 3),
      ...(t.normals ? { normals: spread(t.normals, 3) } : {}),
      ...(t.tangents ? { tangents: spread(t.tangents, 3) } : {}),
    }));
  return result;
}

/** A skinned node's shapes, to be placed once every node is built. */
export interface SkinnedShapes {
  readonly skin: Skin;
  readonly shapes: readonly Shape[];
  readonly subject: string;
  /** The skinned node's own group, which keeps shapes whose mesh has no JOINTS_0/WEIGHTS_0. */
  readonly group: Group;
}

/** What placing skinned shapes needs of the import: the nodes' groups and Transforms by node. */
export interface ImportedNodes {
  readonly groupOf: (node: GLTFNode) => Group | undefined;
  readonly transformOf: (node: GLTFNode) => Transform | undefined;
  readonly root: Group;
  readonly skinSubject: (skin: Skin) => string;
}

/**
 * Makes a Skeleton per glTF skin and puts each skinned node's shapes into the group
 * of the joints' common ancestor (the import's root group when they have none), after
 * that node's Transform: there the shape's transform is the ancestor's world matrix,
 * and the skeleton adds the path from it to each joint. Nodes on that path which are
 * not joints become joints of the skeleton that no vertex uses.
 */
export function placeSkinnedShapes(entries: readonly SkinnedShapes[], nodes: ImportedNodes): void {
  const skeletons = new Map<Skin, { skeleton: Skeleton; anchor: Group }>();
  for (const entry of entries) {
    let made = skeletons.get(entry.skin);
    if (!made) {
      made = skeletonOf(entry.skin, nodes);
      skeletons.set(entry.skin, made);
    }
    for (const shape of entry.shapes) {
      if (!shape.geometry.skin) {
        entry.group.add(shape);
        continue;
      }
      try {
        shape.skeleton = made.skeleton;
      } catch (error) {
        throw new GLTFImportError(entry.subject, (error as Error).message);
      }
      made.anchor.add(shape);
    }
  }
}

function skeletonOf(skin: Skin, nodes: ImportedNodes): { skeleton: Skeleton; anchor: Group } {
  const subject = nodes.skinSubject(skin);
  const joints = skin.listJoints();
  if (joints.length === 0) throw new GLTFImportError(subject, 'has no joints');
  const chain = (node: GLTFNode): GLTFNode[] => {
    const path: GLTFNode[] = [];
    for (let n: GLTFNode | null = node; n; n = n.getParentNode()) path.unshift(n);
    return path;
  };
  const paths = joints.map(chain);
  // The deepest node every joint's path from the scene passes, excluding the joints' own first step into a joint.
  let depth = 0;
  while (paths.every((p) => p.length > depth + 1 && p[depth] === paths[0]![depth])) depth++;
  const anchorNode = depth > 0 ? paths[0]![depth - 1]! : undefined;
  const members: GLTFNode[] = [...joints];
  const index = new Map(joints.map((j, i) => [j, i] as const));
  for (const path of paths) {
    for (let d = depth; d < path.length; d++) {
      const n = path[d]!;
      if (!index.has(n)) {
        index.set(n, members.length);
        members.push(n);
      }
    }
  }
  const parents = members.map((n) => {
    const parent = n.getParentNode();
    return parent && parent !== anchorNode && index.has(parent) ? index.get(parent)! : -1;
  });
  const transforms = members.map((n) => {
    const t = nodes.transformOf(n);
    if (!t) throw new GLTFImportError(subject, `joint ${n.getName() || '(unnamed)'} is not in the imported scene`);
    return t;
  });
  const inverse = new Float32Array(16 * members.length);
  for (let j = 0; j < members.length; j++) inverse.set([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], 16 * j);
  const accessor = skin.getInverseBindMatrices();
  if (accessor) {
    if (accessor.getElementSize() !== 16 || accessor.getCount() < joints.length)
      throw new GLTFImportError(subject, `inverseBindMatrices must be ${joints.length} MAT4 elements`);
    inverse.set(accessorFloats(accessor, 16, subject, 'inverseBindMatrices').subarray(0, 16 * joints.length));
  }
  const anchor = anchorNode ? nodes.groupOf(anchorNode) : nodes.root;
  if (!anchor) throw new GLTFImportError(subject, 'the joints’ common ancestor is not in the imported scene');
  try {
    return {
      skeleton: new Skeleton({
        name: skin.getName() || subject,
        joints: transforms,
        parents,
        inverseBindMatrices: inverse,
      }),
      anchor,
    };
  } catch (error) {
    throw new GLTFImportError(subject, (error as Error).message);
  }
}

/** Sets a node's `weights` on its shapes that have morph targets. */
export function applyNodeWeights(shapes: readonly Shape[], weights: readonly number[], subject: string): void {
  if (weights.length === 0) return;
  for (const shape of shapes) {
    if (shape.geometry.morphTargets.length === 0) continue;
    try {
      shape.morphWeights = weights;
    } catch (error) {
      throw new GLTFImportError(subject, (error as Error).message);
    }
  }
}
