/**
 * Environment lights in scene files: a metal sphere lit by an `environment-light` with
 * an equirectangular image, and one lit by a capture of a coloured room, render the
 * very pixels of the same scenes built in code, also after saveScene and loadScene;
 * bad images and captures are refused naming the JSON path.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { EnvironmentLight } from '../src/scene/environment-light.js';
import { box, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import type { SceneNode } from '../src/scene/node.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { type JsonObject, loadScene, saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { sceneFileSchema } from '../src/scene/scene-file-schema.js';
import { differingPixels } from './helpers/image-compare.js';
import { validate } from './helpers/json-schema-subset.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 64;
const { device, renderer } = headlessRenderer(size);
const camera = new PerspectiveCamera({ position: [0, 0, 2.2], target: [0, 0, 0], fovY: 0.8, near: 0.05, far: 20 });

/** A 16×8 sky: blue above, warm below, a bright band along −z; linear RGB. */
function sky(): { width: number; height: number; data: number[] } {
  const width = 16;
  const height = 8;
  const data: number[] = [];
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const up = 1 - (y + 0.5) / height;
      const band = Math.abs(x + 0.5 - width / 2) < 2 ? 3 : 0;
      data.push(0.2 + 0.3 * (1 - up) + band, 0.3 + band * 0.8, 0.4 + 0.8 * up);
    }
  return { width, height, data };
}

function render(scene: Scene): Uint8Array {
  renderer.render(scene, camera);
  return device.readPixels();
}

const ball = (): JsonObject => ({ type: 'shape', name: 'ball', geometry: { type: 'sphere', radius: 0.6 } });

test('an environment-light with an image lights a metal sphere as the same light built in code', () => {
  const image = sky();
  const file = {
    children: [
      { type: 'environment-light', name: 'sky', equirectangular: image, intensity: 0.8, cubeSize: 32 },
      { type: 'pbr-shading', metallic: 1, roughness: 0.35 },
      ball(),
    ],
  };
  assert.deepEqual(
    validate(sceneFileSchema(), JSON.parse(JSON.stringify(file))),
    [],
    'the JSON Schema accepts the file',
  );
  const loaded = loadScene(JSON.parse(JSON.stringify(file))).scene;
  const light = loaded.children[0] as EnvironmentLight;
  assert.ok(light instanceof EnvironmentLight);
  assert.equal(light.cubeSize, 32);
  const code = new Scene([
    new EnvironmentLight({
      name: 'sky',
      equirectangular: { width: image.width, height: image.height, data: Float32Array.from(image.data) },
      intensity: 0.8,
      cubeSize: 32,
    }),
    new PBRShading({ metallic: 1, roughness: 0.35 }),
    new Shape(sphere({ radius: 0.6 }), { name: 'ball' }),
  ]);
  const expected = render(code);
  const fromFile = render(loaded);
  const again = render(loadScene(JSON.parse(JSON.stringify(saveScene(loaded)))).scene);
  const unlit = render(
    new Scene([new PBRShading({ metallic: 1, roughness: 0.35 }), new Shape(sphere({ radius: 0.6 }))]),
  );
  const control = differingPixels(expected, unlit);
  console.log(
    `environment image: ${differingPixels(fromFile, expected)} of ${size * size} pixels differ from the code-built scene, ${differingPixels(again, expected)} after saving and loading; without the light ${control} differ`,
  );
  assert.equal(differingPixels(fromFile, expected), 0);
  assert.equal(differingPixels(again, expected), 0);
  assert.ok(control > 500, 'the light shows');
});

