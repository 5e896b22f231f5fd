import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, test } from 'node:test';
import { ContextLostError } from '../src/gl/errors.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, sphere } from '../src/scene/generators.js';
import { DirectionalLight, PointLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { loadScene } from '../src/scene/scene-file.js';
import { differingPixels } from './helpers/image-compare.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');

function testScene(): Scene {
  const checker = new Uint8Array(4 * 4 * 4).map((_, i) => ((((i >> 2) % 4) + ((i >> 4) % 4)) % 2 ? 230 : 40));
  return new Scene(
    [
      new DirectionalLight({ direction: [-0.3, -1, -0.5], color: [1, 0.9, 0.8] }),
      new PointLight({ position: [2, 2, 2], intensity: 6, color: [0.4, 0.6, 1] }),
      new Texture({ width: 4, height: 4, data: checker }, { filter: 'nearest' }),
      new Shape(box({ width: 1.5, height: 1.5, depth: 1.5 }), { material: { diffuse: [0.9, 0.3, 0.2] } }),
      Transform.translate(1.4, 0.2, 0),
      new Shape(sphere({ radius: 0.6 }), { material: { diffuse: [0.2, 0.8, 0.3], specular: [0.5, 0.5, 0.5] } }),
    ],
    { background: [0.1, 0.1, 0.15, 1] },
  );
}

const camera = new PerspectiveCamera({
  fovY: Math.PI / 3,
  near: 0.1,
  far: 50,
  position: [2, 2.5, 5],
  target: [0.5, 0, 0],
});

describe('context loss and restore', () => {
  test('after a lost and restored context the renderer recreates its resources and draws the same image', () => {
    const device = createHeadlessDevice(64, 64);
    const renderer = new Renderer(device);
    const scene = testScene();
    renderer.render(scene, camera);
    const before = device.readPixels();
    const liveBefore = device.resources.count();
    assert.ok(liveBefore > 0);

    let lostEvents = 0;
    let restoredEvents = 0;
    device.onLost(() => lostEvents++);
    device.onRestored(() => restoredEvents++);
    device.simulateContextLoss();
    assert.equal(device.lost, true);
    assert.equal(device.resources.count(), 0, 'a lost context holds no live resources');
    assert.throws(() => device.gl, ContextLostError);
    renderer.render(scene, camera);

    device.simulateContextRestore();
    assert.equal(lostEvents, 1);
    assert.equal(restoredEvents, 1);
    renderer.render(scene, camera);
    const after = device.readPixels();
    const differing = differingPixels(before, after);
    console.log(
      `context restore: ${differing} of ${64 * 64} pixels differ; live resources ${liveBefore} before, ${device.resources.count()} after`,
    );
    assert.equal(differing, 0);
    assert.equal(device.resources.count(), liveBefore, 'the same resources exist again');
    renderer.dispose();
    assert.equal(device.resources.count(), 0, 'dispose frees everything the renderer made');
    device.dispose();
  });

  test('a loss in the middle of a frame ends the frame quietly; the next frames after restore are right', () => {
    const device = createHeadlessDevice(64, 64);
    const renderer = new Renderer(device);
    const scene = testScene();
    renderer.render(scene, camera);
    const before = device.readPixels();

    // The driver resets after the frame's second draw call.
    const gl = device.gl as unknown as Record<'drawElements' | 'drawArrays', (...args: unknown[]) => void>;
    let draws = 0;
    for (const name of ['drawElements', 'drawArrays'] as const) {
      const draw = gl[name].bind(gl);
      gl[name] = (...args: unknown[]) => {
        draw(...args);
        if (++draws === 2) device.simulateContextLoss();
      };
    }
    let lostEvents = 0;
    device.onLost(() => lostEvents++);
    assert.doesNotThrow(() => renderer.render(scene, camera), 'the loss does not escape render()');
    assert.equal(draws, 2, 'the frame stopped drawing at the loss');
    assert.equal(lostEvents, 1);
    assert.doesNotThrow(() => renderer.render(scene, camera), 'frames while lost do nothing');

    device.simulateContextRestore();
    renderer.render(scene, camera);
    const differing = differingPixels(before, device.readPixels());
    console.log(`loss mid-frame, then restore: ${differing} of ${64 * 64} pixels differ`);
    assert.equal(differing, 0);
    renderer.dispose();
    device.dispose();
  });

  test('a loss inside a pass that pushed render states leaves no state pushed, and restore draws the same image', () => {
    const effects = JSON.parse(readFileSync(join(root, 'demos', 'scenes', 'effects.json'), 'utf8'));
    const { scene, camera: fileCamera } = loadScene(effects);
    for (const lossAt of [1, 5, 12]) {
      const device = createHeadlessDevice(64, 64);
      const renderer = new Renderer(device);
      renderer.render(scene, fileCamera!);
      const before = device.readPixels();
      const gl = device.gl as unknown as Record<'drawElements' | 'drawArrays', (...args: unknown[]) => void>;
      let draws = 0;
      let depthAtLoss = 0;
      for (const name of ['drawElements', 'drawArrays'] as const) {
        const draw = gl[name].bind(gl);
        gl[name] = (...args: unknown[]) => {
          draw(...args);
          if (++draws === lossAt) {
            depthAtLoss = device.state.depth;
            device.simulateContextLoss();
          }
        };
      }
      assert.doesNotThrow(() => renderer.render(scene, fileCamera!));
      assert.equal(
        device.state.depth,
        0,
        `loss at draw ${lossAt} (${depthAtLoss} states pushed then): none is left pushed`,
      );
      device.simulateContextRestore();
      renderer.render(scene, fileCamera!);
      const differing = differingPixels(before, device.readPixels());
      console.log(
        `loss at draw ${lossAt} with ${depthAtLoss} render states pushed: ${differing} px differ after restore`,
      );
      assert.equal(differing, 0);
      renderer.dispose();
      device.dispose();
    }
  });
});
