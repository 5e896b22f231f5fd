/**
 * `renderer.invalidate()`: cached shadow maps and environment cubes are rendered again
 * on the next frame, and show what they showed.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, PointLight } from '../src/scene/light.js';
import { EnvironmentMirror, Mirrored } from '../src/scene/mirror.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { compareImages } from './helpers/image-compare.js';

const size = 96;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

test('after invalidate() a static scene renders its shadow maps and environment cube again, to the same image', () => {
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.3, -1, -0.4], intensity: 0.7 });
  sun.shadow = { technique: 'shadow-map', mapSize: 256 };
  const lamp = new PointLight({ name: 'lamp', position: [1.5, 2.5, 1], intensity: 6 });
  lamp.shadow = { technique: 'shadow-map', mapSize: 256 };
  const ball = new EnvironmentMirror({ name: 'ball', size: 32, brightness: 0.8 });
  const scene = new Scene(
    [
      new AmbientLight({ intensity: 0.2 }),
      sun,
      lamp,
      new ShadowCasting({ light: sun }),
      new Shadowed({ light: sun }),
      new ShadowCasting({ light: lamp }),
      new Shadowed({ light: lamp }),
      new Mirrored({ mirror: ball }),
      new Group([Transform.rotate(-Math.PI / 2, [1, 0, 0]), new Shape(plane({ width: 5, height: 5 }))]),
      new Group([
        Transform.translate(0.8, 0.3, 0),
        new Shape(box({ size: 0.6 }), { material: { diffuse: [0.2, 0.6, 0.9] } }),
      ]),
      new Group([Transform.translate(-0.6, 0.5, 0.2), ball, new Shape(sphere({ radius: 0.5 }), { name: 'ball' })]),
    ],
    { background: [0.3, 0.4, 0.6, 1] },
  );
  const camera = new PerspectiveCamera({ position: [2.5, 2.5, 3.5], target: [0, 0.3, 0], fovY: 0.8 });
  const renderer = new Renderer(device);
  renderer.render(scene, camera);
  const rendered = renderer.stats.dynamicTextureRenders;
  const first = device.readPixels();
  renderer.render(scene, camera);
  const cached = renderer.stats.dynamicTextureRenders;
  renderer.invalidate();
  renderer.render(scene, camera);
  const again = renderer.stats.dynamicTextureRenders;
  console.log(
    `dynamic textures rendered: ${rendered} on the first frame, ${cached} on the second, ${again} after invalidate()`,
  );
  assert.equal(rendered, 3, 'two shadow maps and one cube on the first frame');
  assert.equal(cached, 0, 'nothing is rendered again while the scene stands still');
  assert.equal(again, rendered, 'invalidate() renders every one of them again');
  renderer.render(scene, camera);
  assert.equal(renderer.stats.dynamicTextureRenders, 0, 'and the frame after is cached again');
  compareImages(
    { width: size, height: size, data: device.readPixels() },
    { width: size, height: size, data: first },
    { name: 'invalidate-same-image', threshold: 0, includeAA: true, maxRmse: 0 },
  );
  renderer.dispose();
});
