/**
 * KHR_animation_pointer and value channels. A file animates, by JSON pointers, a
 * material's base colour (BLEND alpha included), emissive factor and roughness, a point
 * light's intensity and a node's translation; one pointer names the field of view of
 * a camera the file does not have, which must be warned about by name. At five times
 * the imported objects must hold the glTF spec's interpolated values, converted as the
 * import converts static ones, and the frame must match the same file with those
 * values written as static factors, pixel for pixel. Value channels cross-fade as the other
 * channels do, bad ones are refused naming the channel; a scene file holds the light's
 * intensity (made by propertyValue) and plays it as the import, and refuses the colours
 * the import writes through its conversions, naming them.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { PNG } from 'pngjs';
import { loadGLTF } from '../src/gltf-node.js';
import { type AnimatedValue, AnimationClip, AnimationError } from '../src/scene/animation-clip.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb } from '../src/scene/color.js';
import { SceneError } from '../src/scene/errors.js';
import type { PointLight } from '../src/scene/light.js';
import { Material } from '../src/scene/material.js';
import { PBRShading } from '../src/scene/pbr-shading.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Scene } from '../src/scene/scene.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 64;
const { device, renderer } = headlessRenderer(size);
const camera = new PerspectiveCamera({ position: [0, 0, 3], target: [0, 0, 0], fovY: 0.9, near: 0.1, far: 10 });

const TIMES = [0, 1, 2];
const BASE = [
  [0.8, 0.1, 0.1, 1],
  [0.1, 0.7, 0.2, 0.4],
  [0.2, 0.3, 0.9, 0.8],
];
const EMISSIVE = [
  [0, 0, 0],
  [0.3, 0.1, 0],
  [0, 0, 0.2],
];
const ROUGHNESS = [0.2, 0.9, 0.5];
const INTENSITY = [2, 6, 1];
const OFFSET = [
  [0, 0, 0],
  [0.3, -0.2, 0],
  [-0.2, 0.1, 0.1],
];

/** glTF's LINEAR at time t between keys (clamped outside), per component. */
function linear(keys: readonly (readonly number[])[], t: number): number[] {
  if (t <= TIMES[0]!) return [...keys[0]!];
  if (t >= TIMES[TIMES.length - 1]!) return [...keys[keys.length - 1]!];
  const k = TIMES.findIndex((time, i) => t >= time && t < TIMES[i + 1]!);
  const u = (t - TIMES[k]!) / (TIMES[k + 1]! - TIMES[k]!);
  return keys[k]!.map((a, i) => a + u * (keys[k + 1]![i]! - a));
}

/** glTF's STEP: the key at or before t. */
function step(keys: readonly (readonly number[])[], t: number): number[] {
  let k = 0;
  while (k + 1 < TIMES.length && TIMES[k + 1]! <= t) k++;
  return [...keys[k]!];
}

/**
 * A lit, blended quad whose material, light and node are animated by pointers (or, with
 * `still`, given those values as static factors and no animation).
 */
