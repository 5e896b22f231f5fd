/**
 * The animation model: samplers against the glTF 2.0 specification's formulas
 * (appendix C) at key and mid times, the player's time, loop, speed, pause and weight
 * semantics, cross-fades, writes of only what changed, and typed errors for bad clips.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { mat4, quat } from 'gl-matrix';
import {
  AnimationClip,
  AnimationError,
  AnimationPlayer,
  type AnimationSamplerData,
  type MorphWeightsTarget,
  type TransformPath,
  Transform,
} from '../src/scene/index.js';

const EPS = 1e-12;

function close(actual: ArrayLike<number>, expected: readonly number[], what: string, eps = EPS): void {
  const a = Array.from(actual);
  const error = Math.max(...expected.map((e, i) => Math.abs(e - a[i]!)));
  console.log(`  ${what}: got [${a.map((x) => +x.toFixed(6)).join(', ')}], max error ${error.toExponential(1)}`);
  assert.equal(a.length, expected.length, what);
  assert.ok(error <= eps, `${what}: expected [${expected.join(', ')}], got [${a.join(', ')}]`);
}

/** The value a clip's single channel gives at time `t`. */
function sampled(path: TransformPath | 'weights', sampler: AnimationSamplerData, t: number): Float64Array {
  const target = path === 'weights' ? { morphWeights: [0, 0] } : new Transform();
  const clip = new AnimationClip([{ target, path, sampler } as never]);
  const channel = clip.channels[0]!;
  return channel.sampler.sample(t, new Float64Array(channel.sampler.components));
}

const translationOf = (t: Transform) => Array.from(mat4.getTranslation([0, 0, 0], t.matrix as mat4));
const rotationZ = (angle: number) => [0, 0, Math.sin(angle / 2), Math.cos(angle / 2)];

