/**
 * The Khronos animation samples through a scene file: AnimatedMorphCube (a weights
 * animation) and SimpleSkin (two joints, a rotation animation), imported from glTF,
 * saved with their clips by `saveScene` and loaded again, play exactly as the import:
 * the same id and view depth on every pixel at several times of each clip.
 */
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { loadGLTF } from '../src/gltf-node.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { Scene } from '../src/scene/scene.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { type IdBuffer, renderIdBuffer } from '../src/techniques/picking/id-pass.js';
import { sampleCameras } from './helpers/deformed-scenes.js';
import { khronosSample } from './helpers/khronos-samples.js';

const size = 160;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

async function sample(relativePath: string) {
  const path = khronosSample(relativePath);
  const bytes = new Uint8Array(readFileSync(path));
  const json = JSON.parse(new TextDecoder().decode(bytes)) as { buffers?: { uri?: string }[] };
  const resources: Record<string, Uint8Array> = {};
  for (const { uri } of json.buffers ?? [])
    if (uri && !uri.startsWith('data:')) resources[uri] = new Uint8Array(readFileSync(join(dirname(path), uri)));
  return { name: basename(path), model: await loadGLTF(bytes, { resources }) };
}

function compareIds(a: IdBuffer, b: IdBuffer): { differ: number; covered: number; depthError: number } {
  let differ = 0;
  let covered = 0;
  let depthError = 0;
  for (let p = 0; p < a.ids.length; p++) {
    if (a.ids[p]! >= 0 || b.ids[p]! >= 0) covered++;
    if (a.ids[p] !== b.ids[p]) differ++;
    else if (a.ids[p]! >= 0) depthError = Math.max(depthError, Math.abs(a.viewDepth[p]! - b.viewDepth[p]!));
  }
  return { differ, covered, depthError };
}

async function playsAsImported(relativePath: string, times: readonly number[]): Promise<void> {
  const { name, model } = await sample(relativePath);
  const camera = sampleCameras[name]!();
  const imported = new Scene([model.root]);
  const text = JSON.stringify(saveScene(imported, undefined, model.animations));
  const loaded = loadScene(JSON.parse(text));
  assert.equal(loaded.clips.length, model.animations.length);
  const players = [model.animations, loaded.clips].map((clips) => {
    const player = new AnimationPlayer();
    player.action(clips[0]!).play();
    return player;
  });
  const options = { width: size, height: size };
  for (const [i, time] of times.entries()) {
    for (const player of players) player.time = time;
    const expected = renderIdBuffer(device, imported, camera, options);
    const got = renderIdBuffer(device, loaded.scene, camera, options);
    const c = compareIds(got, expected);
    // The control: the file's scene at the next time.
    players[1]!.time = times[(i + 1) % times.length]!;
    const other = compareIds(renderIdBuffer(device, loaded.scene, camera, options), expected);
    console.log(
      `${name} from a scene file (${text.length} characters) at ${time} s: ${c.differ} of ${c.covered} covered px differ in id from the import, worst view depth difference ${c.depthError}; at the next time ${other.differ} differ`,
    );
    assert.equal(c.differ, 0, `${name} at ${time} s: ${c.differ} px differ in id`);
    assert.equal(c.depthError, 0, `${name} at ${time} s: view depth differs by ${c.depthError}`);
    assert.ok(c.covered > 1500, `${name} at ${time} s: only ${c.covered} px covered`);
    assert.ok(other.differ > 0 || other.depthError > 1e-3, `${name}: the clip moves the model after ${time} s`);
  }
}

test('AnimatedMorphCube saved to a scene file with its clip plays as the import', async () => {
  await playsAsImported('glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf', [0.8, 1.7, 2.9, 3.6]);
});

test('SimpleSkin saved to a scene file with its clip plays as the import', async () => {
  await playsAsImported('simple_skin/simple_skin.gltf', [1, 2.2, 3.4, 4.6]);
});
