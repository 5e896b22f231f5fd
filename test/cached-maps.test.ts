/**
 * Cached shadow maps and environment cubes are rendered once for a static scene, and
 * `renderer.invalidateCachedMaps()` makes the next frame render every one of them again,
 * with the same image.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { EnvironmentMirror, Mirrored } from '../src/scene/mirror.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';

const size = 128;
const device = createHeadlessDevice(size, size);
const renderer = new Renderer(device);
after(() => {
  renderer.dispose();
  device.dispose();
});

test('invalidateCachedMaps() renders the cached shadow map and environment cube again, with the same image', () => {
  const sun = new DirectionalLight({ direction: [-0.4, -1, -0.3], shadow: { technique: 'shadow-map', mapSize: 256 } });
  const chrome = new EnvironmentMirror({ size: 64 });
  const scene = new Scene(
    [
      new AmbientLight({ intensity: 0.2 }),
      sun,
      new Mirrored({ mirror: chrome }),
      new Shadowed({ light: sun }),
      new Group([Transform.rotate(-Math.PI / 2, [1, 0, 0]), new Shape(plane({ width: 6, height: 6 }))]),
      new ShadowCasting({ light: sun }),
      new Group([Transform.translate(-1, 0.5, 0), new Shape(box(), { material: { diffuse: [0.9, 0.3, 0.2] } })]),
      new Group([Transform.translate(1, 0.6, 0), chrome, new Shape(sphere({ radius: 0.6 }))]),
    ],
    { background: [0.3, 0.4, 0.6, 1] },
  );
  const camera = new PerspectiveCamera({ fovY: 0.9, near: 0.1, far: 30, position: [0, 3, 5], target: [0, 0.5, 0] });

  renderer.render(scene, camera);
  const first = renderer.stats.dynamicTextureRenders;
  const image = device.readPixels();
  renderer.render(scene, camera);
  const cached = renderer.stats.dynamicTextureRenders;
  renderer.invalidateCachedMaps();
  renderer.render(scene, camera);
  const again = renderer.stats.dynamicTextureRenders;
  const redrawn = device.readPixels();
  renderer.render(scene, camera);
  const after = renderer.stats.dynamicTextureRenders;

  let differing = 0;
  for (let i = 0; i < image.length; i++) if (image[i] !== redrawn[i]) differing++;
  console.log(
    `dynamic textures rendered: first frame ${first}, unchanged frame ${cached}, after invalidateCachedMaps() ${again}, next ${after}; ${differing} bytes differ`,
  );
  assert.equal(first, 2, 'the first frame renders the shadow map and the cube');
  assert.equal(cached, 0, 'an unchanged frame renders neither');
  assert.equal(again, 2, 'after invalidateCachedMaps() both are rendered again');
  assert.equal(after, 0, 'and then cached again');
  assert.equal(differing, 0, 'the re-rendered maps give the same image');
});
