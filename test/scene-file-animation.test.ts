/**
 * Animation in scene files: a skinned, morphing bar whose skeleton, morph targets and
 * clip (STEP, LINEAR and CUBICSPLINE channels on named transforms and on the shape's
 * weights) are written in a scene file poses, played by an AnimationPlayer, exactly as
 * the same scene and clip built in code: the same id and view depth on every pixel at
 * several times, also after saving the code-built scene and loading it again. Bad
 * clips are refused naming the clip, the channel and the node.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { AnimationClip } from '../src/scene/animation-clip.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { SceneFileError } from '../src/scene/errors.js';
import { Group } from '../src/scene/group.js';
import { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { type JsonObject, loadScene, saveScene } from '../src/scene/scene-file.js';
import { sceneFileSchema } from '../src/scene/scene-file-schema.js';
import { Shape } from '../src/scene/shape.js';
import { Skeleton } from '../src/scene/skeleton.js';
import { Transform } from '../src/scene/transform.js';
import { type IdBuffer, renderIdBuffer } from '../src/techniques/picking/id-pass.js';
import { validate } from './helpers/json-schema-subset.js';
import { BAR, skinnedBar } from './helpers/skinned-bar.js';

const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const camera = new PerspectiveCamera({
  fovY: 0.9,
  near: 0.5,
  far: 40,
  position: [1.2, 2.4, 7.5],
  target: [-0.5, 2, 0],
});
const spacing = BAR.length / BAR.joints;
const TIMES = [0, 0.37, 0.8, 1.25, 2];

/** The keys of the clip, shared by the code and the file. */
function keys() {
  const turn = (angle: number) => [0, 0, Math.sin(angle / 2), Math.cos(angle / 2)];
  return {
    // LINEAR: each upper joint bends to 0.25 rad and back.
    rotation: {
      times: [0, 1, 2],
      values: [...turn(0), ...turn(0.25), ...turn(-0.1)],
      interpolation: 'LINEAR' as const,
    },
    // STEP: the root jumps sideways at 1 s.
    translation: { times: [0, 1], values: [0, 0, 0, 0.6, 0, 0], interpolation: 'STEP' as const },
    // CUBICSPLINE: joint 3 swells, in-tangent, value, out-tangent per key.
    scale: {
      times: [0, 2],
      values: [0, 0, 0, 1, 1, 1, 0.5, 0, 0.5, -0.5, 0, -0.5, 1.4, 1, 1.4, 0, 0, 0],
      interpolation: 'CUBICSPLINE' as const,
    },
    // CUBICSPLINE weights of the two morph targets (shear, bulge).
    weights: {
      times: [0, 1.5],
      values: [0, 0, 0, 0, 1, 1, 0, 0, 0.8, 0.2, 0, 0],
      interpolation: 'CUBICSPLINE' as const,
    },
  };
}

const parents = Array.from({ length: BAR.joints }, (_, j) => j - 1);
const inverseBind = (): number[] =>
  Array.from({ length: BAR.joints }, (_, j) => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -j * spacing, 0, 1]).flat();

/**
 * The bar as a file holds it: its skin weights already scaled to sum to 1 (so the code
 * and the file give the mesh the very same numbers).
 */
function bar(): Mesh {
  const mesh = skinnedBar(4, true);
  return new Mesh({
    positions: mesh.positions,
    normals: mesh.normals!,
    indices: mesh.indices!,
    skin: { joints: mesh.skin!.joints, weights: mesh.skin!.weights },
    morphTargets: mesh.morphTargets.map((t) => ({ positions: t.positions })),
  });
}

/** The scene and clip built in code. */
function builtInCode(): { scene: Scene; clip: AnimationClip } {
  const joints = Array.from(
    { length: BAR.joints },
    (_, j) => new Transform(Transform.translate(0, j === 0 ? 0 : spacing, 0).matrix, { name: `j${j}` }),
  );
  const skeleton = new Skeleton({ name: 'bar', joints, parents, inverseBindMatrices: inverseBind() });
  const shape = new Shape(bar(), { name: 'bar', skeleton });
  const k = keys();
  const clip = new AnimationClip(
    [
      { target: joints[0]!, path: 'translation', sampler: k.translation },
      ...joints.slice(1).map((target) => ({ target, path: 'rotation' as const, sampler: k.rotation })),
      { target: joints[3]!, path: 'scale', sampler: k.scale },
      { target: shape, path: 'weights', sampler: k.weights },
    ],
    { name: 'bend' },
  );
  return { scene: new Scene([new Group(joints, { name: 'joints' }), shape]), clip };
}

