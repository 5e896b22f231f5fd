/**
 * Radiance HDR (`.hdr`, RGBE) decoding for environment images: Greg Ward's format as
 * panorama tools and HDRI sites write it — a text header (`#?RADIANCE` or `#?RGBE`,
 * `FORMAT=32-bit_rle_rgbe`, optional `EXPOSURE=`), a resolution line `-Y h +X w`, then
 * rows of shared-exponent pixels, flat or in the per-channel run-length encoding of
 * rows 8–32767 pixels wide.
 */
import type { EquirectangularImage } from './environment-light.js';
import { InvalidValueError } from './errors.js';

/** Bytes that are not a Radiance HDR image this decoder reads: an `InvalidValueError` of the file's bytes. */
function notReadable(file: string, detail: string): InvalidValueError {
  return new InvalidValueError(`HDR image "${file}"`, 'bytes', detail);
}

/** The longest header line read: real headers are a few dozen bytes; the cap keeps a binary file from being read as one line. */
const maxHeaderLine = 4096;
/** The most pixels decoded (16384 × 8192, the largest panoramas published), before any memory is allocated for them. */
const maxPixels = 16384 * 8192;

/**
 * Decodes a Radiance HDR file into linear RGB floats, top row first, as an
 * `EnvironmentLight`'s `equirectangular` takes it. `EXPOSURE` in the header is divided
 * out, so values are radiance as written before exposure. Other files (XYZ, bottom-up
 * or right-to-left rows, cut short, a header line over 4 KB, more than 16384 × 8192 pixels or
 * more rows than the bytes can hold) are refused with an `InvalidValueError` naming the file,
 * the last two before anything is allocated.
 *
 * @example
 * ```ts
 * const sky = new EnvironmentLight({ equirectangular: decodeRadianceHDR(readFileSync('sky.hdr'), 'sky.hdr') });
 * ```
 */
export function decodeRadianceHDR(bytes: Uint8Array, file = 'HDR image'): EquirectangularImage {
  const text = (from: number, to: number): string => String.fromCharCode(...bytes.subarray(from, to));
  // The magic bytes first, so that other files are refused before anything is read as a header.
  const magic = ['#?RADIANCE\n', '#?RGBE\n'].find((m) => text(0, m.length) === m);
  if (!magic) throw notReadable(file, `starts with "${text(0, 16).split('\n')[0]}", not #?RADIANCE or #?RGBE`);
  let pos = magic.length;
  const line = (): string => {
    const start = pos;
    const end = Math.min(bytes.length, start + maxHeaderLine);
    while (pos < end && bytes[pos] !== 0x0a) pos++;
    if (pos >= bytes.length) throw notReadable(file, 'ends inside its header');
    if (pos >= end) throw notReadable(file, `has a header line longer than ${maxHeaderLine} bytes`);
    return text(start, pos++);
  };
  let exposure = 1;
  for (let header = line(); header !== ''; header = line()) {
    if (header.startsWith('FORMAT=') && header !== 'FORMAT=32-bit_rle_rgbe')
      throw notReadable(file, `is ${header.slice(7)}; only 32-bit_rle_rgbe (RGB, not XYZ) is read`);
    if (header.startsWith('EXPOSURE=')) {
      const e = Number(header.slice(9));
      if (!(e > 0)) throw notReadable(file, `has ${header}; an exposure is a number above 0`);
      exposure *= e;
    }
  }
  const size = /^-Y (\d+) \+X (\d+)$/.exec(line());
  if (!size) throw notReadable(file, 'has no "-Y height +X width" line: only top-down, left-to-right images are read');
  const height = Number(size[1]);
  const width = Number(size[2]);
  if (!(width > 0 && height > 0)) throw notReadable(file, `is ${width}×${height}`);
  if (width * height > maxPixels)
    throw notReadable(file, `is ${width}×${height}, more than the ${maxPixels} pixels decoded`);
  // The fewest bytes a row can take (four per pixel flat; run-length: 4 bytes of header, runs of at most 127 per channel).
  const rowBytes = width >= 8 && width < 0x8000 ? 4 + 4 * 2 * Math.ceil(width / 127) : 4 * width;
  if ((bytes.length - pos) / rowBytes < height)
    throw notReadable(file, `is ${width}×${height} but ${bytes.length - pos} bytes of pixels cannot hold its rows`);
  const data = new Float32Array(width * height * 3);
  const row = new Uint8Array(width * 4);
  for (let y = 0; y < height; y++) {
    pos = readRow(bytes, pos, row, width, file, y);
    for (let x = 0; x < width; x++) {
      const e = row[4 * x + 3]!;
      // RGBE: (mantissa + ½) / 256 × 2^(e − 128), Ward's rounding; e = 0 is black.
      const scale = e === 0 ? 0 : 2 ** (e - 136) / exposure;
      for (let c = 0; c < 3; c++) data[(y * width + x) * 3 + c] = (row[4 * x + c]! + 0.5) * scale;
    }
  }
  return { width, height, data };
}

/** Reads one row of RGBE pixels into `row` (4 bytes each); returns where the next row starts. */
function readRow(bytes: Uint8Array, pos: number, row: Uint8Array, width: number, file: string, y: number): number {
  const short = () => notReadable(file, `ends in row ${y} of its pixels`);
  if (pos + 4 > bytes.length) throw short();
  const rle =
    width >= 8 && width < 0x8000 && bytes[pos] === 2 && bytes[pos + 1] === 2 && (bytes[pos + 2]! & 0x80) === 0;
  if (!rle) {
    // Flat pixels (old run-length runs of repeated pixels are not read).
    if (pos + 4 * width > bytes.length) throw short();
    row.set(bytes.subarray(pos, pos + 4 * width));
    return pos + 4 * width;
  }
  if (((bytes[pos + 2]! << 8) | bytes[pos + 3]!) !== width)
    throw notReadable(
      file,
      `row ${y} says it is ${(bytes[pos + 2]! << 8) | bytes[pos + 3]!} pixels wide, not ${width}`,
    );
  pos += 4;
  // Each channel in turn: runs (count > 128: one byte repeated count − 128 times) or literal bytes.
  for (let c = 0; c < 4; c++) {
    let x = 0;
    while (x < width) {
      if (pos >= bytes.length) throw short();
      let count = bytes[pos++]!;
      const run = count > 128;
      if (run) count -= 128;
      if (count === 0 || x + count > width)
        throw notReadable(file, `row ${y} has a run of ${count} pixels at ${x} of ${width}`);
      if (run) {
        if (pos >= bytes.length) throw short();
        const value = bytes[pos++]!;
        for (let i = 0; i < count; i++) row[4 * x++ + c] = value;
      } else {
        if (pos + count > bytes.length) throw short();
        for (let i = 0; i < count; i++) row[4 * x++ + c] = bytes[pos++]!;
      }
    }
  }
  return pos;
}
