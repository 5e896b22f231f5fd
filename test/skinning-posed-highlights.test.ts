/**
 * Outlines, highlight marks and edge-enhancement geometry of a deforming shape read the
 * posed vertex buffer: a skinned and a morphed ball of 4751 vertices under a
 * Silhouette, a Halo or EdgeEnhancement (alone, with a shadow map, in a stencil and a
 * texture mirror) are posed once a frame for all their draws, outline draws counted.
 * The posed frame must equal, pixel for pixel, the frame a fresh renderer draws with
 * the deformation in each program (a renderer's first frame of a shape), and look like
 * the same ball posed on the CPU. The bind pose is the control.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { posedMesh } from '../src/scene/deformation.js';
import { sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Mesh } from '../src/scene/mesh.js';
import type { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import type { Skeleton } from '../src/scene/skeleton.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { effects, matrixCamera, sceneOf, skinnedBall, subjectOf } from './helpers/combination-scene.js';
import { renderLinear } from './helpers/shadow-masks.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());
const size = 160;

/** A ball of 4751 vertices (more than the 4096 from which shapes are posed once); its skin or morph target bends the upper half. */
function ball(): ReturnType<typeof sphere> {
  return sphere({ radius: 0.7, widthSegments: 96, heightSegments: 48 });
}

/** Smooth 0 → 1 across the ball's middle, by height. */
function upper(y: number): number {
  const t = Math.min(1, Math.max(0, (y + 0.3) / 0.6));
  return t * t * (3 - 2 * t);
}

function skinned(): { mesh: Mesh; skeleton: Skeleton; weights: undefined } {
  return { ...skinnedBall(0.7, 96), weights: undefined };
}

/** The upper half pushed sideways and swollen by one morph target, with normal deltas. */
function morphedBall(): { mesh: Mesh; skeleton: undefined; weights: number[] } {
  const b = ball();
  const positions: number[] = [];
  const normals: number[] = [];
  for (let v = 0; v < b.vertexCount; v++) {
    const w = upper(b.positions[3 * v + 1]!);
    positions.push(0.4 * w + 0.2 * w * b.positions[3 * v]!, 0.1 * w, 0.2 * w * b.positions[3 * v + 2]!);
    normals.push(0.3 * w, 0, 0);
  }
  const mesh = new Mesh({
    name: 'morphed ball',
    positions: b.positions,
    normals: b.normals!,
    uvs: b.uvs!,
    indices: b.indices!,
    morphTargets: [{ positions, normals }],
    morphWeights: [0],
  });
  return { mesh, skeleton: undefined, weights: [0.8] };
}

/** Pixels whose colour differs by more than `tolerance` in a channel (linear). */
function differing(a: Float32Array, b: Float32Array, tolerance: number): number {
  let n = 0;
  for (let p = 0; p < a.length; p += 4)
    if (Math.max(Math.abs(a[p]! - b[p]!), Math.abs(a[p + 1]! - b[p + 1]!), Math.abs(a[p + 2]! - b[p + 2]!)) > tolerance)
      n++;
  return n;
}

const combinations = [
  ['Silhouette'],
  ['Silhouette', 'shadow map'],
  ['Silhouette', 'stencil mirror'],
  ['Silhouette', 'texture mirror'],
  ['Halo'],
  ['Halo', 'stencil mirror'],
  ['EdgeEnhancement'],
];