describe('samplers follow the glTF 2.0 interpolation formulas', () => {
  const step: AnimationSamplerData = {
    times: [0, 1, 2],
    values: [0, 0, 0, 1, 2, 3, 4, 5, 6],
    interpolation: 'STEP',
  };
  test('STEP holds each key until the next one, the first before it and the last after it', () => {
    close(sampled('translation', step, -1), [0, 0, 0], 'STEP before the first key');
    close(sampled('translation', step, 0.5), [0, 0, 0], 'STEP at 0.5');
    close(sampled('translation', step, 1), [1, 2, 3], 'STEP at key 1');
    close(sampled('translation', step, 1.999), [1, 2, 3], 'STEP at 1.999');
    close(sampled('translation', step, 2), [4, 5, 6], 'STEP at the last key');
    close(sampled('translation', step, 7), [4, 5, 6], 'STEP after the last key');
  });

  test('LINEAR interpolates vectors linearly: v = (1 − s)·v_k + s·v_k+1', () => {
    const linear: AnimationSamplerData = { times: [1, 3], values: [0, 0, 0, 4, 8, -4] };
    close(sampled('translation', linear, 1), [0, 0, 0], 'LINEAR at key 0');
    close(sampled('translation', linear, 1.25), [0.5, 1, -0.5], 'LINEAR at s = 0.125');
    close(sampled('translation', linear, 2), [2, 4, -2], 'LINEAR at s = 0.5');
    close(sampled('translation', linear, 3), [4, 8, -4], 'LINEAR at key 1');
    close(sampled('scale', linear, 0), [0, 0, 0], 'LINEAR before the first key (scale)');
  });

  test('LINEAR slerps rotations along the shorter arc', () => {
    const q0 = [0, 0, 0, 1];
    const q1 = rotationZ(Math.PI / 2);
    const slerp = { times: [0, 1], values: [...q0, ...q1] };
    close(sampled('rotation', slerp, 0.5), rotationZ(Math.PI / 4), 'slerp at s = 0.5 (45° about z)');
    close(sampled('rotation', slerp, 0.25), rotationZ(Math.PI / 8), 'slerp at s = 0.25 (22.5°)');
    // Slerp keeps the angular speed constant, where nlerp would not: 22.5° at a quarter, not nlerp's 19.5°.
    const flipped = { times: [0, 1], values: [...q0, ...q1.map((x) => -x)] };
    close(sampled('rotation', flipped, 0.25), rotationZ(Math.PI / 8), 'slerp to −q1 takes the short way');
    const wide = { times: [0, 1], values: [...q0, ...rotationZ(3)] };
    close(sampled('rotation', wide, 0.5), rotationZ(1.5), 'slerp over 172°');
  });

  test('LINEAR interpolates morph weights, one component per target', () => {
    const weights = { times: [0, 1], values: [0, 1, 1, 0] };
    close(sampled('weights', weights, 0.25), [0.25, 0.75], 'weights at s = 0.25');
  });

  // Keys at 0 and 2 (td = 2); per key: in-tangent a, value v, out-tangent b.
  const cubic: AnimationSamplerData = {
    times: [0, 2],
    values: [9, 9, 9, 1, 0, 5, 2, 0, 0, -1, 0, 0, 3, 0, 5, 7, 7, 7],
    interpolation: 'CUBICSPLINE',
  };
  test('CUBICSPLINE is the Hermite spline of the values and td-scaled tangents', () => {
    // s = 0.5: h00 = 0.5, h10 = 0.125, h01 = 0.5, h11 = −0.125:
    // x = 0.5·1 + 0.125·2·2 + 0.5·3 + (−0.125)·2·(−1) = 2.75; z = 0.5·5 + 0.5·5 = 5.
    close(sampled('translation', cubic, 1), [2.75, 0, 5], 'CUBICSPLINE at s = 0.5');
    // s = 0.25: h00 = 0.84375, h10 = 0.140625, h01 = 0.15625, h11 = −0.046875:
    // x = 0.84375 + 0.140625·4 + 0.15625·3 + 0.046875·2 = 1.96875; z = (0.84375 + 0.15625)·5 = 5.
    close(sampled('translation', cubic, 0.5), [1.96875, 0, 5], 'CUBICSPLINE at s = 0.25');
    close(sampled('translation', cubic, 0), [1, 0, 5], 'CUBICSPLINE at key 0 is v0, not a tangent');
    close(sampled('translation', cubic, 2), [3, 0, 5], 'CUBICSPLINE at key 1');
    close(sampled('translation', cubic, 9), [3, 0, 5], 'CUBICSPLINE after the last key');
  });

  test('CUBICSPLINE rotations are normalised after the spline', () => {
    const zero = [0, 0, 0, 0];
    const rotation = {
      times: [0, 1],
      values: [...zero, 0, 0, 0, 1, ...zero, ...zero, 0, 0, 1, 0, ...zero],
      interpolation: 'CUBICSPLINE' as const,
    };
    // 0.5·[0,0,0,1] + 0.5·[0,0,1,0] normalised.
    close(sampled('rotation', rotation, 0.5), [0, 0, Math.SQRT1_2, Math.SQRT1_2], 'CUBICSPLINE rotation at s = 0.5');
  });

  test('a single key is constant', () => {
    close(sampled('translation', { times: [1], values: [1, 2, 3] }, 0), [1, 2, 3], 'one key, before it');
    close(sampled('translation', { times: [1], values: [1, 2, 3] }, 5), [1, 2, 3], 'one key, after it');
  });
});

/** A 2-second clip moving `target` along x from 0 to 2. */
function slide(target: Transform, name = 'slide'): AnimationClip {
  return new AnimationClip([{ target, path: 'translation', sampler: { times: [0, 2], values: [0, 0, 0, 2, 0, 0] } }], {
    name,
  });
}

const constant = (target: Transform, x: number, name: string) =>
  new AnimationClip([{ target, path: 'translation', sampler: { times: [0], values: [x, 0, 0] } }], { name });

