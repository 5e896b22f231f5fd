/**
 * Value channels in scene files: a clip that dims a point light, moves it and changes a
 * material's colour (LINEAR, STEP and CUBICSPLINE keys on `intensity`, `position` and
 * `diffuse`), written in a scene file, plays exactly as the same clip built in code with
 * `propertyValue`: no pixel differs at several times, also after saving the code-built
 * scene and loading it again. Value channels that a file cannot name are refused by
 * `saveScene`, and bad ones in a file by `loadScene`, naming the clip, the channel and
 * the property.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { AnimationClip, propertyValue } from '../src/scene/animation-clip.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { SceneError, SceneFileError } from '../src/scene/errors.js';
import { sphere } from '../src/scene/generators.js';
import { PointLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { Scene } from '../src/scene/scene.js';
import { type JsonObject, loadScene, saveScene } from '../src/scene/scene-file.js';
import { sceneFileSchema } from '../src/scene/scene-file-schema.js';
import { Shape } from '../src/scene/shape.js';
import { differingPixels } from './helpers/image-compare.js';
import { validate } from './helpers/json-schema-subset.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 64;
const { device, renderer } = headlessRenderer(size);
const camera = new PerspectiveCamera({ position: [0, 0.6, 3], target: [0, 0, 0], fovY: 0.8, near: 0.1, far: 20 });
const TIMES = [0, 0.3, 1, 1.45, 2];

/** The keys, shared by the code and the file. */
const KEYS = {
  intensity: { times: [0, 1, 2], values: [0.4, 1.6, 0.8], interpolation: 'LINEAR' as const },
  position: { times: [0, 1], values: [-1.5, 1, 1.5, 1.5, 1, 1.5], interpolation: 'STEP' as const },
  // In-tangent, value, out-tangent per key; the curve stays inside [0, 1].
  diffuse: {
    times: [0, 2],
    values: [0, 0, 0, 0.9, 0.2, 0.1, 0, 0.3, -0.3, 0, -0.3, 0.3, 0.2, 0.4, 0.9, 0, 0, 0],
    interpolation: 'CUBICSPLINE' as const,
  },
};

function builtInCode(): { scene: Scene; clip: AnimationClip } {
  const lamp = new PointLight({ name: 'lamp', position: [0, 2, 2], intensity: 1 });
  const paint = new Material({ name: 'paint', diffuse: [0.5, 0.5, 0.5] });
  const scene = new Scene([lamp, paint, new Shape(sphere({ radius: 0.8 }), { name: 'ball' })]);
  const clip = new AnimationClip(
    [
      { target: propertyValue(lamp, 'intensity'), path: 'value', sampler: KEYS.intensity },
      { target: propertyValue(lamp, 'position'), path: 'value', sampler: KEYS.position },
      { target: propertyValue(paint, 'diffuse'), path: 'value', sampler: KEYS.diffuse },
    ],
    { name: 'pulse' },
  );
  return { scene, clip };
}

function file(): JsonObject {
  return {
    children: [
      { type: 'point-light', id: 'lamp', name: 'lamp', position: [0, 2, 2], intensity: 1 },
      { type: 'material', id: 'paint', name: 'paint', diffuse: [0.5, 0.5, 0.5] },
      { type: 'shape', name: 'ball', geometry: { type: 'sphere', radius: 0.8 } },
    ],
    animations: [
      {
        name: 'pulse',
        channels: [
          { target: 'lamp', path: 'value', property: 'intensity', sampler: KEYS.intensity },
          { target: 'lamp', path: 'value', property: 'position', sampler: KEYS.position },
          { target: 'paint', path: 'value', property: 'diffuse', sampler: KEYS.diffuse },
        ],
      },
    ],
  };
}

/** The frame at each of TIMES, the clip played by a fresh player. */
function framesOver(scene: Scene, clip: AnimationClip): Uint8Array[] {
  const player = new AnimationPlayer();
  player.action(clip, { loop: 'once' }).play();
  return TIMES.map((time) => {
    player.time = time;
    renderer.render(scene, camera);
    return device.readPixels();
  });
}

function expectSameFrames(what: string, got: Uint8Array[], expected: Uint8Array[]): void {
  const counts = TIMES.map((_, i) => differingPixels(got[i]!, expected[i]!));
  console.log(`${what}: pixels differing from the code-built clip at t = ${TIMES.join(', ')} s: ${counts.join(', ')}`);
  assert.deepEqual(counts, [0, 0, 0, 0, 0], what);
}

