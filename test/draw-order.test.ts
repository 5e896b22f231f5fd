/**
 * Front-to-back draw lists: once a scene and its view stood, the main pass's recorded
 * list draws opaque shapes nearest first where no two of them can tie in depth, so the
 * depth test rejects what they hide before it is shaded; shapes whose bounds touch keep
 * their traversal order. The listed frames equal the traversal-order frame pixel for
 * pixel.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { compareImages } from './helpers/image-compare.js';

const size = 96;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const floor = (name: string, width = 6, diffuse: [number, number, number] = [0.7, 0.7, 0.68], segments = 1) =>
  new Group([
    Transform.rotate(-Math.PI / 2, [1, 0, 0]),
    new Shape(plane({ width, height: width, widthSegments: segments }), { name, material: { diffuse } }),
  ]);
const camera = new PerspectiveCamera({ position: [0, 4, 5], target: [0, 0, 0], fovY: 0.8, near: 0.1, far: 30 });

/** Renders four frames (the fourth runs from a list) and returns each frame's index counts in draw order and pixels. */
function frames(scene: Scene): { counts: number[][]; images: Uint8Array[]; listed: number } {
  const renderer = new Renderer(device);
  const gl = device.gl;
  const drawElements = gl.drawElements;
  const counts: number[][] = [];
  const images: Uint8Array[] = [];
  let current: number[] = [];
  gl.drawElements = (mode, count, type, offset) => {
    current.push(count);
    drawElements.call(gl, mode, count, type, offset);
  };
  try {
    for (let frame = 0; frame < 4; frame++) {
      current = [];
      renderer.render(scene, camera);
      counts.push(current);
      images.push(device.readPixels());
    }
    return { counts, images, listed: renderer.stats.drawListPasses };
  } finally {
    gl.drawElements = drawElements;
    renderer.dispose();
  }
}

function sameAsTraversalOrder(name: string, images: readonly Uint8Array[]): void {
  for (let frame = 1; frame < images.length; frame++)
    compareImages(
      { width: size, height: size, data: images[frame]! },
      { width: size, height: size, data: images[0]! },
      { name: `draw-order ${name} frame ${frame}`, threshold: 0, includeAA: true, maxRmse: 0 },
    );
}

test('a listed frame draws a floor after the boxes standing clear above it, with the same image', () => {
  // Boxes 0.3 high with their bottoms 0.05 above the floor, in rows from the back to the front.
  const boxes = Array.from(
    { length: 9 },
    (_, i) =>
      new Group([Transform.translate((i % 3) - 1, 0.2, Math.floor(i / 3) - 1), new Shape(box({ size: 0.3 }))], {
        name: `box ${i}`,
      }),
  );
  const scene = new Scene([
    new AmbientLight({ intensity: 0.2 }),
    new DirectionalLight({ direction: [-0.3, -1, -0.4], intensity: 0.8 }),
    floor('floor'),
    ...boxes,
  ]);
  const { counts, images, listed } = frames(scene);
  assert.equal(listed, 1, 'the fourth frame runs from a list');
  assert.deepEqual(counts[0], [6, ...Array(9).fill(36)], 'traversal order: the floor first');
  assert.deepEqual(counts[3], [...Array(9).fill(36), 6], 'the list: the floor last');
  sameAsTraversalOrder('floor and boxes', images);
});

test('shapes whose bounds touch keep their traversal order: of two coplanar floors the first drawn still wins', () => {
  // A smaller floor in the larger one's plane ends nearer the camera: sorted alone, it would go first and win the ties.
  const scene = new Scene([
    new AmbientLight({ intensity: 0.2 }),
    new DirectionalLight({ direction: [-0.3, -1, -0.4], intensity: 0.8 }),
    floor('large floor', 6, [0.9, 0.1, 0.1]),
    // Two segments (12 indices), so that its draw is told from the large floor's.
    floor('small floor', 2, [0.1, 0.9, 0.1], 2),
    new Group([Transform.translate(0, 1.5, 2), new Shape(box({ size: 0.3 }), { name: 'box' })]),
  ]);
  const { counts, images, listed } = frames(scene);
  assert.equal(listed, 1, 'the fourth frame runs from a list');
  // The box, clear of both, moves to the front; the floors stay in their order.
  assert.deepEqual(counts[0], [6, 12, 36], 'traversal order');
  assert.deepEqual(counts[3], [36, 6, 12], 'the list');
  sameAsTraversalOrder('coplanar floors', images);
});