describe('the animation player', () => {
  test('update(dt) and time = t pose the scene at the player time', () => {
    const node = new Transform();
    const player = new AnimationPlayer();
    player.action(slide(node)).play();
    player.update(0.5);
    close(translationOf(node), [0.5, 0, 0], 'after update(0.5)');
    player.update(0.25);
    close(translationOf(node), [0.75, 0, 0], 'after update(0.25) more');
    player.time = 0.1;
    close(translationOf(node), [0.1, 0, 0], 'time = 0.1 (back in time)');
  });

  test('loop modes: repeat wraps, once holds the end, ping-pong comes back', () => {
    for (const [loop, at, x] of [
      ['repeat', 2.5, 0.5],
      ['once', 2.5, 2],
      ['ping-pong', 2.5, 1.5],
      ['ping-pong', 4.5, 0.5],
      ['repeat', -0.5, 1.5],
    ] as const) {
      const node = new Transform();
      const player = new AnimationPlayer();
      const action = player.action(slide(node), { loop }).play();
      player.time = at;
      close(translationOf(node), [x, 0, 0], `${loop} at ${at}`);
      if (loop === 'once') assert.ok(action.finished, 'a once action past its end is finished');
    }
  });

  test('speed scales the clip time; changing it keeps the present clip time', () => {
    const node = new Transform();
    const player = new AnimationPlayer();
    const action = player.action(slide(node), { speed: 2, loop: 'once' }).play();
    player.time = 0.5;
    close(translationOf(node), [1, 0, 0], 'speed 2 at 0.5 s');
    action.speed = 0.5;
    player.time = 1.5;
    close(translationOf(node), [1.5, 0, 0], 'then speed 0.5 for 1 s');
    const back = new Transform();
    const reverse = new AnimationPlayer();
    reverse.action(slide(back), { speed: -1, loop: 'once' }).play();
    reverse.time = 0.5;
    close(translationOf(back), [1.5, 0, 0], 'speed −1 starts from the end');
  });

  test('pause holds the time, play resumes, stop returns the target to its rest pose', () => {
    const node = Transform.translate(0, 7, 0);
    const player = new AnimationPlayer();
    const action = player.action(
      new AnimationClip([{ target: node, path: 'scale', sampler: { times: [0, 2], values: [1, 1, 1, 3, 3, 3] } }]),
    );
    action.play();
    player.time = 0.5;
    action.pause();
    player.time = 1.5;
    close(mat4.getScaling([0, 0, 0], node.matrix as mat4), [1.5, 1.5, 1.5], 'paused at 0.5 s');
    action.play();
    player.time = 2;
    close(mat4.getScaling([0, 0, 0], node.matrix as mat4), [2, 2, 2], 'resumed for 0.5 s');
    close(translationOf(node), [0, 7, 0], 'the rest translation is kept under a scale channel');
    action.stop();
    player.update(0);
    close(node.matrix, Array.from(Transform.translate(0, 7, 0).matrix), 'stopped: back to the rest pose');
    action.play();
    player.update(0.5);
    close(mat4.getScaling([0, 0, 0], node.matrix as mat4), [1.5, 1.5, 1.5], 'play after stop starts at 0');
  });

  test('an action of weight w below 1 blends with the rest pose', () => {
    const node = Transform.translate(1, 0, 0);
    const player = new AnimationPlayer();
    player.action(constant(node, 3, 'at3'), { weight: 0.25 }).play();
    player.update(0);
    close(translationOf(node), [1.5, 0, 0], '0.75·1 + 0.25·3');
  });

  test('a cross-fade moves the weight linearly from one clip to the other, translation lerped and rotation nlerped', () => {
    const node = new Transform();
    const player = new AnimationPlayer();
    const clip = (x: number, angle: number, name: string) =>
      new AnimationClip(
        [
          { target: node, path: 'translation', sampler: { times: [0], values: [x, 0, 0] } },
          { target: node, path: 'rotation', sampler: { times: [0], values: rotationZ(angle) } },
        ],
        { name },
      );
    const a = player.action(clip(2, 0, 'a')).play();
    const b = player.action(clip(4, Math.PI / 2, 'b'));
    player.time = 1;
    a.crossFadeTo(b, 2);
    assert.ok(b.playing, 'crossFadeTo starts the other action');
    const rotation = () => Array.from(mat4.getRotation(quat.create(), node.matrix as mat4));
    const expectations: [number, number, number[]][] = [
      [1, 2, [0, 0, 0, 1]],
      [1.5, 2.5, normalized([0, 0, 0.25 * Math.SQRT1_2, 0.75 + 0.25 * Math.SQRT1_2])],
      [2, 3, rotationZ(Math.PI / 4)],
      [3, 4, rotationZ(Math.PI / 2)],
      [5, 4, rotationZ(Math.PI / 2)],
    ];
    for (const [time, x, q] of expectations) {
      player.time = time;
      close(translationOf(node), [x, 0, 0], `cross-fade at ${time} s: translation`, 1e-9);
      close(rotation(), q, `cross-fade at ${time} s: rotation`, 1e-6);
      assert.ok(Math.abs(a.effectiveWeightAt(time) + b.effectiveWeightAt(time) - 1) < EPS, 'weights sum to 1');
    }
  });

  test('blending takes the short way between q and a negated quaternion of another clip', () => {
    const node = new Transform();
    const player = new AnimationPlayer();
    const turn = (q: number[], name: string) =>
      new AnimationClip([{ target: node, path: 'rotation', sampler: { times: [0], values: q } }], { name });
    player.action(turn(rotationZ(0.2), 'a'), { weight: 0.5 }).play();
    // −q is the same rotation as q; summed as it stands it would cancel the other clip's.
    player
      .action(
        turn(
          rotationZ(0.4).map((x) => -x),
          'b',
        ),
        { weight: 0.5 },
      )
      .play();
    player.update(0);
    const q = Array.from(mat4.getRotation(new Float64Array(4), node.matrix as mat4));
    close(q[3]! < 0 ? q.map((x) => -x) : q, rotationZ(0.3), 'equal weights: the bisector, 0.3 rad', 1e-9);
  });

  test('only targets whose value changed are written', () => {
    const moving = new Transform();
    const still = new Transform();
    /** A stand-in for a shape with morph targets that counts assignments. */
    class CountingWeights implements MorphWeightsTarget {
      writes = 0;
      #weights: ArrayLike<number> = [0, 0];
      get morphWeights(): ArrayLike<number> {
        return this.#weights;
      }
      set morphWeights(value: ArrayLike<number>) {
        this.#weights = value;
        this.writes++;
      }
    }
    const weights = new CountingWeights();
    const player = new AnimationPlayer();
    player.action(slide(moving)).play();
    player.action(constant(still, 1, 'still')).play();
    player
      .action(new AnimationClip([{ target: weights, path: 'weights', sampler: { times: [0], values: [0.5, 0] } }]))
      .play();
    player.update(0.1);
    const movingVersion = moving.version;
    const stillVersion = still.version;
    const writes = weights.writes;
    player.update(0.1);
    player.update(0.1);
    console.log(
      `  versions after two more updates: moving ${movingVersion} → ${moving.version}, still ${stillVersion} → ${still.version}; weights written ${writes} → ${weights.writes} times`,
    );
    assert.ok(moving.version > movingVersion, 'the moving node is written');
    assert.equal(still.version, stillVersion, 'a node animated to the same value is not written again');
    assert.equal(weights.writes, writes, 'unchanged morph weights are not assigned again');
    close(weights.morphWeights, [0.5, 0], 'the weights');
  });

  test('motionBlurPose(frame) poses sub-frame times after the clock and at(0) puts the scene back', () => {
    const node = new Transform();
    const player = new AnimationPlayer();
    player.action(slide(node)).play();
    player.time = 1;
    const at = player.motionBlurPose(0.2);
    at(0.5);
    close(translationOf(node), [1.1, 0, 0], 'sub-frame at half the frame', 1e-12);
    assert.equal(player.time, 1, 'the clock is unchanged');
    at(0);
    close(translationOf(node), [1, 0, 0], 'at(0)');
  });

  test('a mirroring rest matrix keeps its reflection when one channel is animated', () => {
    const node = Transform.scale(-1, 2, 3);
    const player = new AnimationPlayer();
    player.action(constant(node, 5, 'x5')).play();
    player.update(0);
    close(node.matrix, [-1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 3, 0, 5, 0, 0, 1], 'matrix', 1e-12);
  });
});