test('a value channel in a scene file plays as the same clip built in code with propertyValue', () => {
  assert.deepEqual(validate(sceneFileSchema(), file()), [], 'the JSON Schema accepts the file');
  const code = builtInCode();
  const expected = framesOver(code.scene, code.clip);
  // The clip shows: each time's frame differs from the next one's.
  const changes = expected.slice(1).map((frame, i) => differingPixels(frame, expected[i]!));
  console.log(`the clip changes ${changes.join(', ')} of ${size * size} pixels between the times`);
  for (const n of changes) assert.ok(n > 300, `the animation shows between times (${n} px)`);
  const loaded = loadScene(file());
  assert.equal(loaded.clips.length, 1);
  expectSameFrames('from the file', framesOver(loaded.scene, loaded.clips[0]!), expected);
});

test('value channels survive saveScene and loadScene, and save again as the same text', () => {
  const code = builtInCode();
  const expected = framesOver(code.scene, code.clip);
  // Saved before it plays, so the file holds the rest values.
  const fresh = builtInCode();
  const saved = JSON.parse(JSON.stringify(saveScene(fresh.scene, undefined, [fresh.clip])));
  assert.deepEqual(
    saved.animations[0].channels.map((c: JsonObject) => [c.target, c.path, c.property]),
    [
      ['lamp', 'value', 'intensity'],
      ['lamp', 'value', 'position'],
      ['paint', 'value', 'diffuse'],
    ],
  );
  assert.deepEqual(validate(sceneFileSchema(), saved), [], 'the JSON Schema accepts the saved file');
  const again = loadScene(saved);
  expectSameFrames('saved and loaded', framesOver(again.scene, again.clips[0]!), expected);
  const reloaded = loadScene(saved);
  assert.deepEqual(JSON.parse(JSON.stringify(saveScene(reloaded.scene, undefined, reloaded.clips))), saved);
});

test('value channels a file cannot name are refused by saveScene, naming the clip and the value', () => {
  const lamp = new PointLight({ name: 'lamp' });
  const scene = new Scene([lamp, new Shape(sphere({ radius: 0.5 }))]);
  const literal = new AnimationClip(
    [
      {
        target: { label: 'lamp glow', components: 1, read: () => [1], write: () => {} },
        path: 'value',
        sampler: { times: [0, 1], values: [1, 2] },
      },
    ],
    { name: 'glow' },
  );
  assert.throws(
    () => saveScene(scene, undefined, [literal]),
    (e: unknown) =>
      e instanceof SceneError &&
      /AnimationClip "glow" channels\[0\] drives lamp glow, a value written by functions of its own; a scene file holds value channels made by propertyValue\(node, property\)/.test(
        e.message,
      ),
  );
  const settings = { gain: 1 };
  const foreign = new AnimationClip(
    [{ target: propertyValue(settings, 'gain'), path: 'value', sampler: { times: [0, 1], values: [1, 2] } }],
    { name: 'gain' },
  );
  assert.throws(
    () => saveScene(scene, undefined, [foreign]),
    (e: unknown) =>
      e instanceof SceneError &&
      /"gain" channels\[0\] drives Object\.gain, a property of an object that is not a scene node/.test(e.message),
  );
  const away = new PointLight({ name: 'elsewhere' });
  const absent = new AnimationClip(
    [{ target: propertyValue(away, 'intensity'), path: 'value', sampler: { times: [0, 1], values: [1, 2] } }],
    { name: 'absent' },
  );
  assert.throws(
    () => saveScene(scene, undefined, [absent]),
    (e: unknown) =>
      e instanceof SceneError &&
      /"absent" channels\[0\] drives .*elsewhere.*, which is not in the scene/.test(e.message),
  );
  // The scene still saves without them.
  assert.ok(saveScene(scene));
});

test('bad value channels in a file are refused naming the clip, the channel and the property', () => {
  const cases: [string, (channel: JsonObject) => void, RegExp][] = [
    [
      'no property',
      (c) => {
        delete c.property;
      },
      /^scene\.animations\[0\]\.channels\[0\]\.property: clip "pulse": missing; a value channel names the property of "lamp" it drives/,
    ],
    [
      'a property on a transform channel',
      (c) => {
        c.path = 'translation';
      },
      /^scene\.animations\[0\]\.channels\[0\]\.property: clip "pulse": only a value channel names a property/,
    ],
    [
      'a property that is not a number',
      (c) => {
        c.property = 'name';
      },
      /^scene\.animations\[0\]\.channels\[0\]\.property: clip "pulse": PointLight "lamp" has no settable property "name" holding a number or an array of numbers/,
    ],
    [
      'an unknown property',
      (c) => {
        c.property = 'brightness';
      },
      /PointLight "lamp" has no settable property "brightness"/,
    ],
    [
      'a property name that is not a string',
      (c) => {
        c.property = 3;
      },
      /channels\[0\]\.property: clip "pulse": expected the name of a property, got 3/,
    ],
    [
      'keys of the wrong length',
      (c) => {
        c.property = 'position';
      },
      /^scene\.animations\[0\]\.channels\[0\]: clip "pulse", target "lamp": sampler\.values/,
    ],
  ];
  for (const [what, edit, message] of cases) {
    const bad = file();
    edit(((bad.animations as JsonObject[])[0]!.channels as JsonObject[])[0]!);
    assert.throws(
      () => loadScene(bad),
      (e: unknown) => e instanceof SceneFileError && message.test(e.message),
      `${what}: ${(() => {
        try {
          loadScene(bad);
          return 'loaded';
        } catch (e) {
          return (e as Error).message;
        }
      })()}`,
    );
  }
});

