/**
 * Effects combined in one scene, as the issues ask (reflections issue: "shadows +
 * planar mirror + environment mirror + silhouette + transparency renders and matches
 * its reference; explain() lists the pass plan"): the plan is checked pass by pass,
 * the highlighted piece must be outlined in the mirror too (§6.3.5, Abb. 28), and the
 * image is compared with a reviewed golden image.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, cylinder, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { join } from 'node:path';
import { expectMatchesGolden, formatDifference, outputDir, writePng } from './helpers/image-compare.js';

const size = 256;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

function combinedScene(options: { highlight?: boolean; pieceInMirror?: boolean } = {}): Scene {
  const highlight = options.highlight ?? true,
    pieceInMirror = options.pieceInMirror ?? true;
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.4, -1, -0.6] });
  const wall = new PlanarMirror({ name: 'wall', brightness: 0.85 });
  const chrome = new EnvironmentMirror({ name: 'chrome', brightness: 0.8, size: 128 });
  return new Scene(
    [
      new AmbientLight({ intensity: 0.2 }),
      sun,
      new Shadowed({ light: sun }),
      new Mirrored({ mirror: chrome }),
      ...(pieceInMirror ? [new Mirrored({ mirror: wall })] : []),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 10, height: 10 }), { name: 'floor' }),
      ]),
      new ShadowCasting({ light: sun }),
      new Group([
        Transform.translate(-0.3, 0.6, 0),
        ...(highlight ? [new Silhouette({ color: [1, 0.5, 0], width: 3 })] : []),
        new Shape(cylinder({ radius: 0.35, height: 1.2 }), {
          name: 'highlighted piece',
          material: { diffuse: [0.2, 0.7, 0.3] },
        }),
      ]),
      ...(pieceInMirror ? [] : [new Mirrored({ mirror: wall })]),
      new Group([
        Transform.translate(1.3, 0.5, 0.6),
        new Shape(box(), { name: 'box', material: { diffuse: [0.9, 0.3, 0.2] } }),
      ]),
      new Group([
        Transform.translate(0.6, 0.6, 2),
        new Shape(sphere({ radius: 0.6 }), { name: 'glass', material: { diffuse: [0.6, 0.8, 1], alpha: 0.4 } }),
      ]),
      new Group([
        Transform.translate(-1.8, 0.7, 1.2),
        chrome,
        new Shape(sphere({ radius: 0.7, widthSegments: 48, heightSegments: 24 }), { name: 'chrome ball' }),
      ]),
      new Group([
        Transform.translate(0, 1.5, -2),
        wall,
        new Shape(plane({ width: 6, height: 3 }), { name: 'wall mirror', material: { diffuse: [0.8, 0.8, 0.9] } }),
      ]),
    ],
    { background: [0.1, 0.1, 0.12, 1] },
  );
}

const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2.5, 2.8, 6], target: [0, 1, 0] });

test('shadows, a planar mirror, an environment mirror, a silhouette and transparency in one frame', () => {
  const renderer = new Renderer(device);
  renderer.render(combinedScene(), camera);
  const explain = renderer.explain();
  const passes = explain
    .split('\n')
    .filter((l) => /^\d+\. /.test(l))
    .map((l) => l.slice(l.indexOf(' ') + 1, l.indexOf(' [')));
  console.log(passes.join(' → '));
  const order = (name: string) => {
    const i = passes.findIndex((p) => p.startsWith(name));
    assert.ok(i >= 0, `no pass ${name} in ${passes.join(', ')}`);
    return i;
  };
  // The plan follows from the declarations: maps and cubes first, then main, reflections, transparency, highlighting.
  assert.ok(order('shadow-map:') < order('main'));
  assert.ok(order('environment-map:') < order('main'));
  assert.ok(order('main') < order('mirror:') && order('mirror:') < order('mirror-surface:'));
  assert.ok(order('mirror-surface:') < order('transparency') && order('transparency') < order('silhouette:outline'));
  assert.ok(
    order('silhouette:mark:') >= 0 && order('silhouette:outline:Shape "wall mirror"#1') > order('mirror-surface:'),
    'the highlight is drawn in the reflection too',
  );
  assert.equal(passes.filter((p) => p.startsWith('environment-map:')).length, 6);

  const pixels = device.readPixels();
  writePng(join(outputDir, 'combined-effects.png'), { width: size, height: size, data: pixels });
  // Pixels of the signal colour, sRGB (255, 128, 0).
  const outlined = (data: Uint8Array) => {
    let n = 0;
    for (let p = 0; p < data.length; p += 4)
      if (data[p]! > 240 && data[p + 1]! > 110 && data[p + 1]! < 145 && data[p + 2]! < 20) n++;
    return n;
  };
  const highlighted = outlined(pixels);
  renderer.render(combinedScene({ pieceInMirror: false }), camera);
  const notReflected = outlined(device.readPixels());
  renderer.render(combinedScene({ highlight: false }), camera);
  const plain = outlined(device.readPixels());
  console.log(
    `outline-coloured pixels: ${highlighted} highlighted, ${notReflected} with the piece not in the mirror, ${plain} without the Silhouette`,
  );
  assert.equal(plain, 0, 'nothing else has the signal colour');
  assert.ok(notReflected > 100, "the piece is outlined in the camera's view");
  assert.ok(highlighted - notReflected > 100, 'the reflection of the highlighted piece is outlined too');

  const difference = expectMatchesGolden({ width: size, height: size, data: pixels }, 'combined-effects', {
    threshold: 0.1,
    maxMismatchFraction: 0.002,
    maxRmse: 2,
  });
  if (difference) console.log(formatDifference('combined effects', difference, 0.1));
  renderer.dispose();
});
