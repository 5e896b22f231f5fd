/**
 * Box-filter downsampling of supersampled RGBA8 images, on the CPU so the bench needs
 * no resolve shader in the library. It averages the stored (sRGB-encoded) values, as
 * a multisample resolve does, so supersampling and MSAA are compared alike.
 */

/** Averages each `factor × factor` block of `data` (width × height RGBA8) into one pixel. */
export function boxDownsample(data: Uint8Array, width: number, height: number, factor: number): Uint8Array {
  if (factor === 1) return data;
  if (width % factor !== 0 || height % factor !== 0)
    throw new RangeError(`${width}×${height} is not a multiple of the factor ${factor}`);
  const w = width / factor,
    h = height / factor;
  const out = new Uint8Array(w * h * 4);
  const area = factor * factor;
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      for (let c = 0; c < 4; c++) {
        let sum = 0;
        for (let dy = 0; dy < factor; dy++) {
          const row = ((y * factor + dy) * width + x * factor) * 4 + c;
          for (let dx = 0; dx < factor; dx++) sum += data[row + dx * 4]!;
        }
        out[(y * w + x) * 4 + c] = Math.round(sum / area);
      }
    }
  }
  return out;
}
