/**
 * GPU memory over many different scenes on one renderer. Without a budget every
 * scene's meshes, textures, shadow maps and cubes stay for 120 frames after their last
 * use, so showing a new scene each frame grows memory to 120 scenes' worth (300 effect
 * scenes reached 1.0–1.3 GB). With `gpuMemoryBudget` the renderer frees what the last
 * frame did not use, oldest first, whenever the device holds more than the budget.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import type { GLDevice } from '../src/gl/device.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { EnvironmentMirror, Mirrored } from '../src/scene/mirror.js';
import { Scene } from '../src/scene/scene.js';
import { Shadowed, ShadowCasting } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';

const SIZE = 64;
const SCENES = 500;
const BUDGET = 16 * 1024 * 1024;

/** Scene `i`: meshes, a 64² texture and a 512² shadow map of its own; every tenth has a chrome ball (a 64² cube). */
function sceneNumber(i: number): Scene {
  const sun = new DirectionalLight({ direction: [-1, -2, -0.5] });
  sun.shadow = { technique: 'shadow-map', mapSize: 512 };
  const pixels = new Uint8Array(64 * 64 * 4).fill(40 + (i % 200));
  const ball = i % 10 === 0 ? new EnvironmentMirror({ size: 64 }) : undefined;
  return new Scene([
    new AmbientLight({ intensity: 0.2 }),
    sun,
    new Group([
      ...(ball ? [new Mirrored({ mirror: ball })] : []),
      new ShadowCasting({ light: sun }),
      new Shadowed({ light: sun }),
      new Texture({ width: 64, height: 64, data: pixels }),
      new Shape(box({ width: 1 + i / SCENES })),
      Transform.translate(0, -0.5, 0),
      new Shape(plane({ width: 4, height: 4, widthSegments: 1 + (i % 7) })),
    ]),
    ...(ball ? [new Group([Transform.translate(1.2, 0, 0), ball, new Shape(sphere({ radius: 0.3 }))])] : []),
  ]);
}

const camera = new PerspectiveCamera({ position: [2, 2, 4], target: [0, 0, 0] });

/** Renders every scene once in turn on one renderer; returns the device's GPU bytes after each frame. */
function showAll(device: GLDevice, renderer: Renderer): number[] {
  const bytes: number[] = [];
  for (let i = 0; i < SCENES; i++) {
    renderer.render(sceneNumber(i), camera);
    bytes.push(device.resources.byteSize());
  }
  return bytes;
}

const MiB = (bytes: number) => `${(bytes / 1024 / 1024).toFixed(1)} MiB`;

describe('GPU memory budget', () => {
  test(`${SCENES} different scenes stay within the budget plus the last four frames' own memory`, () => {
    const device = createHeadlessDevice(SIZE, SIZE);
    try {
      // One frame's working set: scene 0 (it has the ball) alone on a fresh renderer.
      const alone = new Renderer(device);
      alone.render(sceneNumber(0), camera);
      const frameBytes = device.resources.byteSize();
      const aloneImage = device.readPixels();
      alone.dispose();

      const unbounded = new Renderer(device, { gpuMemoryBudget: Number.POSITIVE_INFINITY });
      const grown = Math.max(...showAll(device, unbounded));
      unbounded.dispose();

      const renderer = new Renderer(device, { gpuMemoryBudget: BUDGET });
      const bytes = showAll(device, renderer);
      const peak = Math.max(...bytes);
      // What the last four render() calls used is kept over budget (several views per animation frame).
      const bound = BUDGET + 4 * frameBytes;
      console.log(
        `one frame ${MiB(frameBytes)}; ${SCENES} scenes without a budget peak at ${MiB(grown)}, with ${MiB(BUDGET)} at ${MiB(peak)} (bound ${MiB(bound)})`,
      );
      assert.ok(grown > bound, `the scenes must overflow the budget without it to prove anything (${MiB(grown)})`);
      assert.ok(peak <= bound, `GPU memory ${MiB(peak)} exceeds the budget plus four frames, ${MiB(bound)}`);

      // What was freed comes back: scene 0 again renders as it did alone.
      renderer.render(sceneNumber(0), camera);
      assert.deepEqual(device.readPixels(), aloneImage, 'scene 0 rendered after the others differs from scene 0 alone');
      renderer.dispose();
    } finally {
      device.dispose();
    }
  });

  test('two views drawn in turn, together over the budget, do not upload each other again', () => {
    const device = createHeadlessDevice(SIZE, SIZE);
    try {
      const renderer = new Renderer(device, { gpuMemoryBudget: 1.5 * 1024 * 1024 });
      // Each view: a 512² texture (1.3 MiB with mipmaps) and a box of its own.
      const view = (shade: number) =>
        new Scene([
          new AmbientLight({ intensity: 1 }),
          new Texture({ width: 512, height: 512, data: new Uint8Array(512 * 512 * 4).fill(shade) }),
          new Shape(box({ width: 1 + shade / 255 })),
        ]);
      const [a, b] = [view(90), view(180)];
      const { gl } = device;
      let created = 0;
      const count = <F extends (...args: never[]) => unknown>(f: F): F =>
        ((...args: Parameters<F>) => {
          created++;
          return f.apply(gl, args);
        }) as F;
      const originals = { createTexture: gl.createTexture, createBuffer: gl.createBuffer };
      for (let i = 0; i < 3; i++) for (const scene of [a, b]) renderer.render(scene, camera);
      gl.createTexture = count(originals.createTexture);
      gl.createBuffer = count(originals.createBuffer);
      try {
        for (let i = 0; i < 10; i++) for (const scene of [a, b]) renderer.render(scene, camera);
      } finally {
        Object.assign(gl, originals);
      }
      console.log(`A, B, A, B … over a 1.5 MiB budget: ${created} textures and buffers created in 20 frames`);
      assert.equal(created, 0, 'views drawn in turn re-uploaded each other');
      renderer.dispose();
    } finally {
      device.dispose();
    }
  });

  test('a budget that is not a number of bytes is refused by name', () => {
    const device = createHeadlessDevice(8, 8);
    for (const value of [-1, Number.NaN, '1GB'])
      assert.throws(
        () => new Renderer(device, { gpuMemoryBudget: value as number }),
        (error: unknown) =>
          error instanceof InvalidValueError &&
          /^CoreRenderer\.gpuMemoryBudget: expected a number of bytes/.test(error.message),
      );
  });
});
