/**
 * Ids drawn as flat colours and read back (mirror and CSG tests): a palette of sRGB byte
 * colours far apart, so 8-bit rounding cannot confuse them, and the decoding of a frame
 * into the nearest palette id per pixel.
 */

/** The sRGB bytes of id `id`. */
export function paletteColor(id: number): [number, number, number] {
  return [40 + 70 * (id % 3), 40 + 70 * (Math.floor(id / 3) % 3), 40 + 70 * (Math.floor(id / 9) % 3)];
}

/**
 * Per pixel (RGBA bytes) the nearest of the ids 0 … count − 1, or −1 where nothing is
 * nearer than `none`: the background colour (0–1, which wins when it is nearer), or a
 * distance in bytes.
 */
export function decodePaletteIds(pixels: Uint8Array, count: number, none: readonly number[] | number): Int32Array {
  const palette = Array.from({ length: count }, (_, i) => paletteColor(i));
  return Int32Array.from({ length: pixels.length / 4 }, (_, p) => {
    const r = pixels[4 * p]!,
      g = pixels[4 * p + 1]!,
      b = pixels[4 * p + 2]!;
    let best = -1;
    let bestDistance =
      typeof none === 'number' ? none : Math.hypot(r - none[0]! * 255, g - none[1]! * 255, b - none[2]! * 255);
    palette.forEach((c, i) => {
      const d = Math.hypot(r - c[0], g - c[1], b - c[2]);
      if (d < bestDistance) {
        bestDistance = d;
        best = i;
      }
    });
    return best;
  });
}
