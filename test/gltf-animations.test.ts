/**
 * glTF animations imported as clips: a small file made with @gltf-transform/core's
 * Document API, its clip played by the player and compared with the spec's formulas at
 * key and mid times; what cannot be bound is listed in warnings; a bad sampler is
 * refused naming the animation and channel.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { mat4, quat } from 'gl-matrix';
import { GLTFImportError, loadGLTF } from '../src/gltf-node.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import type { Transform } from '../src/scene/transform.js';

const io = new WebIO();

/** A document with a one-triangle node "box" at (0, 1, 0) and a node outside every scene. */
function animatedDocument(): { doc: Document; add: (name: string) => ReturnType<Document['createAnimation']> } {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'SCALAR' | 'VEC3' | 'VEC4', array: Float32Array | Int16Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const mesh = doc.createMesh('tri').addPrimitive(
    doc
      .createPrimitive()
      .setAttribute('POSITION', accessor('VEC3', new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0])))
      .setAttribute('NORMAL', accessor('VEC3', new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1])))
      .setIndices(accessor('SCALAR', new Uint16Array([0, 1, 2]))),
  );
  const node = doc.createNode('box').setMesh(mesh).setTranslation([0, 1, 0]).setScale([2, 2, 2]);
  const orphan = doc.createNode('orphan');
  doc.createScene('scene').addChild(node);
  const sampler = (
    times: number[],
    type: 'SCALAR' | 'VEC3' | 'VEC4',
    values: Float32Array | Int16Array,
    interpolation: 'LINEAR' | 'STEP' | 'CUBICSPLINE',
  ) =>
    doc
      .createAnimationSampler()
      .setInput(accessor('SCALAR', new Float32Array(times)))
      .setOutput(accessor(type, values))
      .setInterpolation(interpolation);
  const add = (name: string) => {
    const animation = doc.createAnimation(name);
    // translation: CUBICSPLINE over [0, 2]; per key in-tangent, value, out-tangent.
    const t = sampler(
      [0, 2],
      'VEC3',
      new Float32Array([0, 0, 0, 0, 1, 0, 2, 0, 0, -1, 0, 0, 3, 1, 0, 0, 0, 0]),
      'CUBICSPLINE',
    );
    // rotation: LINEAR from identity to a quarter turn about z, as normalised int16.
    const q = Math.round(Math.SQRT1_2 * 32767);
    const r = sampler([0, 2], 'VEC4', new Int16Array([0, 0, 0, 32767, 0, 0, q, q]), 'LINEAR');
    r.getOutput()!.setNormalized(true);
    // scale: STEP, 2 until t = 1, then 4.
    const s = sampler([0, 1], 'VEC3', new Float32Array([2, 2, 2, 4, 4, 4]), 'STEP');
    for (const [path, samp] of [
      ['translation', t],
      ['rotation', r],
      ['scale', s],
    ] as const) {
      animation
        .addSampler(samp)
        .addChannel(doc.createAnimationChannel().setTargetNode(node).setTargetPath(path).setSampler(samp));
    }
    const o = sampler([0, 1], 'VEC3', new Float32Array([0, 0, 0, 1, 1, 1]), 'LINEAR');
    animation
      .addSampler(o)
      .addChannel(doc.createAnimationChannel().setTargetNode(orphan).setTargetPath('translation').setSampler(o));
    const w = sampler([0, 1], 'SCALAR', new Float32Array([0, 1]), 'LINEAR');
    animation
      .addSampler(w)
      .addChannel(doc.createAnimationChannel().setTargetNode(node).setTargetPath('weights').setSampler(w));
    return animation;
  };
  return { doc, add };
}

function close(actual: ArrayLike<number>, expected: readonly number[], what: string, eps: number): void {
  const error = Math.max(...expected.map((e, i) => Math.abs(e - actual[i]!)));
  console.log(`  ${what}: max error ${error.toExponential(1)}`);
  assert.ok(error <= eps, `${what}: expected [${expected.join(', ')}], got [${Array.from(actual).join(', ')}]`);
}