/** The same scene written by hand as a scene file. */
function sceneFile(): JsonObject {
  // Its weights scaled once; loading scales them as bar() does.
  const mesh = skinnedBar(4, true);
  const k = keys();
  const ids = Array.from({ length: BAR.joints }, (_, j) => `j${j}`);
  const file = {
    children: [
      {
        type: 'group',
        name: 'joints',
        children: ids.map((id, j) => ({ type: 'transform', id, translate: [0, j === 0 ? 0 : spacing, 0] })),
      },
      {
        type: 'shape',
        id: 'bar',
        name: 'bar',
        skeleton: 'bar',
        geometry: {
          type: 'mesh',
          positions: Array.from(mesh.positions),
          normals: Array.from(mesh.normals!),
          indices: Array.from(mesh.indices!),
          skin: { joints: Array.from(mesh.skin!.joints), weights: Array.from(mesh.skin!.weights) },
          morphTargets: mesh.morphTargets.map((t) => ({ positions: Array.from(t.positions) })),
        },
      },
    ],
    skeletons: { bar: { joints: ids, parents, inverseBindMatrices: inverseBind() } },
    animations: [
      {
        name: 'bend',
        channels: [
          { target: 'j0', path: 'translation', sampler: k.translation },
          ...ids.slice(1).map((target) => ({ target, path: 'rotation', sampler: k.rotation })),
          { target: 'j3', path: 'scale', sampler: k.scale },
          { target: 'bar', path: 'weights', sampler: k.weights },
        ],
      },
    ],
  };
  // Through text, as a file is read.
  return JSON.parse(JSON.stringify(file));
}

function compareIds(a: IdBuffer, b: IdBuffer): { idMismatch: number; covered: number; depthError: number } {
  let idMismatch = 0;
  let covered = 0;
  let depthError = 0;
  for (let p = 0; p < a.ids.length; p++) {
    if (a.ids[p]! >= 0 || b.ids[p]! >= 0) covered++;
    if (a.ids[p] !== b.ids[p]) idMismatch++;
    else if (a.ids[p]! >= 0) depthError = Math.max(depthError, Math.abs(a.viewDepth[p]! - b.viewDepth[p]!));
  }
  return { idMismatch, covered, depthError };
}

/** Plays `clip` on `scene` and renders the id pass at each time. */
function idsOver(scene: Scene, clip: AnimationClip): IdBuffer[] {
  const player = new AnimationPlayer();
  player.action(clip, { loop: 'once' }).play();
  return TIMES.map((time) => {
    player.time = time;
    return renderIdBuffer(device, scene, camera, { width: size, height: size });
  });
}

function expectSamePoses(what: string, got: IdBuffer[], expected: IdBuffer[]): void {
  for (const [i, time] of TIMES.entries()) {
    const c = compareIds(got[i]!, expected[i]!);
    // The control: the pose at the next time (the first at the end) is another picture.
    const other = compareIds(got[i]!, expected[(i + 1) % TIMES.length]!);
    console.log(
      `${what} at ${time} s: ${c.idMismatch} of ${c.covered} covered pixels differ in id, worst view depth difference ${c.depthError}; against the pose at ${TIMES[(i + 1) % TIMES.length]} s ${other.idMismatch} differ`,
    );
    assert.equal(c.idMismatch, 0, `${what} at ${time} s: ${c.idMismatch} pixels differ in id`);
    assert.equal(c.depthError, 0, `${what} at ${time} s: view depth differs by ${c.depthError}`);
    assert.ok(c.covered > 500, 'the bar is in view');
    assert.ok(other.idMismatch > 50, `the clip moves the bar between ${time} s and the next time`);
  }
}

test('a scene file with a skeleton, morph targets and a clip poses as the same scene and clip built in code', () => {
  const code = builtInCode();
  const expected = idsOver(code.scene, code.clip);
  assert.deepEqual(validate(sceneFileSchema(), sceneFile()), [], 'the JSON Schema accepts the file');
  const loaded = loadScene(sceneFile());
  assert.equal(loaded.clips.length, 1);
  const clip = loaded.clips[0]!;
  assert.equal(clip.name, 'bend');
  assert.deepEqual(
    clip.channels.map((c) => c.sampler.interpolation),
    code.clip.channels.map((c) => c.sampler.interpolation),
  );
  assert.equal(clip.duration, 2);
  expectSamePoses('file', idsOver(loaded.scene, clip), expected);
});

test('a skinned, morphing scene and its clip survive saveScene and loadScene', () => {
  const code = builtInCode();
  const expected = idsOver(code.scene, code.clip);
  const saved = JSON.parse(JSON.stringify(saveScene(code.scene, undefined, [code.clip])));
  assert.deepEqual(Object.keys(saved.skeletons), ['bar']);
  assert.deepEqual(
    saved.skeletons.bar.joints,
    Array.from({ length: BAR.joints }, (_, j) => `j${j}`),
  );
  const again = loadScene(saved);
  expectSamePoses('saved and loaded', idsOver(again.scene, again.clips[0]!), expected);
  // Saved again, the text is the same.
  assert.deepEqual(JSON.parse(JSON.stringify(saveScene(again.scene, undefined, again.clips))), saved);
});