describe('outlines, marks and edge geometry of a deforming shape read its posed vertices', () => {
  for (const deforming of [skinned, morphedBall])
    for (const names of combinations) {
      const label = `${deforming === skinned ? 'skinned' : 'morphed'} ball, ${names.join(' + ')}`;
      test(`${label}: posed once, the frame equals the frame deformed in each program and the CPU pose`, () => {
        const chosen = names.map((n) => effects.find((e) => e.name === n)!);
        const { mesh, skeleton, weights } = deforming();
        const scene = sceneOf(chosen);
        const subject = subjectOf(scene);
        subject.geometry = mesh;
        if (skeleton) subject.skeleton = skeleton;
        const renderer = new Renderer(device);
        const fresh = new Renderer(device);
        try {
          // A first frame in another pose (deformed per program), then the pose under test (posed once).
          const joint = skeleton?.joints[1];
          const pose = joint && Float64Array.from(joint.matrix);
          if (joint) joint.matrix = Transform.translate(0.2, 0.3, 0).matrix;
          if (weights) subject.morphWeights = [0.3];
          renderLinear(device, renderer, scene, matrixCamera, size, size);
          assert.match(renderer.explain(), /1 deforming shape instance deformed in each draw's program/);
          if (joint) joint.matrix = pose!;
          if (weights) subject.morphWeights = weights;
          const once = renderLinear(device, renderer, scene, matrixCamera, size, size).data;
          const explained = renderer.explain();
          assert.match(
            explained,
            /1 deforming shape instance posed once this frame by transform feedback \(1 posing draw, 4751 vertices/,
          );
          if (names.includes('Silhouette')) assert.match(explained, /outline normals posed too for the 1 outlined/);
          // A halo's edge quads need both faces of each edge: they keep the CPU pose, and explain() says so.
          if (names.includes('Halo'))
            assert.match(
              explained,
              /edge quads \(Halo, TextureEdges\) of 1 deforming shape instance drawn from the pose computed on the CPU/,
            );
          const perProgram = renderLinear(device, fresh, scene, matrixCamera, size, size).data;
          assert.match(fresh.explain(), /deformed in each draw's program/);
          const cpuScene = sceneOf(chosen);
          subjectOf(cpuScene).geometry = posedMesh(mesh, skeleton, weights, 'posed ball');
          const cpu = renderLinear(device, fresh, cpuScene, matrixCamera, size, size).data;
          const bindScene = sceneOf(chosen);
          subjectOf(bindScene).geometry = mesh;
          const bind = renderLinear(device, fresh, bindScene, matrixCamera, size, size).data;
          const againstPerProgram = differing(once, perProgram, 0);
          const againstCpu = differing(once, cpu, 0.03);
          const control = differing(bind, cpu, 0.03);
          console.log(
            `${label}: posed once vs deformed per program: ${againstPerProgram} of ${size * size} px differ at all; vs the CPU pose ${againstCpu} by > 0.03; the bind pose differs from the CPU pose in ${control}`,
          );
          assert.ok(control > 0.01 * size * size, `the bind pose looks like the posed ball (${control} px)`);
          assert.equal(againstPerProgram, 0, `${againstPerProgram} pixels differ from the frame deformed per program`);
          assert.ok(againstCpu <= 0.003 * size * size, `${againstCpu} pixels differ from the CPU pose`);
        } finally {
          renderer.dispose();
          fresh.dispose();
        }
      });
    }
});

test('a shape outlined in every other frame (two scenes in turn) is posed once a frame, and a still pose poses nothing', () => {
  const outlined = sceneOf(['Silhouette', 'shadow map'].map((n) => effects.find((e) => e.name === n)!));
  const plain = sceneOf([effects.find((e) => e.name === 'shadow map')!]);
  const { mesh, skeleton } = skinned();
  const subject = subjectOf(outlined);
  subject.geometry = mesh;
  subject.skeleton = skeleton;
  // The same shape stands in both scenes.
  const stand = (scene: Scene): void => {
    const pending: Group[] = scene.children.filter((n): n is Group => n instanceof Group);
    while (pending.length > 0) {
      const group = pending.pop()!;
      const index = group.children.findIndex((n) => n instanceof Shape && n.name === 'subject');
      if (index >= 0) {
        group.remove(group.children[index]!);
        group.insert(index, subject);
        return;
      }
      pending.push(...group.children.filter((n): n is Group => n instanceof Group));
    }
    throw new Error('no subject');
  };
  stand(plain);
  const renderer = new Renderer(device);
  const fresh = new Renderer(device);
  try {
    const posings: number[] = [];
    let worst = 0;
    for (let k = 0; k < 8; k++) {
      skeleton.joints[1]!.matrix = Transform.compose({ translation: [0.3, 0.1 + 0.02 * k, 0.15] }).matrix;
      const scene = k % 2 === 0 ? outlined : plain;
      const frame = renderLinear(device, renderer, scene, matrixCamera, size, size).data;
      const explained = renderer.explain();
      const m = /\((\d+) posing draws?/.exec(explained);
      posings.push(m ? Number(m[1]) : 0);
      if (k >= 2)
        worst = Math.max(worst, differing(frame, renderLinear(device, fresh, scene, matrixCamera, size, size).data, 0));
    }
    // A still pose: nothing is posed, and explain() does not say outline normals were.
    renderLinear(device, renderer, outlined, matrixCamera, size, size);
    renderLinear(device, renderer, outlined, matrixCamera, size, size);
    const still = renderer.explain();
    console.log(
      `posings per frame, outlined and plain in turn: ${posings.join(', ')}; worst ${worst} px from per-program frames; still: ${/posed once[^)]*\)/.exec(still)?.[0]}`,
    );
    assert.equal(worst, 0);
    // Frames 0–1 warm up (deformed per program, then posed); from then on one posing a frame.
    assert.deepEqual(posings.slice(2), [1, 1, 1, 1, 1, 1]);
    assert.match(still, /no posing draw/);
    assert.doesNotMatch(still, /outline normals posed too/);
  } finally {
    renderer.dispose();
    fresh.dispose();
  }
});
