/**
 * Recorded traversals: once a scene stood still for a frame, its main pass draws the
 * shape instances recorded by the last traversal instead of walking the graph again,
 * and once the view stood too, it runs the draw list recorded from that replay.
 * Every change that can alter what a traversal meets must end the replay and the list:
 * after each kind of change the kept renderer's frames equal a fresh renderer's, pixel
 * for pixel.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { mat4 } from 'gl-matrix';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere, torus } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, PointLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Switch } from '../src/scene/switch.js';
import { ToonShading } from '../src/scene/surface-shading.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { compareImages } from './helpers/image-compare.js';

const size = 96;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

test('a kept renderer replaying recorded traversals draws what a fresh renderer draws after every kind of change', () => {
  const lamp = new PointLight({ name: 'lamp', position: [1.5, 2.5, 1], intensity: 6 });
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.3, -1, -0.4], intensity: 0.7 });
  const mover = Transform.translate(0.8, 0.3, 0);
  const boxMaterial = new Material({ diffuse: [0.2, 0.6, 0.9] });
  const tinted = new Group([Transform.translate(-0.8, 0.4, -0.6), new Shape(box({ size: 0.5 }))], { name: 'tinted' });
  const choice = new Switch(
    [
      new Shape(sphere({ radius: 0.35 }), { name: 'first choice', material: { diffuse: [0.9, 0.3, 0.2] } }),
      new Shape(torus({ radius: 0.3, tube: 0.12 }), { name: 'second choice', material: { diffuse: [0.3, 0.9, 0.3] } }),
    ],
    { name: 'choice' },
  );
  const row = new Group(
    Array.from(
      { length: 12 },
      (_, i) => new Group([Transform.translate(-3 + i * 0.55, 0.15, 1.4), new Shape(box({ size: 0.25 }))]),
    ),
    { name: 'row' },
  );
  // Draws a list sends differently: a texture, a double-sided material, a mirroring transform (front faces flip).
  const checker = new Uint8Array(4 * 4 * 4).map((_, i) => ((((i >> 2) % 4) + ((i >> 4) % 4)) % 2 ? 230 : 40));
  const textured = new Group(
    [
      Transform.translate(1.6, 0.3, -0.8),
      new Texture({ width: 4, height: 4, data: checker }, { filter: 'nearest' }),
      new Shape(box({ size: 0.45 }), { name: 'textured' }),
      Transform.scale(-1, 1, 1),
      Transform.translate(0.6, 0, 0),
      new Shape(sphere({ radius: 0.2 }), { name: 'mirrored', material: { diffuse: [0.8, 0.8, 0.2] } }),
    ],
    { name: 'textured' },
  );
  const scene = new Scene(
    [
      new AmbientLight({ intensity: 0.2 }),
      sun,
      lamp,
      new Group([Transform.rotate(-Math.PI / 2, [1, 0, 0]), new Shape(plane({ width: 6, height: 6 }))]),
      new Group([
        Transform.translate(-1.8, 0.5, 0.2),
        Transform.rotate(0.7, [0, 1, 0]),
        new Shape(plane({ width: 0.8, height: 0.8 }), {
          name: 'two-sided',
          material: { diffuse: [0.3, 0.8, 0.7], doubleSided: true },
        }),
      ]),
      textured,
      new Group([mover, boxMaterial, new Shape(box({ size: 0.6 }))], { name: 'mover' }),
      tinted,
      new Group([Transform.translate(0, 0.4, 0.5), choice]),
      row,
    ],
    { background: [0.3, 0.4, 0.6, 1] },
  );
  let camera = new PerspectiveCamera({ position: [2.5, 2.5, 3.5], target: [0, 0.3, 0], fovY: 0.8 });
  const kept = new Renderer(device);

  /**
   * Four frames with the kept renderer, each against a fresh renderer's; from frame
   * `replayFrom` on the main pass must be replayed (after a change of the scene: the
   * change's frame traverses, the next records, the third replays), and from
   * `listFrom` on run from its draw list (recorded by the first replay whose view stood).
   */
  const check = (change: string, replayFrom = 2, listFrom = 3, lists = 1): void => {
    const fresh = new Renderer(device);
    fresh.render(scene, camera);
    const expected = device.readPixels();
    fresh.dispose();
    for (let frame = 0; frame < 4; frame++) {
      kept.render(scene, camera);
      compareImages(
        { width: size, height: size, data: device.readPixels() },
        { width: size, height: size, data: expected },
        { name: `recorded-traversal ${change} frame ${frame}`, threshold: 0, includeAA: true, maxRmse: 0 },
      );
      assert.equal(
        kept.stats.replayedPasses,
        frame >= replayFrom ? 1 : 0,
        `replayed passes in frame ${frame} after: ${change}`,
      );
      assert.equal(
        kept.stats.drawListPasses,
        frame >= listFrom ? lists : 0,
        `passes run from a draw list in frame ${frame} after: ${change}`,
      );
    }
  };

  check('first frames');
  mover.matrix = mat4.fromTranslation(mat4.create(), [0.2, 0.5, 0.4]);
  check('a transform moved');
  const red = new Material({ diffuse: [0.9, 0.1, 0.1] });
  tinted.insert(0, red);
  check('a material attribute added to a group');
  red.diffuse = [0.9, 0.8, 0.1];
  check('the added material edited');
  tinted.remove(red);
  check('the material attribute removed');
  boxMaterial.shininess = 4;
  boxMaterial.specular = [1, 1, 1];
  check('a material edited');
  camera = new PerspectiveCamera({ position: [-3, 1.5, 2.5], target: [0.5, 0.2, 0], fovY: 0.6 });
  // The recording holds no view: the scene still stands, so another camera replays it at once.
  check('another camera (part of the row culled)', 0, 2);
  assert.ok(kept.stats.culledShapes > 0, 'the other camera culls shapes of the replayed pass');
  lamp.intensity = 12;
  lamp.position = [-1, 2, 1.5];
  check('a light edited');
  const third = new PointLight({ name: 'third', position: [0, 1, 2.5], intensity: 3, color: [1, 0.5, 0.2] });
  tinted.insert(0, third);
  check('a light added in a group');
  choice.active = 1;
  check('a Switch turned to another child');
  row.remove(row.children[3]!);
  check('a shape removed');
  // A shape another shader draws: the pass is replayed, but records no list.
  const toon = new ToonShading({ bands: 3 });
  tinted.insert(0, toon);
  check('a toon-shaded shape added', 2, 3, 0);
  tinted.remove(toon);
  check('the toon shading removed');
  kept.dispose();
});
