/**
 * Animated glTF cameras. A camera hangs on a child node of an animated rig (the rig
 * translates, the child turns), and KHR_animation_pointer animates its field of view
 * and near distance. After the player sets a time, `follow()` must place the camera
 * where the node's world matrix puts it — checked against the glTF spec's LINEAR and
 * slerp formulas, computed here — and the frame must match, pixel for pixel, the same
 * file with those values written as static ones. An orthographic camera's
 * magnifications animate the same way; pointers the import does not animate are
 * warned by name.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { quat } from 'gl-matrix';
import { loadGLTF } from '../src/gltf-node.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { OrthographicCamera, PerspectiveCamera } from '../src/scene/camera.js';
import { Scene } from '../src/scene/scene.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 64;
const { device, renderer } = headlessRenderer(size);

const TIMES = [0, 1, 2];
const RIG = [
  [0, 0, 4],
  [1, 0.5, 4],
  [-0.5, 1, 3],
];
/** The eye turns about +Y (yaw) between keys. */
const YAW = [0, 0.3, -0.2];
const YFOV = [0.8, 1.1, 0.6];
const ZNEAR = [0.1, 0.5, 0.2];
const XMAG = [2, 3, 1.5];

const yawQuat = (angle: number): [number, number, number, number] => [0, Math.sin(angle / 2), 0, Math.cos(angle / 2)];

/** The key interval holding time t and the fraction into it, clamped to the first and last keys. */
function segment(t: number): [number, number] {
  let k = 0;
  while (k < TIMES.length - 2 && t >= TIMES[k + 1]!) k++;
  return [k, Math.min(1, Math.max(0, (t - TIMES[k]!) / (TIMES[k + 1]! - TIMES[k]!)))];
}

/** glTF's LINEAR between keys, per component. */
function linear(keys: readonly (readonly number[])[], t: number): number[] {
  const [k, u] = segment(t);
  return keys[k]!.map((a, i) => a + u * (keys[k + 1]![i]! - a));
}

/** glTF's spherical LINEAR for rotations. */
function slerp(t: number): quat {
  const [k, u] = segment(t);
  return quat.slerp(quat.create(), yawQuat(YAW[k]!) as quat, yawQuat(YAW[k + 1]!) as quat, u);
}

interface Still {
  rig: number[];
  yaw: number;
  yfov: number;
  znear: number;
  xmag: number;
}

/**
 * Two lit boxes, a perspective camera on "eye" under the animated "rig", and an
 * orthographic camera on "top"; with `still`, the values at one time as static ones.
 */
