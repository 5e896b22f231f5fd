/**
 * `explain()` names likely mistakes of attribute scope: an attribute that affects no
 * shape (a light, a `Mirrored`, a material placed after the shapes it was meant for),
 * and a planar mirror in effect on several shapes (a mirror at the top of a scene
 * turns the floor into a mirror too). A scene without such mistakes gets no line.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { DirectionalLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';

const device = createHeadlessDevice(32, 32);
const renderer = new Renderer(device);
after(() => {
  renderer.dispose();
  device.dispose();
});
const camera = new PerspectiveCamera({ position: [2, 3, 5], target: [0, 0, 0] });

function checks(scene: Scene): string[] {
  renderer.render(scene, camera);
  return renderer
    .explain()
    .split('\n')
    .filter((line) => line.startsWith('check: '));
}

test('a well-scoped mirror scene gets no check line', () => {
  const wall = new PlanarMirror({ name: 'wall' });
  const scene = new Scene([
    new DirectionalLight({ direction: [-1, -2, -1] }),
    new Mirrored({ mirror: wall }),
    new Shape(box(), { name: 'box' }),
    new Group([Transform.translate(0, 0, -2), wall, new Shape(plane({ width: 4, height: 2 }), { name: 'glass' })]),
  ]);
  assert.deepEqual(checks(scene), []);
});

test('a mirror at the top level, and a light and a Mirrored after every shape, are named', () => {
  const wall = new PlanarMirror({ name: 'wall' });
  const scene = new Scene([
    wall,
    new Shape(plane({ width: 4, height: 2 }), { name: 'surface' }),
    Transform.translate(0, -1, 0),
    new Shape(plane({ width: 6, height: 6 }), { name: 'floor' }),
    new Shape(box(), { name: 'box' }),
    new DirectionalLight({ name: 'late sun', direction: [-1, -2, -1] }),
    new Mirrored({ name: 'late mirrored', mirror: wall }),
    new Material({ name: 'late paint', diffuse: [1, 0, 0] }),
  ]);
  const lines = checks(scene);
  console.log(lines.join('\n'));
  assert.deepEqual(lines, [
    'check: DirectionalLight "late sun" affects no shape; an attribute affects only the shapes after it in its group (move it before them)',
    'check: Mirrored "late mirrored" affects no shape; an attribute affects only the shapes after it in its group (move it before them)',
    'check: Material "late paint" affects no shape; an attribute affects only the shapes after it in its group (move it before them)',
    'check: PlanarMirror "wall" is in effect on 1 shape that is not a flat facet (Shape "box"), of 3 it reaches; if only its surface should reflect, put the mirror and that surface in a group of their own',
  ]);
});

test('an overridden default material, and a mirror of several flat tiles, get no check line', () => {
  const tiles = new PlanarMirror({ name: 'tiles' });
  const scene = new Scene([
    new DirectionalLight({ direction: [-1, -2, -1] }),
    new Material({ name: 'default paint', diffuse: [0.5, 0.5, 0.5] }),
    new Group([new Material({ diffuse: [1, 0, 0] }), new Shape(box())]),
    new Group([new Material({ diffuse: [0, 0, 1] }), Transform.translate(2, 0, 0), new Shape(box())]),
    new Group([
      Transform.translate(0, 0, -2),
      tiles,
      new Shape(plane({ width: 1, height: 1 })),
      Transform.translate(1, 0, 0),
      new Shape(plane({ width: 1, height: 1 })),
    ]),
  ]);
  assert.deepEqual(checks(scene), []);
});

test('explain() after the scene changed says the checks were not made', () => {
  const sun = new DirectionalLight({ direction: [-1, -2, -1] });
  const scene = new Scene([sun, new Shape(box())]);
  renderer.render(scene, camera);
  scene.add(new Material({ diffuse: [1, 0, 0] }));
  assert.match(renderer.explain(), /check: not made \(the scene changed after the frame/);
});
