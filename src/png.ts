/** PNG encoding for headless output (CLI, tests, benchmarks). */
import { PNG } from 'pngjs';

/** Encodes bottom-up RGBA rows (as readPixels returns them) into a top-down PNG. */
export function encodePng(pixels: Uint8Array, width: number, height: number): Buffer {
  const png = new PNG({ width, height });
  const row = width * 4;
  for (let y = 0; y < height; y++) {
    png.data.set(pixels.subarray((height - 1 - y) * row, (height - y) * row), y * row);
  }
  return PNG.sync.write(png);
}
