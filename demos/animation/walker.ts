/**
 * A walking figure for the animation page: a procedural humanoid (torso, head, arms
 * and legs as surfaces of revolution) skinned to a Skeleton of eleven joints, each
 * vertex bound to one or two joints so knees, elbows and the waist bend smoothly, and
 * a walk clip: legs and arms swing in opposition, knees bend on the forward swing, the
 * hips bob twice a stride, and the whole figure walks a circle.
 */
import { AnimationClip, Mesh, Shape, Skeleton, Transform, type MaterialOptions } from '../../src/index.js';

/** The joints: name, parent, and the bind-pose position in the figure's frame (metres, y up, facing +z). */
const JOINTS: readonly { name: string; parent: number; at: [number, number, number] }[] = [
  { name: 'hips', parent: -1, at: [0, 0.95, 0] },
  { name: 'chest', parent: 0, at: [0, 1.22, 0] },
  { name: 'head', parent: 1, at: [0, 1.52, 0] },
  { name: 'left thigh', parent: 0, at: [0.1, 0.92, 0] },
  { name: 'left shin', parent: 3, at: [0.1, 0.5, 0] },
  { name: 'right thigh', parent: 0, at: [-0.1, 0.92, 0] },
  { name: 'right shin', parent: 5, at: [-0.1, 0.5, 0] },
  { name: 'left upper arm', parent: 1, at: [0.23, 1.42, 0] },
  { name: 'left forearm', parent: 7, at: [0.23, 1.16, 0] },
  { name: 'right upper arm', parent: 1, at: [-0.23, 1.42, 0] },
  { name: 'right forearm', parent: 9, at: [-0.23, 1.16, 0] },
];

/**
 * A part: a surface of revolution about a vertical axis through (x, z), from `top` down
 * to `bottom`, of radius `radius(t)` (t from 0 at the top to 1 at the bottom; 0 at both
 * ends closes it); a vertex at height y is bound to the upper joint above `bend` + `blend`,
 * to the lower one below `bend` − `blend`, and to both in between.
 */
interface Part {
  x: number;
  z: number;
  top: number;
  bottom: number;
  radius: (t: number) => number;
  upper: number;
  lower?: number;
  bend?: number;
  blend?: number;
}

/** A profile that rounds off at both ends: full radius `r` (to `r2` at the bottom) between. */
const rounded =
  (r: number, r2 = r, cap = 0.12) =>
  (t: number) => {
    const body = r + (r2 - r) * t;
    const end = Math.min(t, 1 - t) / cap;
    return end >= 1 ? body : body * Math.sqrt(Math.max(0, end * (2 - end)));
  };

const PARTS: readonly Part[] = [
  // Torso: hips below the waist, chest above, blended across it.
  {
    x: 0,
    z: 0,
    top: 1.46,
    bottom: 0.84,
    radius: rounded(0.15, 0.13, 0.2),
    upper: 1,
    lower: 0,
    bend: 1.08,
    blend: 0.08,
  },
  { x: 0, z: 0, top: 1.74, bottom: 1.46, radius: rounded(0.1, 0.1, 0.5), upper: 2 },
  {
    x: 0.1,
    z: 0,
    top: 0.92,
    bottom: 0.04,
    radius: rounded(0.07, 0.045, 0.08),
    upper: 3,
    lower: 4,
    bend: 0.5,
    blend: 0.06,
  },
  {
    x: -0.1,
    z: 0,
    top: 0.92,
    bottom: 0.04,
    radius: rounded(0.07, 0.045, 0.08),
    upper: 5,
    lower: 6,
    bend: 0.5,
    blend: 0.06,
  },
  {
    x: 0.23,
    z: 0,
    top: 1.46,
    bottom: 0.9,
    radius: rounded(0.05, 0.035, 0.1),
    upper: 7,
    lower: 8,
    bend: 1.16,
    blend: 0.05,
  },
  {
    x: -0.23,
    z: 0,
    top: 1.46,
    bottom: 0.9,
    radius: rounded(0.05, 0.035, 0.1),
    upper: 9,
    lower: 10,
    bend: 1.16,
    blend: 0.05,
  },
];

const RINGS = 24,
  SIDES = 14;

