/**
 * The animation page's walking figure (demos/animation/walker.ts): played by its
 * stride clip, the GPU-skinned figure covers the pixels of the same mesh
 * posed on the CPU at every time tried, and the legs passing each other differ from the
 * legs furthest apart.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { walker } from '../demos/animation/walker.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { Group } from '../src/scene/group.js';
import { Scene } from '../src/scene/scene.js';
import { renderIdBuffer } from '../src/techniques/picking/id-pass.js';
import { compareCoverage, coverageOf, cpuTwin } from './helpers/deformed-scenes.js';

const device = createHeadlessDevice(64, 64);
after(() => device.dispose());
const size = 160;

test('the walking figure, played by its stride clip, renders like its CPU pose, and its limbs swing', () => {
  const { nodes, clips } = walker({ radius: 0, scale: 1, material: { diffuse: [0.8, 0.8, 0.8] } });
  const scene = new Scene([new Group(nodes)]);
  const player = new AnimationPlayer();
  // The stride only: the circle clip turns the figure rigidly, which would blur what the limbs do.
  const [stride] = clips;
  assert.equal(stride?.name, 'stride');
  player.action(stride).play();
  // From the side: the figure faces −z, its legs swing in the yz plane.
  const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 20, position: [3, 0.9, 0], target: [0, 0.9, 0] });
  const options = { width: size, height: size };
  const frames = [];
  for (const time of [0.3, 0.6, 0.75, 1.05]) {
    player.time = time;
    const gpu = coverageOf(renderIdBuffer(device, scene, camera, options));
    const cpu = coverageOf(renderIdBuffer(device, cpuTwin(scene), camera, options));
    const c = compareCoverage(gpu, cpu);
    console.log(
      `walker at ${time} s: ${c.differ} of ${c.covered} px differ from the CPU pose in coverage, worst view depth ${c.worstDepth.toExponential(2)}`,
    );
    assert.ok(c.covered > 1000, `only ${c.covered} px covered`);
    assert.ok(c.differ <= 0.005 * c.covered, `${c.differ} px differ from the CPU pose`);
    assert.ok(c.worstDepth < 1e-3, `view depth differs by ${c.worstDepth}`);
    frames.push(gpu);
  }
  // At 0.3 s the legs pass each other, at 0.6 s they are furthest apart.
  const swing = compareCoverage(frames[0]!, frames[1]!);
  console.log(`walker: ${swing.differ} px differ between 0.3 s and 0.6 s`);
  assert.ok(swing.differ > 0.05 * swing.covered, 'the limbs hardly move over half a stride');
});
