/**
 * A static scene drawn again and again keeps nothing per frame: after a warm-up, the
 * heap left after a full collection grows by less than 1 MB over 1,000 frames.
 * Measured, not timed: a leak of one 16-byte object per draw of this scene (201 draws)
 * would add 3.2 MB over those frames; what does grow without a leak is the optimising
 * compiler's code and feedback for the frame's functions (0–250 KB per 1,000 frames
 * in the first few thousand, measured).
 */
import { mat4 } from 'gl-matrix';
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { setFlagsFromString } from 'node:v8';
import { runInNewContext } from 'node:vm';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, PointLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';

// A full collection on demand; the flag must be set before the context that exposes gc() is made.
setFlagsFromString('--expose-gc');
const collect = runInNewContext('gc') as () => void;

const device = createHeadlessDevice(16, 16);
after(() => device.dispose());

function manyBoxes(): Scene {
  const cube = box(0.3);
  const boxes: Group[] = [];
  for (let i = 0; i < 200; i++) {
    const hue = (i * 0.618034) % 1;
    const at = mat4.fromTranslation(mat4.create(), [(i % 20) * 0.4 - 4, 0.15, Math.floor(i / 20) * 0.4 - 2]);
    const material = { diffuse: [0.3 + 0.6 * hue, 0.5, 0.9 - 0.6 * hue] as const, shininess: 32 };
    boxes.push(new Group([new Transform([...at]), new Shape(cube, { material })]));
  }
  return new Scene([
    new AmbientLight({ intensity: 0.1 }),
    new DirectionalLight({ direction: [-0.4, -1, -0.5], intensity: 0.8 }),
    new PointLight({ intensity: 10, position: [-3, 2.5, 2] }),
    new Group([
      new Transform([...mat4.fromRotation(mat4.create(), -Math.PI / 2, [1, 0, 0])]),
      new Shape(plane({ width: 12, height: 12 })),
    ]),
    ...boxes,
  ]);
}

test('a static scene of 201 draws grows the heap by less than 1 MB over 1,000 frames', () => {
  const renderer = new Renderer(device);
  after(() => renderer.dispose());
  const scene = manyBoxes();
  const camera = new PerspectiveCamera({ position: [0, 9, 10], target: [0, 0, 0], fovY: 0.8, near: 0.1, far: 60 });
  // Warm-up: programs, vertex arrays, placement caches and light sets are made in the
  // first frames, the optimising compiler's code in the first thousands.
  for (let i = 0; i < 600; i++) renderer.render(scene, camera);
  assert.equal(renderer.stats.drawCalls, 201);
  collect();
  const before = process.memoryUsage().heapUsed;
  for (let i = 0; i < 1000; i++) renderer.render(scene, camera);
  device.readPixels(0, 0, 1, 1);
  collect();
  const growth = process.memoryUsage().heapUsed - before;
  console.log(`heap growth over 1,000 frames of 201 draws: ${(growth / 1024).toFixed(1)} KB`);
  assert.ok(growth < 1024 * 1024, `the heap grew by ${(growth / 1024).toFixed(1)} KB over 1,000 static frames`);
});
