/**
 * Animated scenes rendered: a box posed by the player draws exactly as the same box
 * placed by a hand-composed Transform, a cached shadow map is not rendered again when
 * only a node it does not see moves, and MotionBlur samples the animation between frames.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { MotionBlur } from '../src/scene/accumulation-effects.js';
import { AnimationClip } from '../src/scene/animation-clip.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { compareImages, type Image } from './helpers/image-compare.js';

const size = 96;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const camera = new PerspectiveCamera({ position: [2.5, 2.5, 3.5], target: [0, 0.3, 0], fovY: 0.8 });

/** A shadowed floor with a static caster and the node `mover` (a box) that casts too when `moverCasts`. */
function studio(mover: Transform, moverCasts: boolean): { scene: Scene; sun: DirectionalLight; caster: Transform } {
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.3, -1, -0.4], intensity: 0.7 });
  sun.shadow = { technique: 'shadow-map', mapSize: 256 };
  const caster = Transform.translate(-0.8, 0.3, -0.4);
  const scene = new Scene(
    [
      new AmbientLight({ intensity: 0.25 }),
      sun,
      new Group([
        new Shadowed({ light: sun }),
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 5, height: 5 }), { name: 'floor' }),
      ]),
      new Group([
        new ShadowCasting({ light: sun }),
        caster,
        new Shape(box({ size: 0.5 }), { name: 'caster', material: { diffuse: [0.9, 0.4, 0.2] } }),
      ]),
      new Group([
        ...(moverCasts ? [new ShadowCasting({ light: sun })] : []),
        mover,
        new Shape(box({ size: 0.6 }), { name: 'mover', material: { diffuse: [0.2, 0.6, 0.9] } }),
      ]),
    ],
    { background: [0.3, 0.4, 0.6, 1] },
  );
  return { scene, sun, caster };
}

/** 2 s: x from 0 to 1.2 and a quarter turn about y, LINEAR; y held at 0.3. */
function turnAndSlide(target: Transform): AnimationClip {
  return new AnimationClip(
    [
      { target, path: 'translation', sampler: { times: [0, 2], values: [0, 0.3, 0, 1.2, 0.3, 0] } },
      {
        target,
        path: 'rotation',
        sampler: { times: [0, 2], values: [0, 0, 0, 1, 0, Math.SQRT1_2, 0, Math.SQRT1_2] },
      },
    ],
    { name: 'turn-and-slide' },
  );
}

function frame(renderer: Renderer, scene: Scene): Image {
  renderer.render(scene, camera);
  return { width: size, height: size, data: device.readPixels() };
}

test('a box posed by the player renders as the same box placed by a hand-composed Transform at that time', () => {
  const mover = new Transform();
  const { scene } = studio(mover, true);
  const player = new AnimationPlayer();
  player.action(turnAndSlide(mover)).play();
  const renderer = new Renderer(device);
  for (const time of [0.5, 1.3]) {
    player.time = time;
    const animated = frame(renderer, scene);
    // By hand: s = time/2 of the way; slerp of a quarter turn is a turn of s·90° about y.
    const s = time / 2;
    const angle = (s * Math.PI) / 2;
    const hand = studio(
      Transform.compose({ translation: [1.2 * s, 0.3, 0], rotation: [0, Math.sin(angle / 2), 0, Math.cos(angle / 2)] }),
      true,
    ).scene;
    const expected = frame(renderer, hand);
    compareImages(animated, expected, { name: `animation-pose-${time}`, threshold: 0, includeAA: true, maxRmse: 0 });
  }
  // The pose moved the box: the frames at 0.5 s and 1.3 s differ.
  player.time = 0.5;
  const early = frame(renderer, scene);
  player.time = 1.3;
  const late = frame(renderer, scene);
  let changed = 0;
  for (let i = 0; i < early.data.length; i += 4) if (early.data[i] !== late.data[i]) changed++;
  console.log(`  ${changed} pixels differ between the poses at 0.5 s and 1.3 s`);
  assert.ok(changed > 50, 'the animation moves the box');
  renderer.dispose();
});

test('a cached shadow map is not rendered again when only a node that casts no shadow of its light moves', () => {
  const mover = new Transform();
  const { scene, caster } = studio(mover, false);
  const player = new AnimationPlayer();
  player.action(turnAndSlide(mover)).play();
  const renderer = new Renderer(device);
  player.time = 0.2;
  frame(renderer, scene);
  const first = renderer.stats.dynamicTextureRenders;
  const version = mover.version;
  player.update(0.5);
  frame(renderer, scene);
  const moved = renderer.stats.dynamicTextureRenders;
  // Now a caster moves too: its shadow must follow.
  const casterPlayer = new AnimationPlayer();
  casterPlayer
    .action(
      new AnimationClip([
        { target: caster, path: 'translation', sampler: { times: [0, 1], values: [-0.8, 0.3, -0.4, -0.4, 0.3, -0.4] } },
      ]),
    )
    .play();
  casterPlayer.update(0.5);
  frame(renderer, scene);
  const casterMoved = renderer.stats.dynamicTextureRenders;
  player.update(0);
  casterPlayer.update(0);
  frame(renderer, scene);
  const still = renderer.stats.dynamicTextureRenders;
  console.log(
    `  shadow maps rendered: ${first} on the first frame, ${moved} after the non-casting box moved (version ${version} → ${mover.version}), ${casterMoved} after the caster moved, ${still} after update(0)`,
  );
  assert.equal(first, 1);
  assert.ok(mover.version > version, 'the player moved the box');
  assert.equal(moved, 0, 'the map does not see the moving box: it stays cached');
  assert.equal(casterMoved, 1, 'a moving caster renders the map again');
  assert.equal(still, 0, 'update(0) changes nothing, so nothing is rendered again');
  renderer.dispose();
});

test('MotionBlur with the player posing sub-frames equals MotionBlur posed by hand at the same times', () => {
  const mover = new Transform();
  const { scene } = studio(mover, true);
  const player = new AnimationPlayer();
  player.action(turnAndSlide(mover)).play();
  player.time = 0.6;
  const renderer = new Renderer(device);
  const still = frame(renderer, scene);
  const frameDuration = 0.4;
  scene.effects = [new MotionBlur({ samples: 4, shutter: 1, at: player.motionBlurPose(frameDuration) })];
  const blurred = frame(renderer, scene);
  assert.equal(renderer.stats.sceneEvaluations, 4);
  assert.equal(player.time, 0.6, 'the clock is where it was');
  const byHand = (t: number) => {
    const s = (0.6 + t * frameDuration) / 2;
    const angle = (s * Math.PI) / 2;
    mover.matrix = Transform.compose({
      translation: [1.2 * s, 0.3, 0],
      rotation: [0, Math.sin(angle / 2), 0, Math.cos(angle / 2)],
    }).matrix;
  };
  scene.effects = [new MotionBlur({ samples: 4, shutter: 1, at: byHand })];
  const expected = frame(renderer, scene);
  compareImages(blurred, expected, { name: 'animation-motion-blur', threshold: 0, includeAA: true, maxRmse: 0 });
  let changed = 0;
  for (let i = 0; i < still.data.length; i += 4) if (still.data[i] !== blurred.data[i]) changed++;
  console.log(`  ${changed} pixels differ between the still frame and the blurred one`);
  assert.ok(changed > 50, 'the blur shows the motion');
  renderer.dispose();
});