async function file(
  still?: {
    base: number[];
    emissive: number[];
    roughness: number;
    intensity: number;
    offset: number[];
  },
  variant: { base?: number[][]; translucentTexture?: boolean; alphaMode?: 'BLEND' | 'MASK'; lightsOut?: boolean } = {},
) {
  const baseKeys = variant.base ?? BASE;
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'SCALAR' | 'VEC2' | 'VEC3' | 'VEC4', values: number[] | Uint16Array) =>
    doc
      .createAccessor()
      .setType(type)
      .setBuffer(buffer)
      .setArray(values instanceof Uint16Array ? values : new Float32Array(values));
  const material = doc
    .createMaterial('paint')
    .setBaseColorFactor((still?.base ?? baseKeys[0]!) as [number, number, number, number])
    .setEmissiveFactor((still?.emissive ?? EMISSIVE[0]!) as [number, number, number])
    .setRoughnessFactor(still?.roughness ?? ROUGHNESS[0]!)
    .setMetallicFactor(0)
    .setAlphaMode(variant.alphaMode ?? 'BLEND')
    .setDoubleSided(true);
  if (variant.translucentTexture) {
    const image = new PNG({ width: 1, height: 1 });
    image.data.set([255, 255, 255, 128]);
    material.setBaseColorTexture(
      doc
        .createTexture('half')
        .setImage(new Uint8Array(PNG.sync.write(image)))
        .setMimeType('image/png'),
    );
  }
  const prim = doc
    .createPrimitive()
    .setAttribute('POSITION', accessor('VEC3', [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0]))
    .setAttribute('NORMAL', accessor('VEC3', [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]))
    .setAttribute('TEXCOORD_0', accessor('VEC2', [0, 0, 1, 0, 1, 1, 0, 1]))
    .setIndices(accessor('SCALAR', new Uint16Array([0, 1, 2, 0, 2, 3])))
    .setMaterial(material);
  const quad = doc
    .createNode('quad')
    .setMesh(doc.createMesh('quad').addPrimitive(prim))
    .setTranslation((still?.offset ?? OFFSET[0]!) as [number, number, number]);
  const lamp = doc.createNode('lamp').setTranslation([0.5, 0.5, 2]);
  doc.createScene('s').addChild(quad).addChild(lamp);
  const animation = doc.createAnimation('pulse');
  const pointers: [string, 'SCALAR' | 'VEC3' | 'VEC4', number[], 'LINEAR' | 'STEP'][] = [
    ['/materials/0/pbrMetallicRoughness/baseColorFactor', 'VEC4', baseKeys.flat(), 'LINEAR'],
    ['/materials/0/emissiveFactor', 'VEC3', EMISSIVE.flat(), 'STEP'],
    ['/materials/0/pbrMetallicRoughness/roughnessFactor', 'SCALAR', ROUGHNESS, 'LINEAR'],
    ['/extensions/KHR_lights_punctual/lights/0/intensity', 'SCALAR', INTENSITY, 'LINEAR'],
    ['/nodes/0/translation', 'VEC3', OFFSET.flat(), 'LINEAR'],
    ['/cameras/0/perspective/yfov', 'SCALAR', [0.5, 0.7, 0.9], 'LINEAR'],
  ];
  if (!still)
    for (const [, type, values, interpolation] of pointers) {
      const sampler = doc
        .createAnimationSampler()
        .setInput(accessor('SCALAR', TIMES))
        .setOutput(accessor(type, values))
        .setInterpolation(interpolation);
      // A node target for the writer; the JSON below swaps it for the pointer.
      animation
        .addSampler(sampler)
        .addChannel(doc.createAnimationChannel().setTargetNode(quad).setTargetPath('translation').setSampler(sampler));
    }
  // A second clip on the light's intensity, to blend with the first.
  const lightsOut = doc.createAnimation('lights out');
  if (variant.lightsOut) {
    const sampler = doc
      .createAnimationSampler()
      .setInput(accessor('SCALAR', TIMES))
      .setOutput(accessor('SCALAR', [0, 0, 0]));
    lightsOut
      .addSampler(sampler)
      .addChannel(doc.createAnimationChannel().setTargetNode(quad).setTargetPath('translation').setSampler(sampler));
  } else lightsOut.dispose();
  const { json, resources } = await new WebIO().writeJSON(doc);
  const raw = json as unknown as Record<string, unknown>;
  raw.extensions = {
    KHR_lights_punctual: { lights: [{ type: 'point', color: [1, 1, 1], intensity: still?.intensity ?? INTENSITY[0] }] },
  };
  (raw.nodes as Record<string, unknown>[])[1]!.extensions = { KHR_lights_punctual: { light: 0 } };
  raw.extensionsUsed = ['KHR_lights_punctual', ...(still ? [] : ['KHR_animation_pointer'])];
  if (!still) {
    const channels = (raw.animations as { channels: Record<string, unknown>[] }[])[0]!.channels;
    channels.forEach((channel, i) => {
      channel.target = { path: 'pointer', extensions: { KHR_animation_pointer: { pointer: pointers[i]![0] } } };
    });
    if (variant.lightsOut)
      (raw.animations as { channels: Record<string, unknown>[] }[])[1]!.channels[0]!.target = {
        path: 'pointer',
        extensions: { KHR_animation_pointer: { pointer: pointers[3]![0] } },
      };
  }
  return { json: raw, resources };
}

const srgb3 = (c: readonly number[]) => c.slice(0, 3).map((x) => linearToSrgb(Math.min(1, Math.max(0, x))));

