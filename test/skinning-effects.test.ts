/**
 * A skinned subject under every effect of the combination matrix that can draw a
 * deforming shape (surface shaders, PBR, outlines, transparency, shadow maps, the
 * three kinds of mirror, a filter): the image equals the one of the same scene with
 * the subject's mesh posed on the CPU, so every program that draws it (lit, bumped,
 * NPR, PBR, peeled, the shadow-map depth, mirrors' views, cube faces, silhouette marks,
 * edge-enhancement geometry) deforms it. Each case also renders the bind pose: a
 * program that ignored the skin would draw that instead.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { posedMesh } from '../src/scene/deformation.js';
import type { Mesh } from '../src/scene/mesh.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { effects, matrixCamera, sceneOf, skinnedBall, subjectOf, type Effect } from './helpers/combination-scene.js';
import { renderLinear } from './helpers/shadow-masks.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());
const size = 160;

/** Pixels whose colour differs by more than 0.03 in a channel (linear). */
function differing(a: Float32Array, b: Float32Array): number {
  let n = 0;
  for (let p = 0; p < a.length; p += 4) {
    if (Math.max(Math.abs(a[p]! - b[p]!), Math.abs(a[p + 1]! - b[p + 1]!), Math.abs(a[p + 2]! - b[p + 2]!)) > 0.03) n++;
  }
  return n;
}

const pbr: Effect = {
  name: 'PBRShading',
  category: 'PR surface',
  family: 'surface',
  named: /PBR/,
  shapes: [],
  declare: (d) => {
    d.subject.push(new PBRShading({ name: 'plastic', metallic: 0.3, roughness: 0.4 }));
  },
};

/** Effects that refuse deforming shapes (shadow volumes, CSG), and accumulating effects (slow, same programs). */
const skipped = new Set(['shadow volume', 'CSG', 'DepthOfField', 'Stereo', 'Supersampling']);

describe('a skinned subject under every effect that draws it', () => {
  const { mesh, skeleton } = skinnedBall();
  const reference = posedMesh(mesh, skeleton, undefined, 'posed ball');
  // 4753 vertices: meshes of fewer than 4096 deform per draw however often they are drawn.
  const fine = skinnedBall(0.7, 96);
  const fineReference = posedMesh(fine.mesh, fine.skeleton, undefined, 'posed fine ball');
  for (const effect of [pbr, ...effects.filter((e) => !skipped.has(e.name))]) {
    test(`${effect.name}: the skinned subject looks like the CPU-posed one`, () => {
      const renderer = new Renderer(device);
      try {
        const render = (geometry: Mesh, skinned: boolean) => {
          const scene = sceneOf([effect]);
          const subject = subjectOf(scene);
          subject.geometry = geometry;
          if (skinned) subject.skeleton = skeleton;
          return renderLinear(device, renderer, scene, matrixCamera, size, size).data;
        };
        const gpu = render(mesh, true);
        const cpu = render(reference, false);
        const fineCpu = render(fineReference, false);
        const bind = render(mesh, false);
        // The same scene's second frame, after a pose change: a subject drawn more than once a frame is posed once for all its draws.
        const scene = sceneOf([effect]);
        const subject = subjectOf(scene);
        subject.geometry = fine.mesh;
        subject.skeleton = fine.skeleton;
        const joint = fine.skeleton.joints[1]!;
        const pose = Float64Array.from(joint.matrix);
        joint.matrix = Transform.translate(0.2, 0.3, 0).matrix;
        renderLinear(device, renderer, scene, matrixCamera, size, size);
        joint.matrix = pose;
        const second = renderLinear(device, renderer, scene, matrixCamera, size, size).data;
        const posedOnce = /posed once this frame/.test(renderer.explain());
        const wrong = differing(gpu, cpu);
        const wrongSecond = differing(second, fineCpu);
        const control = differing(bind, cpu);
        console.log(
          `${effect.name}: ${wrong} of ${size * size} pixels differ from the CPU pose by > 0.03, the second frame of a ball of 4753 vertices (${posedOnce ? 'posed once' : 'deformed per draw'}) ${wrongSecond}; the bind pose differs in ${control}`,
        );
        assert.ok(control > 0.01 * size * size, `${effect.name}: the bind pose looks like the posed subject`);
        assert.ok(wrong <= 0.003 * size * size, `${effect.name}: ${wrong} pixels differ`);
        assert.ok(
          wrongSecond <= 0.003 * size * size,
          `${effect.name}: ${wrongSecond} pixels of the second frame differ`,
        );
      } finally {
        renderer.dispose();
      }
    });
  }
});

describe('a deforming shape given another mesh', () => {
  for (const name of ['Halo', 'TextureEdges']) {
    test(`${name}: the edges follow the new mesh, not the old one's edge list`, () => {
      const effect = effects.find((e) => e.name === name)!;
      const first = skinnedBall(0.7, 32);
      const second = skinnedBall(0.55, 12);
      // Both meshes are new, so both are at version 0: only their identity tells them apart.
      assert.equal(first.mesh.version, second.mesh.version);
      const renderer = new Renderer(device);
      const fresh = new Renderer(device);
      try {
        const scene = sceneOf([effect]);
        const subject = subjectOf(scene);
        subject.geometry = first.mesh;
        subject.skeleton = first.skeleton;
        const before = renderLinear(device, renderer, scene, matrixCamera, size, size).data;
        subject.geometry = second.mesh;
        subject.skeleton = second.skeleton;
        const swapped = renderLinear(device, renderer, scene, matrixCamera, size, size).data;
        const reference = renderLinear(device, fresh, scene, matrixCamera, size, size).data;
        const wrong = differing(swapped, reference);
        const control = differing(before, reference);
        console.log(
          `${name}: after the swap ${wrong} of ${size * size} px differ from a fresh renderer's frame; the first mesh's frame differs in ${control}`,
        );
        assert.ok(control > 0.01 * size * size, `${name}: the two meshes look alike`);
        assert.equal(wrong, 0, `${name}: ${wrong} pixels differ after the mesh was replaced`);
      } finally {
        renderer.dispose();
        fresh.dispose();
      }
    });
  }
});