async function file(still?: Still, extraPointers: string[] = []) {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'SCALAR' | 'VEC3' | 'VEC4', values: number[] | Uint16Array) =>
    doc
      .createAccessor()
      .setType(type)
      .setBuffer(buffer)
      .setArray(values instanceof Uint16Array ? values : new Float32Array(values));
  const positions: number[] = [];
  const normals: number[] = [];
  const indices: number[] = [];
  // A unit cube, one quad per face with its own normal.
  for (const [axis, sign] of [0, 1, 2].flatMap((a) => [[a, 1] as const, [a, -1] as const])) {
    const u = (axis + 1) % 3,
      v = (axis + 2) % 3;
    const first = positions.length / 3;
    for (const [a, b] of [
      [-1, -1],
      [1, -1],
      [1, 1],
      [-1, 1],
    ]) {
      const p = [0, 0, 0];
      p[axis] = 0.5 * sign;
      p[u] = 0.5 * a! * sign;
      p[v] = 0.5 * b!;
      positions.push(...p);
      const n = [0, 0, 0];
      n[axis] = sign;
      normals.push(...n);
    }
    indices.push(first, first + 1, first + 2, first, first + 2, first + 3);
  }
  const material = doc.createMaterial('paint').setBaseColorFactor([0.8, 0.4, 0.2, 1]).setMetallicFactor(0);
  const mesh = doc.createMesh('box').addPrimitive(
    doc
      .createPrimitive()
      .setAttribute('POSITION', accessor('VEC3', positions))
      .setAttribute('NORMAL', accessor('VEC3', normals))
      .setIndices(accessor('SCALAR', new Uint16Array(indices)))
      .setMaterial(material),
  );
  const boxA = doc.createNode('a').setMesh(mesh).setTranslation([-0.8, 0, 0]).setRotation([0.2, 0.3, 0, 0.93]);
  const boxB = doc.createNode('b').setMesh(mesh).setTranslation([0.9, 0.3, -1]).setScale([0.7, 1.4, 0.7]);
  const lens = doc
    .createCamera('lens')
    .setType('perspective')
    .setYFov(still?.yfov ?? YFOV[0]!)
    .setZNear(still?.znear ?? ZNEAR[0]!)
    .setZFar(50);
  const plan = doc
    .createCamera('plan')
    .setType('orthographic')
    .setXMag(still?.xmag ?? XMAG[0]!)
    .setYMag(2)
    .setZNear(0.1)
    .setZFar(20);
  const eye = doc
    .createNode('eye')
    .setCamera(lens)
    .setRotation(still ? yawQuat(still.yaw) : yawQuat(YAW[0]!));
  const rig = doc
    .createNode('rig')
    .setTranslation((still?.rig ?? RIG[0]!) as [number, number, number])
    .addChild(eye);
  const top = doc
    .createNode('top')
    .setCamera(plan)
    .setTranslation([0, 6, 0])
    .setRotation([-Math.SQRT1_2, 0, 0, Math.SQRT1_2]);
  const lamp = doc.createNode('lamp').setTranslation([1, 3, 3]);
  doc.createScene('s').addChild(boxA).addChild(boxB).addChild(rig).addChild(top).addChild(lamp);
  const pointers: [string, 'SCALAR', number[]][] = [
    ['/cameras/0/perspective/yfov', 'SCALAR', YFOV],
    ['/cameras/0/perspective/znear', 'SCALAR', ZNEAR],
    ['/cameras/1/orthographic/xmag', 'SCALAR', XMAG],
    ...extraPointers.map((p): [string, 'SCALAR', number[]] => [p, 'SCALAR', [1, 1.2, 1.4]]),
  ];
  if (!still) {
    const animation = doc.createAnimation('fly');
    const channel = (
      node: typeof rig,
      path: 'translation' | 'rotation',
      type: 'SCALAR' | 'VEC3' | 'VEC4',
      values: number[],
    ) => {
      const sampler = doc
        .createAnimationSampler()
        .setInput(accessor('SCALAR', TIMES))
        .setOutput(accessor(type, values))
        .setInterpolation('LINEAR');
      animation
        .addSampler(sampler)
        .addChannel(doc.createAnimationChannel().setTargetNode(node).setTargetPath(path).setSampler(sampler));
    };
    channel(rig, 'translation', 'VEC3', RIG.flat());
    channel(eye, 'rotation', 'VEC4', YAW.flatMap(yawQuat));
    // Node targets for the writer; the JSON below swaps them for the pointers.
    for (const [, type, values] of pointers) channel(rig, 'translation', type, values);
  }
  const { json, resources } = await new WebIO().writeJSON(doc);
  const raw = json as unknown as Record<string, unknown>;
  raw.extensions = { KHR_lights_punctual: { lights: [{ type: 'point', color: [1, 1, 1], intensity: 30 }] } };
  (raw.nodes as Record<string, unknown>[]).find((n) => n.name === 'lamp')!.extensions = {
    KHR_lights_punctual: { light: 0 },
  };
  raw.extensionsUsed = ['KHR_lights_punctual', ...(still ? [] : ['KHR_animation_pointer'])];
  if (!still) {
    const channels = (raw.animations as { channels: Record<string, unknown>[] }[])[0]!.channels;
    pointers.forEach(([pointer], i) => {
      channels[2 + i]!.target = { path: 'pointer', extensions: { KHR_animation_pointer: { pointer } } };
    });
  }
  return { json: raw, resources };
}

test('a camera on an animated node follows it; its field of view, near distance and magnification animate by pointer', async () => {
  const animated = await file();
  const model = await loadGLTF(animated.json, { resources: animated.resources });
  console.log(`# warnings: ${model.warnings.join(' | ') || 'none'}`);
  assert.deepEqual(model.warnings, []);
  const [eye, top] = model.cameras;
  const lens = eye!.camera as PerspectiveCamera;
  const plan = top!.camera as OrthographicCamera;
  assert.ok(lens instanceof PerspectiveCamera && plan instanceof OrthographicCamera);
  const player = new AnimationPlayer();
  player.action(model.animations[0]!, { loop: 'once' }).play();
  assert.equal(eye!.follow(), false, 'nothing moved yet');
  for (const t of [0.5, 1, 1.25, 2]) {
    player.time = t;
    assert.equal(eye!.follow(), true, `the eye moves at ${t} s`);
    assert.equal(eye!.follow(), false, `a second follow() at ${t} s moves nothing`);
    top!.follow();
    const rig = linear(RIG, t);
    const turn = slerp(t);
    // The eye looks down its node's −Z, turned by the yaw, from the rig's position.
    const forward = [-2 * (turn[0] * turn[2] + turn[3] * turn[1]), 0, -(1 - 2 * (turn[0] ** 2 + turn[1] ** 2))];
    const close = (actual: readonly number[], expected: readonly number[], what: string) => {
      for (const [i, x] of actual.entries())
        assert.ok(Math.abs(x - expected[i]!) < 1e-6, `${what} at ${t} s: ${actual} ≠ ${expected}`);
    };
    close(lens.position, rig, 'position');
    close(
      lens.target.map((x, i) => x - lens.position[i]!),
      forward,
      'view direction',
    );
    close([lens.fovY], linear([[YFOV[0]!], [YFOV[1]!], [YFOV[2]!]], t), 'yfov');
    close([lens.near], linear([[ZNEAR[0]!], [ZNEAR[1]!], [ZNEAR[2]!]], t), 'znear');
    close([lens.far], [50], 'zfar');
    const xmag = linear([[XMAG[0]!], [XMAG[1]!], [XMAG[2]!]], t)[0]!;
    close([plan.left, plan.right, plan.bottom, plan.top], [-xmag, xmag, -2, 2], 'orthographic volume');
  }
});