describe('glTF animations', () => {
  test('a file animation becomes a clip on the node Transform that plays as the spec computes it', async () => {
    const { doc, add } = animatedDocument();
    add('walk');
    const model = await loadGLTF(await io.writeBinary(doc));
    console.log(`  warnings: ${model.warnings.join(' | ')}`);
    assert.equal(model.animations.length, 1);
    const clip = model.animations[0]!;
    assert.equal(clip.name, 'walk');
    assert.equal(clip.duration, 2);
    assert.equal(clip.channels.length, 3, 'translation, rotation and scale of "box"; the orphan is left out');
    const transform = model.nodes[0]!.children[0] as Transform;
    assert.ok(clip.channels.every((c) => c.target === transform));
    assert.ok(
      model.warnings.some((w) =>
        /^animations\[0\] "walk": 1 channel not imported: the target node is not in the imported scene$/.test(w),
      ),
    );
    assert.ok(
      model.warnings.some((w) =>
        /^animations\[0\] "walk": 1 channel not imported: morph weights of a node whose shapes have no morph targets$/.test(
          w,
        ),
      ),
    );
    assert.ok(!model.warnings.some((w) => /animations are not imported/.test(w)));

    const player = new AnimationPlayer();
    // once: at t = 2 it holds the last key (repeat would be back at the first).
    player.action(clip, { loop: 'once' }).play();
    // t = 1: s = 0.5, td = 2. Translation Hermite: x = 0.5·0 + 0.125·2·2 + 0.5·3 + (−0.125)·2·(−1) = 2.25;
    // y = 0.5·1 + 0.5·1 = 1. Rotation: slerp halfway, 45° about z. Scale: STEP at key 1, 4.
    // t = 0.5: s = 0.25, x = 0.140625·2·2 + 0.15625·3 + (−0.046875)·2·(−1) = 1.125.
    const expected = (x: number, y: number, angle: number, scale: number) =>
      mat4.fromRotationTranslationScale(
        mat4.create(),
        quat.setAxisAngle(quat.create(), [0, 0, 1], angle),
        [x, y, 0],
        [scale, scale, scale],
      );
    for (const [time, x, y, angle, scale] of [
      [1, 2.25, 1, Math.PI / 4, 4],
      [0, 0, 1, 0, 2],
      [0.5, 1.125, 1, Math.PI / 8, 2],
      [2, 3, 1, Math.PI / 2, 4],
    ] as const) {
      player.time = time;
      close(transform.matrix, Array.from(expected(x, y, angle, scale)), `pose at ${time} s`, 1e-6);
    }
  });

  test('the rest pose is the node TRS until a clip plays', async () => {
    const { doc, add } = animatedDocument();
    add('walk');
    const model = await loadGLTF(await io.writeBinary(doc));
    const transform = model.nodes[0]!.children[0] as Transform;
    const rest = Array.from(transform.matrix);
    const player = new AnimationPlayer();
    const action = player.action(model.animations[0]!).play();
    player.time = 1;
    action.stop();
    player.update(0);
    close(transform.matrix, rest, 'stopped: back at the node TRS', 1e-12);
  });

  test('a KHR_animation_pointer channel (no target node) to a node is imported; one to another property is warned', async () => {
    for (const [pointer, imported] of [
      ['/nodes/0/translation', 3],
      ['/nodes/0/extras/height', 2],
    ] as const) {
      const { doc, add } = animatedDocument();
      add('pointer');
      const { json, resources } = await io.writeJSON(doc);
      const channel = json.animations![0]!.channels[0]!;
      // As the extension writes it: no node, path "pointer", the property in the extension.
      channel.target = { path: 'pointer' as never, extensions: { KHR_animation_pointer: { pointer } } };
      json.extensionsUsed = ['KHR_animation_pointer'];
      const uri = json.buffers![0]!.uri!;
      const model = await loadGLTF(json as unknown as Record<string, unknown>, {
        resources: { [uri]: resources[uri]! },
      });
      console.log(`  ${pointer}: warnings: ${model.warnings.join(' | ')}`);
      assert.equal(model.animations[0]!.channels.length, imported);
      const pointerWarnings = model.warnings.filter(
        (w) => w.includes('does not animate') || w.includes('KHR_animation'),
      );
      if (imported === 3) assert.deepEqual(pointerWarnings, []);
      else
        assert.deepEqual(pointerWarnings, [
          'animations[0] "pointer": 1 channel not imported: its pointer "/nodes/0/extras/height" names a property the import does not animate (it animates node translation, rotation, scale and weights; material baseColorFactor, emissiveFactor, metallicFactor, roughnessFactor and emissiveStrength; KHR_lights_punctual color and intensity; camera yfov, znear, zfar, xmag and ymag)',
        ]);
    }
  });

  test('a file without animations gives no clips; a bad sampler is refused naming the animation and channel', async () => {
    const plain = animatedDocument().doc;
    const model = await loadGLTF(await io.writeBinary(plain));
    assert.equal(model.animations.length, 0);
    const { doc, add } = animatedDocument();
    const bad = add('bad');
    bad
      .listChannels()[2]!
      .getSampler()!
      .getInput()!
      .setArray(new Float32Array([1, 0]));
    await assert.rejects(loadGLTF(await io.writeBinary(doc)), (error: unknown) => {
      assert.ok(error instanceof GLTFImportError, String(error));
      console.log(`  ${(error as Error).message}`);
      assert.match(
        (error as Error).message,
        /^animations\[0\] "bad" channels\[2\]: sampler\.times\[1\]: expected times strictly increasing, got 0 after 1$/,
      );
      return true;
    });
  });
});
