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
import { renderIdBuffer, type IdBuffer } from '../src/techniques/picking/id-pass.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { Scene } from '../src/scene/scene.js';
import { cpuTwin, sampleCameras } from './helpers/deformed-scenes.js';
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
  times: readonly number[],
  expect: { shapes: number; skinned: boolean; morphed: boolean },
) {
  const { name, model } = await sample(relativePath);
  const camera = sampleCameras[name]!();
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
    const cpu = renderIdBuffer(device, cpuTwin(model.root), camera, options);
    const rest = renderIdBuffer(device, cpuTwin(model.root, false), camera, options);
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
  await playsLikeTheCpuPose('glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf', [0.8, 1.7, 2.9, 3.6], {
    shapes: 1,
    skinned: false,
    morphed: true,
  });
});

test('SimpleSkin plays its joint rotation and matches the CPU-skinned strip', async () => {
  await playsLikeTheCpuPose('simple_skin/simple_skin.gltf', [1, 2.2, 3.4, 4.6], {
    shapes: 1,
    skinned: true,
    morphed: false,
  });
});