test('two clips on one property blend on one binding, from code and after saving and loading', () => {
  const make = () => {
    const lamp = new PointLight({ name: 'lamp', intensity: 1 });
    const scene = new Scene([lamp, new Shape(sphere({ radius: 0.5 }))]);
    const up = new AnimationClip(
      [{ target: propertyValue(lamp, 'intensity'), path: 'value', sampler: { times: [0, 1], values: [2, 8] } }],
      { name: 'up' },
    );
    const steady = new AnimationClip(
      [{ target: propertyValue(lamp, 'intensity'), path: 'value', sampler: { times: [0, 1], values: [10, 10] } }],
      { name: 'steady' },
    );
    return { scene, clips: [up, steady] };
  };
  const blended = (scene: Scene, clips: readonly AnimationClip[]) => {
    const player = new AnimationPlayer();
    player.action(clips[0]!, { weight: 0.5 }).play();
    player.action(clips[1]!, { weight: 0.5 }).play();
    player.time = 0.5;
    return (scene.children[0] as PointLight).intensity;
  };
  const code = make();
  const fromCode = blended(code.scene, code.clips);
  const saved = make();
  const loaded = loadScene(JSON.parse(JSON.stringify(saveScene(saved.scene, undefined, saved.clips))));
  const fromFile = blended(loaded.scene, loaded.clips);
  console.log(`two clips at weight 0.5 each, 0.5 s in: ${fromCode} from code, ${fromFile} after save and load`);
  assert.ok(Math.abs(fromCode - 7.5) < 1e-9, `(5 + 10) / 2 = 7.5, got ${fromCode}`);
  assert.equal(fromFile, fromCode);
  // One clip cannot drive the property twice.
  const lamp = new PointLight({ name: 'lamp' });
  assert.throws(
    () =>
      new AnimationClip(
        [
          { target: propertyValue(lamp, 'intensity'), path: 'value', sampler: { times: [0], values: [1] } },
          { target: propertyValue(lamp, 'intensity'), path: 'value', sampler: { times: [0], values: [2] } },
        ],
        { name: 'twice' },
      ),
    /AnimationClip "twice" channels\[1\]: drives the value of a target another channel of the clip drives/,
  );
});

test('keys a node refuses are refused when the file loads, naming the JSON path, the key and the node', () => {
  const channel = (property: string, values: number[], interpolation = 'LINEAR'): JsonObject => ({
    children: [
      { type: 'point-light', id: 'lamp', name: 'lamp' },
      { type: 'environment-light', id: 'sky', name: 'sky', capture: { position: [0, 1, 0] } },
    ],
    animations: [
      {
        name: 'bad',
        channels: [
          {
            target: property === 'cubeSize' ? 'sky' : 'lamp',
            path: 'value',
            property,
            sampler: { times: [0, 1], values, interpolation },
          },
        ],
      },
    ],
  });
  const cases: [string, JsonObject, RegExp][] = [
    [
      'a negative intensity',
      channel('intensity', [-1, 2]),
      /^scene\.animations\[0\]\.channels\[0\]\.sampler\.values: clip "bad": PointLight "lamp"\.intensity refuses the key at 0 s: .*intensity: expected finite number ≥ 0, got -1/,
    ],
    [
      'an integer property between two keys',
      channel('cubeSize', [32, 64]),
      /sampler\.values: clip "bad": EnvironmentLight "sky"\.cubeSize refuses halfway between the keys at 0 s and 1 s: .*got 48/,
    ],
  ];
  for (const [what, json, message] of cases)
    assert.throws(
      () => loadScene(json),
      (e: unknown) => e instanceof SceneFileError && message.test(e.message),
      `${what}: ${(() => {
        try {
          loadScene(json);
          return 'loaded';
        } catch (e) {
          return (e as Error).message;
        }
      })()}`,
    );
  // STEP keys of an integer property load, and the rest value stays what the file says.
  const step = loadScene(channel('cubeSize', [32, 64], 'STEP'));
  assert.equal((step.scene.children[1] as unknown as { cubeSize: number }).cubeSize, 128);
});