test('an environment-light with a capture lights a sphere by the room around it as the same light built in code', () => {
  const walls = [
    { translate: [1.5, 0, 0], emissive: [0.9, 0.2, 0.2] },
    { translate: [-1.5, 0, 0], emissive: [0.2, 0.8, 0.3] },
    { translate: [0, 1.5, 0], emissive: [0.9, 0.9, 0.9] },
    { translate: [0, 0, -1.5], emissive: [0.2, 0.3, 0.9] },
  ];
  const file = {
    children: [
      ...walls.map((w) => ({
        type: 'group',
        children: [
          { type: 'transform', translate: w.translate },
          {
            type: 'shape',
            geometry: { type: 'box', size: 0.8 },
            material: { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: w.emissive },
          },
        ],
      })),
      {
        type: 'group',
        children: [
          { type: 'environment-light', capture: { position: [0, 0, 0] }, cubeSize: 32 },
          { type: 'pbr-shading', metallic: 1, roughness: 0.2 },
          ball(),
        ],
      },
    ],
  };
  assert.deepEqual(
    validate(sceneFileSchema(), JSON.parse(JSON.stringify(file))),
    [],
    'the JSON Schema accepts the file',
  );
  const loaded = loadScene(JSON.parse(JSON.stringify(file))).scene;
  const code = new Scene([
    ...walls.map(
      (w) =>
        new Group([
          Transform.translate(w.translate[0]!, w.translate[1]!, w.translate[2]!),
          new Shape(box({ size: 0.8 }), {
            material: { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: w.emissive as [number, number, number] },
          }),
        ]),
    ),
    new Group([
      new EnvironmentLight({ capture: { position: [0, 0, 0] }, cubeSize: 32 }),
      new PBRShading({ metallic: 1, roughness: 0.2 }),
      new Shape(sphere({ radius: 0.6 }), { name: 'ball' }),
    ]),
  ]);
  const expected = render(code);
  const fromFile = render(loaded);
  const saved = saveScene(loaded);
  const light = ((saved.children as JsonObject[])[4]!.children as JsonObject[])[0]!;
  assert.deepEqual(light.capture, { position: [0, 0, 0] });
  const again = render(loadScene(JSON.parse(JSON.stringify(saved))).scene);
  // Without the capture the sphere shows no room.
  const dark = new Scene([
    ...(code.children.slice(0, 4) as SceneNode[]),
    new Group([new PBRShading({ metallic: 1, roughness: 0.2 }), new Shape(sphere({ radius: 0.6 }))]),
  ]);
  const control = differingPixels(expected, render(dark));
  console.log(
    `environment capture: ${differingPixels(fromFile, expected)} of ${size * size} pixels differ from the code-built scene, ${differingPixels(again, expected)} after saving and loading; without the light ${control} differ`,
  );
  assert.equal(differingPixels(fromFile, expected), 0);
  assert.equal(differingPixels(again, expected), 0);
  assert.ok(control > 300, 'the captured room shows on the sphere');
});

test('bad environment lights are refused naming the JSON path', () => {
  const cases: [unknown, RegExp][] = [
    [
      { type: 'environment-light', equirectangular: { width: 4, height: 2, data: [1, 2, 3] } },
      /scene\.children\[0\]\.equirectangular\.data: has 3 values; a 4×2 image has 24 \(RGB\) or 32 \(RGBA\)$/,
    ],
    [
      { type: 'environment-light', equirectangular: { width: 1, height: 1, data: [1, -1, 0] } },
      /scene\.children\[0\]\.equirectangular\.data: value 1 is -1; radiance is finite and ≥ 0$/,
    ],
    [
      {
        type: 'environment-light',
        capture: { position: [0, 0, 0] },
        equirectangular: { width: 1, height: 1, data: [1, 1, 1] },
      },
      /scene\.children\[0\]\.equirectangular: and "capture" are both given; an environment is an image or a capture of the scene, not both$/,
    ],
    [{ type: 'environment-light' }, /scene\.children\[0\]\.equirectangular: is missing; give an image, or "capture"/],
    [
      { type: 'environment-light', capture: { position: [0, 0, 0], size: 3 } },
      /scene\.children\[0\]\.capture\.size: unknown key; expected one of position$/,
    ],
    [
      { type: 'environment-light', capture: { position: [0, 0, 0] }, cubeSize: 100 },
      /scene\.children\[0\]\.cubeSize: expected a power of two from 32 to 1024, got 100$/,
    ],
  ];
  for (const [node, message] of cases) assert.throws(() => loadScene({ children: [node as JsonObject] }), message);
});