function normalized(q: number[]): number[] {
  const l = Math.hypot(...q);
  return q.map((x) => x / l);
}

describe('bad clips are refused by name', () => {
  const node = new Transform();
  const refuse = (make: () => unknown, pattern: RegExp) => {
    assert.throws(make, (error: unknown) => {
      assert.ok(error instanceof AnimationError, String(error));
      console.log(`  ${(error as Error).message}`);
      assert.match((error as Error).message, pattern);
      return true;
    });
  };
  test('times that do not increase, values of the wrong length, wrong targets and paths', () => {
    const channel = (sampler: AnimationSamplerData, path: TransformPath = 'translation') => [
      { target: node, path, sampler },
    ];
    refuse(
      () => new AnimationClip(channel({ times: [0, 1, 1], values: new Array(9).fill(0) }), { name: 'walk' }),
      /AnimationClip "walk" channels\[0\]: sampler\.times\[2\]: expected times strictly increasing, got 1 after 1/,
    );
    refuse(
      () => new AnimationClip(channel({ times: [0, 1], values: [0, 0, 0, 1] }), { name: 'walk' }),
      /channels\[0\]: sampler\.values: expected 6 numbers/,
    );
    refuse(
      () =>
        new AnimationClip(channel({ times: [0, 1], values: new Array(18).fill(0), interpolation: 'CUBIC' as never })),
      /sampler\.interpolation: expected STEP, LINEAR or CUBICSPLINE/,
    );
    refuse(
      () => new AnimationClip(channel({ times: [0, Number.NaN], values: new Array(6).fill(0) })),
      /sampler\.times\[1\]: expected a finite number, got NaN/,
    );
    refuse(
      () => new AnimationClip(channel({ times: [0], values: [0, 0, 0, 0] }, 'rotation')),
      /key 0 is the zero quaternion/,
    );
    refuse(
      () =>
        new AnimationClip([
          { target: {} as Transform, path: 'rotation', sampler: { times: [0], values: [0, 0, 0, 1] } },
        ]),
      /channels\[0\]: target: a rotation channel needs a Transform node/,
    );
    refuse(
      () => new AnimationClip([{ target: node, path: 'skew' as never, sampler: { times: [0], values: [0] } }]),
      /path: expected one of translation, rotation, scale, weights/,
    );
    refuse(
      () =>
        new AnimationClip([
          { target: { morphWeights: [0, 0, 0] }, path: 'weights', sampler: { times: [0, 1], values: [0, 0, 1, 1] } },
        ]),
      /2 weights per key, but the target has 3 morph targets/,
    );
    refuse(
      () =>
        new AnimationClip(
          [
            { target: node, path: 'scale', sampler: { times: [0], values: [1, 1, 1] } },
            { target: node, path: 'scale', sampler: { times: [0], values: [2, 2, 2] } },
          ],
          { name: 'twice' },
        ),
      /AnimationClip "twice" channels\[1\]: drives the scale of a target another channel of the clip drives/,
    );
  });
});