test('bad skeletons and clips are refused naming the clip, the channel and the node', () => {
  const cases: [string, (file: JsonObject & { animations: JsonObject[] }) => void, RegExp][] = [
    [
      'a target id that no node has',
      (f) => ((f.animations[0]!.channels as JsonObject[])[2]!.target = 'knee'),
      /^scene\.animations\[0\]\.channels\[2\]\.target: no node has id "knee"; ids in this file: "j0", /,
    ],
    [
      'a rotation channel on a shape',
      (f) => ((f.animations[0]!.channels as JsonObject[])[1]!.target = 'bar'),
      /^scene\.animations\[0\]\.channels\[1\]\.target: clip "bend": "bar" is Shape "bar"; a rotation channel drives a transform$/,
    ],
    [
      'a weights channel on a transform',
      (f) => ((f.animations[0]!.channels as JsonObject[])[9]!.target = 'j2'),
      /^scene\.animations\[0\]\.channels\[9\]\.target: clip "bend": "j2" is Transform .*; a weights channel drives a shape whose mesh has morph targets$/,
    ],
    [
      'a sampler with too few values',
      (f) => (((f.animations[0]!.channels as JsonObject[])[0]!.sampler as JsonObject).values = [0, 0, 0]),
      /^scene\.animations\[0\]\.channels\[0\]: clip "bend", target "j0": sampler\.values: expected 6 numbers \(2 keys × 3\), got 3$/,
    ],
    [
      'times out of order',
      (f) => (((f.animations[0]!.channels as JsonObject[])[1]!.sampler as JsonObject).times = [0, 2, 1]),
      /^scene\.animations\[0\]\.channels\[1\]: clip "bend", target "j1": sampler\.times\[2\]: expected times strictly increasing, got 1 after 2$/,
    ],
    [
      'an unknown interpolation',
      (f) => (((f.animations[0]!.channels as JsonObject[])[1]!.sampler as JsonObject).interpolation = 'SMOOTH'),
      /^scene\.animations\[0\]\.channels\[1\]: clip "bend", target "j1": sampler\.interpolation: expected STEP, LINEAR or CUBICSPLINE, got "SMOOTH"$/,
    ],
    [
      'an unknown path',
      (f) => ((f.animations[0]!.channels as JsonObject[])[1]!.path = 'position'),
      /^scene\.animations\[0\]\.channels\[1\]\.path: clip "bend": expected one of translation, rotation, scale, weights, value, got "position"$/,
    ],
    [
      'a skeleton name no skeleton has',
      (f) => (((f.children as JsonObject[])[1] as JsonObject).skeleton = 'arm'),
      /^scene\.children\[1\]\.skeleton: no skeleton is named "arm" in scene\.skeletons; skeletons in this file: "bar"$/,
    ],
    [
      'a joint that is a shape',
      (f) => ((((f.skeletons as JsonObject).bar as JsonObject).joints as string[])[4] = 'bar'),
      /^scene\.skeletons\.bar\.joints\[4\]: expected a transform \(a joint\), got Shape "bar"$/,
    ],
    [
      'too few inverse bind matrices',
      (f) => (((f.skeletons as JsonObject).bar as JsonObject).inverseBindMatrices = [1, 0, 0, 0]),
      /^scene\.skeletons\.bar\.inverseBindMatrices: has 4 values; expected 16 per joint \(128\)$/,
    ],
    [
      'a skin with a joint the skeleton lacks',
      (f) => (((f.skeletons as JsonObject).bar as JsonObject).joints = ['j0', 'j1']),
      /^scene\.skeletons\.bar\.parents: has 8 entries; expected one per joint \(2\)$/,
    ],
    [
      'a misspelt key in a skeleton no shape names',
      (f) => ((f.skeletons as JsonObject).spare = { jionts: [] }),
      /^scene\.skeletons\.spare\.jionts: unknown key; expected one of joints, parents, inverseBindMatrices$/,
    ],
  ];
  for (const [what, edit, message] of cases) {
    const file = sceneFile() as JsonObject & { animations: JsonObject[] };
    edit(file);
    assert.throws(
      () => loadScene(file),
      (error: unknown) => {
        assert.ok(error instanceof SceneFileError, `${what}: ${String(error)}`);
        assert.match(error.message, message, what);
        return true;
      },
    );
  }
  const file = sceneFile() as JsonObject & { skeletons: { bar: JsonObject } };
  file.skeletons.bar = { joints: ['j0', 'j1'] };
  assert.throws(
    () => loadScene(file),
    /^SceneFileError|scene\.children\[1\]\.skeleton: .*has 2 joints, but .* uses joint 7/,
  );
});