test('KHR_animation_pointer drives material factors, a light and a node; other pointers are warned by name', async () => {
  const { json, resources } = await file();
  const model = await loadGLTF(json, { resources });
  console.log(`# warnings: ${model.warnings.join(' | ')}`);
  assert.equal(model.warnings.length, 1);
  assert.match(
    model.warnings[0]!,
    /^animations\[0\] "pulse": 1 channel not imported: the pointed-to camera is on no node of the imported scene$/,
  );
  const clip = model.animations[0]!;
  assert.equal(clip.channels.length, 5);
  const shape = model.shapes[0]!;
  const material = shape.attributes.find((a): a is Material => a instanceof Material)!;
  const shading = shape.attributes.find((a): a is PBRShading => a instanceof PBRShading)!;
  const light = model.lights[0]! as PointLight;
  const transform = model.transforms[0]!;
  const player = new AnimationPlayer();
  // Held at the end, so 2.5 s is past the last key as the spec's clamping has it.
  player.action(clip, { loop: 'once' }).play();
  for (const t of [0, 0.5, 1, 1.25, 2.5]) {
    player.time = t;
    const base = linear(BASE, t);
    const close = (actual: readonly number[], expected: readonly number[], what: string) => {
      for (const [i, x] of actual.entries())
        assert.ok(Math.abs(x - expected[i]!) < 1e-6, `${what} at ${t} s: ${actual} ≠ ${expected}`);
    };
    close(material.diffuse, srgb3(base), 'diffuse');
    close([material.alpha], [base[3]!], 'alpha');
    close(material.emissive, srgb3(step(EMISSIVE, t)), 'emissive');
    close([shading.roughness], linear([[0.2], [0.9], [0.5]], t), 'roughness');
    close([light.intensity], linear([[2], [6], [1]], t), 'intensity');
    close(Array.from(transform.matrix).slice(12, 15), linear(OFFSET, t), 'translation');
  }
});

test('the frame at 0.75 s matches the file with those values as static factors, pixel for pixel', async () => {
  const t = 0.75;
  const animated = await file();
  const model = await loadGLTF(animated.json, { resources: animated.resources });
  const player = new AnimationPlayer();
  player.action(model.animations[0]!).play();
  player.time = t;
  renderer.render(new Scene([model.root]), camera);
  const actual = device.readPixels();
  const values = {
    base: linear(BASE, t),
    emissive: step(EMISSIVE, t),
    roughness: linear(
      ROUGHNESS.map((r) => [r]),
      t,
    )[0]!,
    intensity: linear(
      INTENSITY.map((i) => [i]),
      t,
    )[0]!,
    offset: linear(OFFSET, t),
  };
  const still = await file(values);
  const reference = await loadGLTF(still.json, { resources: still.resources });
  renderer.render(new Scene([reference.root]), camera);
  const expected = device.readPixels();
  let differing = 0;
  let worst = 0;
  let covered = 0;
  for (let i = 0; i < actual.length; i += 4) {
    const d = Math.max(...[0, 1, 2].map((c) => Math.abs(actual[i + c]! - expected[i + c]!)));
    if (d > 0) differing++;
    worst = Math.max(worst, d);
    if (expected[i]! + expected[i + 1]! + expected[i + 2]! > 0) covered++;
  }
  console.log(`# at ${t} s: ${differing} px differ (worst ${worst}/255) from the static file; ${covered} px lit`);
  assert.ok(covered > 500, `the quad covers only ${covered} px`);
  assert.equal(differing, 0);
});

test('value channels cross-fade like the others; bad ones are refused naming the channel; scene files refuse those written by functions of their own', () => {
  let written: number[] = [];
  const value: AnimatedValue = {
    label: 'probe',
    components: 2,
    read: () => [1, 1],
    write: (v) => {
      written = Array.from(v);
    },
  };
  const a = new AnimationClip([{ target: value, path: 'value', sampler: { times: [0], values: [4, 0] } }], {
    name: 'a',
  });
  const b = new AnimationClip([{ target: value, path: 'value', sampler: { times: [0], values: [0, 8] } }], {
    name: 'b',
  });
  const player = new AnimationPlayer();
  player.action(a, { weight: 0.25 }).play();
  player.action(b, { weight: 0.75 }).play();
  player.time = 0;
  assert.deepEqual(written, [1, 6]);
  player.action(b).stop();
  player.time = 0.1;
  // A quarter of a, three quarters of the rest value.
  assert.deepEqual(written, [1.75, 0.75]);
  assert.throws(
    () =>
      new AnimationClip(
        [{ target: { label: 'x' } as unknown as AnimatedValue, path: 'value', sampler: { times: [0], values: [1] } }],
        { name: 'bad' },
      ),
    (e: unknown) =>
      e instanceof AnimationError &&
      /^AnimationClip "bad" channels\[0\]: target: a value channel needs/.test(e.message),
  );
  assert.throws(
    () =>
      new AnimationClip([{ target: value, path: 'value', sampler: { times: [0, 1], values: [1, 2, 3] } }], {
        name: 'short',
      }),
    /AnimationClip "short" channels\[0\]: sampler\.values: expected 4 numbers/,
  );
  assert.throws(
    () => saveScene(new Scene([]), undefined, [a]),
    (e: unknown) =>
      e instanceof SceneError &&
      /cannot save: AnimationClip "a" channels\[0\] drives probe, a value written by functions of its own/.test(
        e.message,
      ),
  );
});

