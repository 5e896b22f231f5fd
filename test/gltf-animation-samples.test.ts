/**
 * The Khronos animation sample models (from Debian's assimp-testmodels):
 * AnimatedMorphCube (two morph targets, a weights animation) and SimpleSkin (a strip
 * bound to two joints, a rotation animation). Each imports without warnings and plays
 * with an AnimationPlayer; at several times the GPU's frame (ids and view depths per
 * pixel) matches the same mesh posed or blended on the CPU with `posedMesh`, placed
 * where the GPU's shape is, and differs from the rest pose.
 */
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import { after, test } from 'node:test';
import { loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { inspect } from '../src/techniques/core/inspection.js';
import { renderIdBuffer, type IdBuffer } from '../src/techniques/picking/id-pass.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { posedMesh } from '../src/scene/deformation.js';
import { Group } from '../src/scene/group.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { khronosSample } from './helpers/khronos-samples.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());
const size = 160;

/** A .gltf sample with the buffers it names beside it. */
async function sample(relativePath: string) {
  const path = khronosSample(relativePath);
  const bytes = new Uint8Array(readFileSync(path));
  const json = JSON.parse(new TextDecoder().decode(bytes)) as { buffers?: { uri?: string }[] };
  const resources: Record<string, Uint8Array> = {};
  for (const { uri } of json.buffers ?? [])
    if (uri && !uri.startsWith('data:')) resources[uri] = new Uint8Array(readFileSync(join(dirname(path), uri)));
  return { name: basename(path), model: await loadGLTF(bytes, { resources }) };
}

/** The scene's shapes as posed on the CPU (or left at rest), each in its world frame. */
function cpuScene(root: SceneNode, pose: boolean): Scene {
  return new Scene(
    inspect(root).shapes.map(
      ({ shape, worldMatrix }) =>
        new Group([
          new Transform(worldMatrix),
          new Shape(pose ? posedMesh(shape.geometry, shape.skeleton, shape.morphWeights) : shape.geometry),
        ]),
    ),
  );
}

interface Comparison {
  covered: number;
  differ: number;
  worstDepth: number;
}

function compare(a: IdBuffer, b: IdBuffer): Comparison {
  let covered = 0,
    differ = 0,
    worstDepth = 0;
  for (let p = 0; p < a.ids.length; p++) {
    const inA = a.ids[p]! >= 0,
      inB = b.ids[p]! >= 0;
    if (inA || inB) covered++;
    if (inA !== inB) differ++;
    else if (inA) worstDepth = Math.max(worstDepth, Math.abs(a.viewDepth[p]! - b.viewDepth[p]!));
  }
  return { covered, differ, worstDepth };
}

/** Depth differs from the rest pose by more than this where a pixel counts as moved. */
const MOVED_DEPTH = 1e-3;

function movedPixels(a: IdBuffer, b: IdBuffer): number {
  let n = 0;
  for (let p = 0; p < a.ids.length; p++) {
    const inA = a.ids[p]! >= 0,
      inB = b.ids[p]! >= 0;
    if (inA !== inB || (inA && Math.abs(a.viewDepth[p]! - b.viewDepth[p]!) > MOVED_DEPTH)) n++;
  }
  return n;
}

async function playsLikeTheCpuPose(
  relativePath: string,
  camera: PerspectiveCamera,
  times: readonly number[],
  expect: { shapes: number; skinned: boolean; morphed: boolean },
) {
  const { name, model } = await sample(relativePath);
  assert.deepEqual(model.warnings, [], `${name} imports with warnings`);
  assert.equal(model.shapes.length, expect.shapes);
  assert.equal(
    model.shapes.some((s) => s.skeleton !== undefined),
    expect.skinned,
    `${name}: skinned`,
  );
  assert.equal(
    model.shapes.some((s) => (s.geometry.morphTargets?.length ?? 0) > 0),
    expect.morphed,
    `${name}: morph targets`,
  );
  const [clip] = model.animations;
  assert.ok(clip, `${name} has no animation`);
  const player = new AnimationPlayer();
  player.action(clip).play();
  const root = new Scene([model.root]);
  const options = { width: size, height: size };
  for (const time of times) {
    player.time = time;
    const gpu = renderIdBuffer(device, root, camera, options);
    const cpu = renderIdBuffer(device, cpuScene(model.root, true), camera, options);
    const rest = renderIdBuffer(device, cpuScene(model.root, false), camera, options);
    const { covered, differ, worstDepth } = compare(gpu, cpu);
    const moved = movedPixels(gpu, rest);
    console.log(
      `${name} at ${time} s: ${differ} of ${covered} covered px differ from the CPU pose in coverage, worst view depth difference ${worstDepth.toExponential(2)}; ${moved} px moved from the rest pose`,
    );
    assert.ok(covered > 1500, `${name} at ${time} s: only ${covered} px covered`);
    // Coverage: rasterising the same triangles from matrices rounded differently flips a few edge pixels.
    assert.ok(differ <= 0.005 * covered, `${name} at ${time} s: ${differ} px differ in coverage`);
    assert.ok(worstDepth < 1e-3, `${name} at ${time} s: view depth differs by ${worstDepth}`);
    assert.ok(moved > 0.05 * covered, `${name} at ${time} s: only ${moved} px moved from the rest pose`);
  }
}

test('AnimatedMorphCube plays its weights animation and matches the CPU-blended cube', async () => {
  await playsLikeTheCpuPose(
    'glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf',
    new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [3.5, 3, 6], target: [0, 0.4, 0] }),
    [0.8, 1.7, 2.9, 3.6],
    { shapes: 1, skinned: false, morphed: true },
  );
});

test('SimpleSkin plays its joint rotation and matches the CPU-skinned strip', async () => {
  await playsLikeTheCpuPose(
    'simple_skin/simple_skin.gltf',
    new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [0.6, 1.4, 4.5], target: [0.2, 1.1, 0] }),
    [1, 2.2, 3.4, 4.6],
    { shapes: 1, skinned: true, morphed: false },
  );
});