function figureMesh(): Mesh {
  const positions: number[] = [],
    normals: number[] = [],
    indices: number[] = [],
    joints: number[] = [],
    weights: number[] = [];
  for (const part of PARTS) {
    const base = positions.length / 3;
    const height = part.top - part.bottom;
    for (let r = 0; r <= RINGS; r++) {
      const t = r / RINGS;
      const y = part.top - t * height;
      const radius = part.radius(t);
      // The profile's slope tilts the normal: dr/dy by a central difference.
      const dt = 1e-3;
      const slope = (part.radius(Math.max(t - dt, 0)) - part.radius(Math.min(t + dt, 1))) / (2 * dt * height);
      let lower = 0;
      if (part.lower !== undefined) {
        const blend = part.blend ?? 0.05;
        lower = Math.min(Math.max((part.bend! + blend - y) / (2 * blend), 0), 1);
      }
      for (let k = 0; k <= SIDES; k++) {
        const phi = ((k % SIDES) / SIDES) * 2 * Math.PI;
        const c = Math.cos(phi),
          s = Math.sin(phi);
        positions.push(part.x + radius * c, y, part.z - radius * s);
        const length = Math.hypot(1, slope);
        // At a closed end the ring is a point: its normal points along the axis.
        if (radius < 1e-6) normals.push(0, r === 0 ? 1 : -1, 0);
        else normals.push(c / length, -slope / length, -s / length);
        joints.push(part.upper, part.lower ?? part.upper, 0, 0);
        weights.push(1 - lower, lower, 0, 0);
      }
    }
    for (let r = 0; r < RINGS; r++)
      for (let k = 0; k < SIDES; k++) {
        const a = base + r * (SIDES + 1) + k,
          b = a + SIDES + 1;
        indices.push(a, a + 1, b + 1, a, b + 1, b);
      }
  }
  return new Mesh({ name: 'walker', positions, normals, indices, skin: { joints, weights } });
}

const about = (axis: 'x' | 'y', angle: number): number[] =>
  axis === 'x' ? [Math.sin(angle / 2), 0, 0, Math.cos(angle / 2)] : [0, Math.sin(angle / 2), 0, Math.cos(angle / 2)];

/** One stride in seconds; the circle takes `CIRCLE` s. Both divide 24 s, as the page's other clips do. */
const STRIDE = 1.2,
  CIRCLE = 8;

/** The figure, its place on the circle (animated), and its clips: the stride, and the way round. */
export function walker(options: { radius: number; scale: number; material: MaterialOptions }): {
  nodes: (Transform | Shape)[];
  clips: AnimationClip[];
} {
  const joints = JOINTS.map(({ name, parent, at }) => {
    const from = parent < 0 ? [0, 0, 0] : JOINTS[parent]!.at;
    return Transform.translate(at[0] - from[0]!, at[1] - from[1]!, at[2] - from[2]!, { name: `walker ${name}` });
  });
  const skeleton = new Skeleton({
    name: 'walker',
    joints,
    parents: JOINTS.map((j) => j.parent),
    inverseBindMatrices: JOINTS.flatMap(({ at }) => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -at[0], -at[1], -at[2], 1]),
  });
  const around = new Transform(undefined, { name: 'walker around' });
  // Facing +z at (radius, 0, 0) while the circle turns about +y would walk backwards: turned to face −z.
  const nodes = [
    around,
    Transform.compose({
      translation: [options.radius, 0, 0],
      rotation: about('y', Math.PI),
      scale: options.scale,
    }),
    new Shape(figureMesh(), { name: 'walker', skeleton, material: options.material }),
  ];
  const times = [0, 0.25, 0.5, 0.75, 1].map((f) => f * STRIDE);
  // Phase k of the stride: 0 left leg forward, 2 right leg forward.
  const swing = (amplitude: number, phase: number) =>
    [0, 1, 2, 3, 4].flatMap((k) => about('x', -amplitude * Math.cos(((k + phase) * Math.PI) / 2)));
  // The shin bends while its leg swings forward (phases 1 → 2 of its own cycle), nearly straight otherwise.
  const knee = (phase: number) => [0, 1, 2, 3, 4].flatMap((k) => about('x', [0.3, 0.75, 0.1, 0.15][(k + phase) % 4]!));
  // A quarter turn per key: slerp takes the short way.
  const round = new AnimationClip(
    [
      {
        target: around,
        path: 'rotation',
        sampler: {
          times: [0, 1, 2, 3, 4].map((k) => (k * CIRCLE) / 4),
          values: [0, 1, 2, 3, 4].flatMap((k) => about('y', (k * Math.PI) / 2)),
        },
      },
    ],
    { name: 'walk around' },
  );
  const stride = new AnimationClip(
    [
      {
        target: joints[0]!,
        path: 'translation',
        // Lowest with both feet down (phases 0 and 2), highest passing over the standing leg.
        sampler: { times, values: [0, 1, 2, 3, 4].flatMap((k) => [0, JOINTS[0]!.at[1] + (k % 2 ? 0.025 : -0.015), 0]) },
      },
      { target: joints[3]!, path: 'rotation', sampler: { times, values: swing(0.45, 0) } },
      { target: joints[5]!, path: 'rotation', sampler: { times, values: swing(0.45, 2) } },
      { target: joints[4]!, path: 'rotation', sampler: { times, values: knee(2) } },
      { target: joints[6]!, path: 'rotation', sampler: { times, values: knee(0) } },
      { target: joints[7]!, path: 'rotation', sampler: { times, values: swing(0.35, 2) } },
      { target: joints[9]!, path: 'rotation', sampler: { times, values: swing(0.35, 0) } },
    ],
    { name: 'stride' },
  );
  return { nodes, clips: [stride, round] };
}
