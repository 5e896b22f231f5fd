/**
 * The headless-gl device and renderer a test file draws with, made once per file and
 * disposed after its tests.
 */
import { after } from 'node:test';
import type { GLDevice } from '../../src/gl/device.js';
import { createHeadlessDevice } from '../../src/gl/headless-context.js';
import { Renderer } from '../../src/renderer.js';

/** A size × size headless device and a renderer on it, both disposed after the file's tests. */
export function headlessRenderer(size: number): { readonly device: GLDevice; readonly renderer: Renderer } {
  const device = createHeadlessDevice(size, size);
  const renderer = new Renderer(device);
  after(() => {
    renderer.dispose();
    device.dispose();
  });
  return { device, renderer };
}