test('the frame through the followed camera at 0.75 s matches the file with those values as static ones, pixel for pixel', async () => {
  const t = 0.75;
  const animated = await file();
  const model = await loadGLTF(animated.json, { resources: animated.resources });
  const player = new AnimationPlayer();
  player.action(model.animations[0]!).play();
  player.time = t;
  const frames: Uint8Array[] = [];
  for (const camera of model.cameras) {
    camera.follow();
    renderer.render(new Scene([model.root]), camera.camera);
    frames.push(device.readPixels());
  }
  const rotation = slerp(t);
  const still = await file({
    rig: linear(RIG, t),
    // The slerped quaternion about +Y, as an angle.
    yaw: 2 * Math.atan2(rotation[1], rotation[3]),
    yfov: linear([[YFOV[0]!], [YFOV[1]!], [YFOV[2]!]], t)[0]!,
    znear: linear([[ZNEAR[0]!], [ZNEAR[1]!], [ZNEAR[2]!]], t)[0]!,
    xmag: linear([[XMAG[0]!], [XMAG[1]!], [XMAG[2]!]], t)[0]!,
  });
  const reference = await loadGLTF(still.json, { resources: still.resources });
  for (const [c, camera] of reference.cameras.entries()) {
    renderer.render(new Scene([reference.root]), camera.camera);
    const expected = device.readPixels();
    const actual = frames[c]!;
    let differing = 0;
    let worst = 0;
    let covered = 0;
    for (let i = 0; i < actual.length; i += 4) {
      const d = Math.max(...[0, 1, 2].map((k) => Math.abs(actual[i + k]! - expected[i + k]!)));
      if (d > 1) differing++;
      worst = Math.max(worst, d);
      if (expected[i]! + expected[i + 1]! + expected[i + 2]! > 0) covered++;
    }
    console.log(
      `# ${camera.name} at ${t} s: ${differing} px differ by more than 1/255 (worst ${worst}/255) from the static file; ${covered} px covered`,
    );
    assert.ok(covered > 200, `${camera.name}: the boxes cover only ${covered} px`);
    assert.equal(differing, 0, camera.name);
  }
  // Without follow(), the camera stays where the file put it: the frame must differ.
  const stale = await loadGLTF(animated.json, { resources: animated.resources });
  const stalePlayer = new AnimationPlayer();
  stalePlayer.action(stale.animations[0]!).play();
  stalePlayer.time = t;
  renderer.render(new Scene([stale.root]), stale.cameras[0]!.camera);
  const unfollowed = device.readPixels();
  let moved = 0;
  for (let i = 0; i < unfollowed.length; i += 4) if (unfollowed[i] !== frames[0]![i]) moved++;
  console.log(`# without follow(): ${moved} px differ`);
  assert.ok(moved > 100, 'the check can see the camera move');
});

test('camera pointers the import does not animate are warned by name', async () => {
  const animated = await file(undefined, [
    '/cameras/0/perspective/aspectRatio',
    '/cameras/1/perspective/yfov',
    '/cameras/1/orthographic/yfov',
    '/cameras/7/perspective/yfov',
  ]);
  const model = await loadGLTF(animated.json, { resources: animated.resources });
  console.log(`# warnings: ${model.warnings.join(' | ')}`);
  const joined = model.warnings.join('\n');
  assert.match(
    joined,
    /"fly": 1 channel not imported: a camera's aspectRatio is not animated: the renderer takes the viewport's/,
  );
  assert.match(
    joined,
    /"fly": 1 channel not imported: its pointer names the perspective fields of a camera that is not perspective/,
  );
  assert.match(joined, /"fly": 1 channel not imported: an orthographic camera has no yfov/);
  assert.match(joined, /"fly": 1 channel not imported: the pointed-to camera is on no node of the imported scene/);
  assert.equal(model.warnings.length, 4);
});
