/**
 * A scene file with CSG drawn once by a new renderer: the image (also written as a PNG
 * for review) and the number of opaque products `explain()` says were shaded during the
 * visibility transfer.
 */
import { join } from 'node:path';
import type { GLDevice } from '../../src/gl/device.js';
import { Renderer } from '../../src/renderer.js';
import { loadScene } from '../../src/scene/scene-file.js';
import { outputDir, writePng } from './image-compare.js';

/** Draws `file` on `device`, writes test/output/`png`, and reads the CSG note of `explain()`. */
export function renderCSGSceneFile(
  device: GLDevice,
  file: object,
  png: string,
): { pixels: Uint8Array; note: string; inTransfer: number } {
  const { scene, camera } = loadScene(file);
  const renderer = new Renderer(device);
  try {
    renderer.render(scene, camera!);
    const pixels = device.readPixels();
    writePng(join(outputDir, png), { width: device.width, height: device.height, data: pixels });
    const note = renderer
      .explain()
      .split('\n')
      .find((l) => l.startsWith('note: CSG'));
    const count = note && /(\d+) opaque products? shaded during the visibility transfer/.exec(note);
    if (!note || !count) throw new Error(`explain() names no CSG products shaded during the transfer: ${note}`);
    return { pixels, note, inTransfer: Number(count[1]) };
  } finally {
    renderer.dispose();
  }
}
