/**
 * A skinned test subject: a square bar along +y, subdivided along its length, bound
 * to a chain of joints spaced along it; each vertex takes 4 or 8 joints with smooth
 * weights. Posing the chain bends the bar into a curve; the CPU reference is
 * `posedMesh` of the same mesh and skeleton.
 */
import { mat4 } from 'gl-matrix';
import { Mesh } from '../../src/scene/mesh.js';
import { Skeleton } from '../../src/scene/skeleton.js';
import { Transform } from '../../src/scene/transform.js';

/** The bar's length, cross-section half-width and joint count. */
export const BAR = { length: 4, half: 0.3, segments: 32, joints: 8 } as const;

/**
 * A closed square bar from y = 0 to y = length with flat side normals, skinned with
 * `influences` joints per vertex, in `segments` along its length (8 · segments + 16 vertices).
 */
export function skinnedBar(influences: 4 | 8, morphTargets = false, segments: number = BAR.segments): Mesh {
  const { length, half, joints } = BAR;
  const positions: number[] = [];
  const normals: number[] = [];
  const indices: number[] = [];
  // The four sides: outward normal and the two corners' (x, z) in counter-clockwise order seen from outside.
  const sides: [number[], [number, number], [number, number]][] = [
    [
      [0, 0, 1],
      [-half, half],
      [half, half],
    ],
    [
      [1, 0, 0],
      [half, half],
      [half, -half],
    ],
    [
      [0, 0, -1],
      [half, -half],
      [-half, -half],
    ],
    [
      [-1, 0, 0],
      [-half, -half],
      [-half, half],
    ],
  ];
  for (const [n, a, b] of sides) {
    const base = positions.length / 3;
    for (let s = 0; s <= segments; s++) {
      const y = (s / segments) * length;
      positions.push(a[0], y, a[1], b[0], y, b[1]);
      normals.push(...n, ...n);
    }
    for (let s = 0; s < segments; s++) {
      const i = base + 2 * s;
      indices.push(i, i + 1, i + 3, i, i + 3, i + 2);
    }
  }
  for (const [y, ny] of [
    [0, -1],
    [length, 1],
  ] as const) {
    const base = positions.length / 3;
    const corners = [
      [-half, -half],
      [half, -half],
      [half, half],
      [-half, half],
    ];
    for (const [x, z] of corners) {
      positions.push(x!, y, z!);
      normals.push(0, ny, 0);
    }
    if (ny > 0) indices.push(base, base + 3, base + 2, base, base + 2, base + 1);
    else indices.push(base, base + 1, base + 2, base, base + 2, base + 3);
  }
  const count = positions.length / 3;
  const jointIndices: number[] = [];
  const weights: number[] = [];
  const spacing = length / joints;
  for (let v = 0; v < count; v++) {
    const y = positions[3 * v + 1]!;
    // The joints nearest to the vertex, weighted by a Gaussian of the distance to each joint's centre.
    const ranked = Array.from({ length: joints }, (_, j) => ({ j, d: Math.abs(y - (j + 0.5) * spacing) })).sort(
      (p, q) => p.d - q.d,
    );
    for (let k = 0; k < influences; k++) {
      const { j, d } = ranked[k]!;
      jointIndices.push(j);
      weights.push(Math.exp(-((d / spacing) ** 2)));
    }
  }
  const targets = morphTargets ? barMorphTargets(positions) : undefined;
  return new Mesh({
    name: `bar-${influences}`,
    positions,
    normals,
    indices,
    skin: { joints: jointIndices, weights },
    ...(targets ? { morphTargets: targets } : {}),
  });
}

/** Two targets: a shear of the top along +x, and a bulge of the middle in z. */
export function barMorphTargets(positions: readonly number[]): { positions: number[] }[] {
  const shear: number[] = [];
  const bulge: number[] = [];
  for (let v = 0; v < positions.length / 3; v++) {
    const y = positions[3 * v + 1]! / BAR.length;
    const z = positions[3 * v + 2]!;
    shear.push(0.8 * y * y, 0, 0);
    bulge.push(0, 0, Math.sign(z) * 0.5 * Math.sin(Math.PI * y));
  }
  return [{ positions: shear }, { positions: bulge }];
}

/** The joint chain of the bar: joint 0 at the root, each next one `spacing` further up its parent's y. */
export function barSkeleton(): { skeleton: Skeleton; joints: Transform[] } {
  const spacing = BAR.length / BAR.joints;
  const joints = Array.from({ length: BAR.joints }, (_, j) => Transform.translate(0, j === 0 ? 0 : spacing, 0));
  const inverse: number[] = [];
  for (let j = 0; j < BAR.joints; j++)
    inverse.push(...mat4.fromTranslation(new Float64Array(16), [0, -j * spacing, 0]));
  const skeleton = new Skeleton({
    name: 'bar',
    joints,
    parents: joints.map((_, j) => j - 1),
    inverseBindMatrices: inverse,
  });
  return { skeleton, joints };
}

/** Bends the chain: every joint turns by `angle` about z (and a little about x), the root also moves by `offset`. */
export function bendBar(
  joints: readonly Transform[],
  angle: number,
  offset: readonly [number, number, number] = [0, 0, 0],
): void {
  const spacing = BAR.length / BAR.joints;
  joints.forEach((joint, j) => {
    const m = mat4.fromTranslation(new Float64Array(16), j === 0 ? offset : [0, spacing, 0]);
    mat4.rotateZ(m, m, angle);
    mat4.rotateX(m, m, angle * 0.3);
    joint.matrix = m;
  });
}