test('two clips on one pointer blend on one binding, and a stopped clip gives the value back to the other', async () => {
  const { json, resources } = await file(undefined, { lightsOut: true });
  const model = await loadGLTF(json, { resources });
  const [pulse, out] = model.animations;
  const light = model.lights[0]! as PointLight;
  const player = new AnimationPlayer();
  player.action(pulse!, { weight: 0.5 }).play();
  const off = player.action(out!, { weight: 0.5 }).play();
  player.time = 1;
  console.log(`# both clips at weight 0.5: intensity ${light.intensity} (6 and 0)`);
  assert.equal(light.intensity, 3);
  off.stop();
  player.time = 1;
  assert.equal(light.intensity, 4, 'a lone action at weight 0.5 blends with the rest value (2)');
  player.action(pulse!).weight = 1;
  player.time = 1;
  assert.equal(light.intensity, 6);
});

test('an animated BLEND alpha over translucent texels stays under 1, as a static factor of 1 does; MASK alpha is warned', async () => {
  const keys = [
    [1, 1, 1, 0.4],
    [1, 1, 1, 1],
    [1, 1, 1, 0.7],
  ];
  const { json, resources } = await file(undefined, { base: keys, translucentTexture: true });
  const model = await loadGLTF(json, { resources });
  const material = model.shapes[0]!.attributes.find((a): a is Material => a instanceof Material)!;
  const player = new AnimationPlayer();
  player.action(model.animations[0]!, { loop: 'once' }).play();
  player.time = 1;
  const still = await file(
    { base: keys[1]!, emissive: EMISSIVE[1]!, roughness: ROUGHNESS[1]!, intensity: INTENSITY[1]!, offset: OFFSET[1]! },
    { translucentTexture: true },
  );
  const reference = (await loadGLTF(still.json, { resources: still.resources })).shapes[0]!.attributes.find(
    (a): a is Material => a instanceof Material,
  )!;
  console.log(`# alpha at the key of 1: ${material.alpha} (the static file: ${reference.alpha})`);
  assert.ok(reference.alpha < 1);
  assert.equal(material.alpha, reference.alpha);
  player.time = 0;
  assert.equal(material.alpha, Math.fround(0.4), 'the file stores its keys as 32-bit floats');
  const masked = await file(undefined, { alphaMode: 'MASK' });
  const warned = (await loadGLTF(masked.json, { resources: masked.resources })).warnings;
  assert.ok(
    warned.includes(
      'animations[0] "pulse" channels[0]: the alpha of its baseColorFactor is not animated: the material\'s alphaMode is MASK',
    ),
    warned.join(' | '),
  );
});

test("a glTF light's animated intensity saves to a scene file and plays as the import; converted colours are refused by name", async () => {
  const { json, resources } = await file();
  const model = await loadGLTF(json, { resources });
  const full = model.animations[0]!;
  const scene = new Scene([model.root]);
  assert.throws(
    () => saveScene(scene, undefined, [full]),
    (e: unknown) =>
      e instanceof SceneError &&
      /cannot save: AnimationClip "pulse" channels\[0\] drives Material "paint"\.diffuse, a value written by functions of its own/.test(
        e.message,
      ),
  );
  const kept = full.channels.filter(
    (c) => c.path === 'translation' || (c.path === 'value' && (c.target as AnimatedValue).label.endsWith('.intensity')),
  );
  assert.equal(kept.length, 2);
  const clip = new AnimationClip(
    kept.map((c) => ({ target: c.target, path: c.path, sampler: c.sampler }) as never),
    { name: 'lamp' },
  );
  const saved = JSON.parse(JSON.stringify(saveScene(scene, undefined, [clip])));
  const loaded = loadScene(saved);
  const frames = (root: Scene, played: AnimationClip) => {
    const player = new AnimationPlayer();
    player.action(played, { loop: 'once' }).play();
    return [0, 0.75, 1.5].map((t) => {
      player.time = t;
      renderer.render(root, camera);
      return device.readPixels();
    });
  };
  const expected = frames(scene, clip);
  const actual = frames(loaded.scene, loaded.clips[0]!);
  const differing = actual.map((frame, k) => {
    let n = 0;
    for (let i = 0; i < frame.length; i++) if (frame[i] !== expected[k]![i]) n++;
    return n;
  });
  let changed = 0;
  for (let i = 0; i < expected[0]!.length; i++) if (expected[0]![i] !== expected[1]![i]) changed++;
  console.log(
    `# saved light clip: ${differing.join(', ')} bytes differ from the import at 0, 0.75, 1.5 s; ${changed} bytes change from 0 to 0.75 s`,
  );
  assert.deepEqual(differing, [0, 0, 0]);
  assert.ok(changed > 500, 'the clip changes the frame');
});
