/**
 * A scene beyond the GPU's limits is refused naming the node and the limit, and the
 * renderer and context stay usable: no GL error is left, and the next frame is the
 * image a fresh renderer draws.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { DeviceLimitError } from '../src/gl/errors.js';
import { RenderTarget } from '../src/gl/framebuffer.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box } from '../src/scene/generators.js';
import { DirectionalLight, PointLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Texture } from '../src/scene/texture.js';
import { Renderer } from '../src/renderer.js';

const camera = new PerspectiveCamera({ position: [1.5, 1.2, 3], target: [0, 0, 0], near: 0.5, far: 20 });
const plainScene = (): Scene =>
  new Scene([new DirectionalLight({ direction: [-0.4, -1, -0.3] }), new Shape(box(), { name: 'crate' })]);

function freshImage(scene: Scene): Uint8Array {
  const device = createHeadlessDevice(48, 48);
  const renderer = new Renderer(device);
  renderer.render(scene, camera);
  const pixels = device.readPixels();
  renderer.dispose();
  device.dispose();
  return pixels;
}

function assertUsable(device: ReturnType<typeof createHeadlessDevice>, renderer: Renderer): void {
  assert.equal(device.gl.getError(), device.gl.NO_ERROR, 'no GL error is left on the context');
  const scene = plainScene();
  renderer.render(scene, camera);
  assert.deepEqual(device.readPixels(), freshImage(scene), 'the next frame is what a fresh renderer draws');
}

test('a texture wider than MAX_TEXTURE_SIZE is refused naming the texture and the limit', () => {
  const device = createHeadlessDevice(48, 48);
  const renderer = new Renderer(device);
  const max = device.capabilities.maxTextureSize;
  const wide = new Texture({ width: 2 * max, height: 1, data: new Uint8Array(2 * max * 4) }, { name: 'panorama' });
  assert.throws(
    () => renderer.render(new Scene([wide, new Shape(box())]), camera),
    (e: unknown) =>
      e instanceof DeviceLimitError &&
      e.limit === 'MAX_TEXTURE_SIZE' &&
      e.message.includes('Texture "panorama"') &&
      e.message.includes(`${2 * max}×1`) &&
      e.message.includes(String(max)),
  );
  assertUsable(device, renderer);
  renderer.dispose();
  device.dispose();
});

test('more lights than the shader uniforms hold are refused naming the shape and the limit', () => {
  const device = createHeadlessDevice(48, 48);
  const renderer = new Renderer(device);
  const lights = Array.from({ length: 512 }, (_, i) => new PointLight({ position: [i % 5, 2, 2], intensity: 0.01 }));
  assert.throws(
    () => renderer.render(new Scene([...lights, new Shape(box(), { name: 'crate' })]), camera),
    (e: unknown) =>
      e instanceof DeviceLimitError &&
      e.limit === 'MAX_FRAGMENT_UNIFORM_VECTORS' &&
      e.message.includes('Shape "crate"') &&
      e.message.includes('512 lights'),
  );
  assertUsable(device, renderer);
  // Lights within the limit still compile: the check refuses only what the driver would.
  const many = Array.from({ length: 64 }, (_, i) => new PointLight({ position: [i % 5, 2, 2], intensity: 0.01 }));
  assert.doesNotThrow(() => renderer.render(new Scene([...many, new Shape(box())]), camera));
  renderer.dispose();
  device.dispose();
});

test('a render target beyond MAX_TEXTURE_SIZE is refused naming it and the limit, before anything is allocated', () => {
  const device = createHeadlessDevice(48, 48);
  const renderer = new Renderer(device);
  const max = Math.min(
    device.gl.getParameter(device.gl.MAX_TEXTURE_SIZE),
    device.gl.getParameter(device.gl.MAX_RENDERBUFFER_SIZE),
  );
  const before = device.resources.count();
  assert.throws(
    () => new RenderTarget(device, { width: 2 * max, height: 4, label: 'oversized frame' }),
    (e: unknown) =>
      e instanceof DeviceLimitError &&
      e.message.startsWith('render target "oversized frame": ') &&
      e.message.includes(`${2 * max}×4`) &&
      e.message.includes(String(max)),
  );
  assert.equal(device.resources.count(), before, 'nothing of the refused target stays registered');
  assertUsable(device, renderer);
  renderer.dispose();
  device.dispose();
});
