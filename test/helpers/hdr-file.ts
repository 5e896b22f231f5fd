/** Radiance .hdr files written by Ward's encoding, for tests that decode them. */

/** Ward's float → RGBE: the largest channel's exponent shared by all three. */
function rgbe(r: number, g: number, b: number): [number, number, number, number] {
  const max = Math.max(r, g, b);
  if (max < 1e-32) return [0, 0, 0, 0];
  // 2^(exponent − 1) ≤ max < 2^exponent, as frexp gives it.
  let exponent = Math.ceil(Math.log2(max));
  while (max >= 2 ** exponent) exponent++;
  while (max < 2 ** (exponent - 1)) exponent--;
  const scale = 256 / 2 ** exponent;
  return [Math.floor(r * scale), Math.floor(g * scale), Math.floor(b * scale), exponent + 128];
}

/** One channel of a row in the run-length encoding: runs of equal bytes, literals between. */
function encodeChannel(values: number[]): number[] {
  const out: number[] = [];
  let i = 0;
  while (i < values.length) {
    let run = 1;
    while (i + run < values.length && run < 127 && values[i + run] === values[i]) run++;
    if (run >= 3) {
      out.push(128 + run, values[i]!);
      i += run;
    } else {
      const start = i;
      while (i < values.length && i - start < 128 && !(values[i] === values[i + 1] && values[i] === values[i + 2])) i++;
      out.push(i - start, ...values.slice(start, i));
    }
  }
  return out;
}

/** A .hdr file of `radiance(x, y)`, rows run-length encoded when `rle`. */
export function hdrFile(
  width: number,
  height: number,
  radiance: (x: number, y: number) => [number, number, number],
  options: { rle: boolean; header?: string[] },
): Uint8Array {
  const header = [
    '#?RADIANCE',
    '# made by a test',
    'FORMAT=32-bit_rle_rgbe',
    ...(options.header ?? []),
    '',
    `-Y ${height} +X ${width}`,
    '',
  ];
  const bytes: number[] = [...Buffer.from(header.join('\n'), 'latin1')];
  for (let y = 0; y < height; y++) {
    const pixels = Array.from({ length: width }, (_, x) => rgbe(...radiance(x, y)));
    if (!options.rle) for (const p of pixels) bytes.push(...p);
    else {
      bytes.push(2, 2, width >> 8, width & 0xff);
      for (let c = 0; c < 4; c++) bytes.push(...encodeChannel(pixels.map((p) => p[c]!)));
    }
  }
  return Uint8Array.from(bytes);
}
