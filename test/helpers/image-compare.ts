/**
 * Image comparison for tests: pixelmatch mismatch count plus RMSE and maximum channel
 * error, PNG I/O and golden images.
 *
 * Row order convention: an {@link Image} in memory is in GL order, rows bottom to top,
 * exactly as `GLDevice.readPixels` returns it. PNG files are top to bottom, so
 * {@link writePng} and {@link readPng} flip the rows; a golden file therefore looks
 * upright in any image viewer while tests compare raw readPixels data.
 */
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import pixelmatch from 'pixelmatch';
import { PNG } from 'pngjs';

const repoRoot = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
/** Where failing comparisons write actual, expected and diff images. */
export const outputDir = join(repoRoot, 'test', 'output');
/** Where golden images live, one `<name>.png` each. */
export const goldenDir = join(repoRoot, 'test', 'golden');

/** RGBA8 pixels, rows bottom to top (GL order). */
export interface Image {
  readonly width: number;
  readonly height: number;
  readonly data: Uint8Array | Uint8ClampedArray;
}

/** How close two images must be. */
export interface Tolerance {
  /** pixelmatch's per-pixel colour threshold, 0..1 (OKLab HyAB distance; 1 = black vs white). Default 0.1. */
  threshold?: number;
  /** Largest allowed fraction of pixels that pixelmatch counts as different, 0..1. Default 0. */
  maxMismatchFraction?: number;
  /** Largest allowed RMSE over the RGB channels, 0..255. Unchecked when absent. */
  maxRmse?: number;
  /**
   * Count pixels pixelmatch classifies as anti-aliasing as differences. Default false
   * (pixelmatch's default): edge pixels that differ only by rasterisation are excused
   * from the count, while RMSE and max error still include them.
   */
  includeAA?: boolean;
}

/** Options of {@link compareImages}. */
export interface CompareOptions extends Tolerance {
  /** Names the comparison in the log line and in the files written on failure. */
  name: string;
}

/** The error figures of one comparison. */
export interface ImageDifference {
  /** Pixels pixelmatch counts as different. */
  mismatched: number;
  /** `mismatched` over all pixels, 0..1. */
  fraction: number;
  /** Root mean square error over the R, G and B channels of all pixels, 0..255. */
  rmse: number;
  /** Largest absolute difference of any R, G or B channel, 0..255. */
  maxError: number;
}

/** Returns a copy of `data` with its rows in the opposite order (GL ⇄ PNG). */
export function flipRows(data: Uint8Array | Uint8ClampedArray, width: number, height: number): Uint8Array {
  const stride = width * 4;
  const out = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++) out.set(data.subarray(y * stride, (y + 1) * stride), (height - 1 - y) * stride);
  return out;
}

/**
 * Pixels whose RGB differ at all between two RGBA8 images of one size; alpha is
 * compared too with `alpha` (where it carries coverage).
 */
export function differingPixels(
  a: Uint8Array | Uint8ClampedArray,
  b: Uint8Array | Uint8ClampedArray,
  { alpha = false }: { readonly alpha?: boolean } = {},
): number {
  let n = 0;
  for (let i = 0; i < a.length; i += 4)
    if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2] || (alpha && a[i + 3] !== b[i + 3])) n++;
  return n;
}

/** Writes a GL-order image as an upright PNG, creating the folder. */
export function writePng(path: string, image: Image): void {
  const png = new PNG({ width: image.width, height: image.height });
  png.data = Buffer.from(flipRows(image.data, image.width, image.height));
  mkdirSync(dirname(path), { recursive: true });
  writeFileSync(path, PNG.sync.write(png));
}

/** Reads a PNG into a GL-order image. */
export function readPng(path: string): Image {
  const png = PNG.sync.read(readFileSync(path));
  return { width: png.width, height: png.height, data: flipRows(png.data, png.width, png.height) };
}

/** Computes the error figures without judging them. */
export function measureDifference(
  actual: Image,
  expected: Image,
  options: Tolerance = {},
): ImageDifference & { diff: Uint8Array } {
  assert.equal(`${actual.width}x${actual.height}`, `${expected.width}x${expected.height}`, 'images differ in size');
  const { width, height } = actual;
  assert.equal(actual.data.length, width * height * 4, 'actual image data does not hold width*height RGBA pixels');
  assert.equal(expected.data.length, width * height * 4, 'expected image data does not hold width*height RGBA pixels');
  const diff = new Uint8Array(width * height * 4);
  const mismatched = pixelmatch(actual.data, expected.data, diff, width, height, {
    threshold: options.threshold ?? 0.1,
    includeAA: options.includeAA ?? false,
  });
  let sumSq = 0;
  let maxError = 0;
  const a = actual.data;
  const e = expected.data;
  for (let i = 0; i < a.length; i += 4) {
    for (let c = 0; c < 3; c++) {
      const d = Math.abs(a[i + c]! - e[i + c]!);
      sumSq += d * d;
      if (d > maxError) maxError = d;
    }
  }
  const pixels = width * height;
  return { mismatched, fraction: mismatched / pixels, rmse: Math.sqrt(sumSq / (pixels * 3)), maxError, diff };
}

/** One line with the figures, e.g. `basic: 0.12% pixels differ (pixelmatch t=0.1), RMSE 1.3/255, max 17`. */
export function formatDifference(name: string, d: ImageDifference, threshold: number): string {
  return `${name}: ${(d.fraction * 100).toFixed(2)}% pixels differ (pixelmatch t=${threshold}), RMSE ${d.rmse.toFixed(1)}/255, max ${d.maxError}`;
}

/**
 * Compares two images, always logs the figures in one line, and throws an assertion
 * error naming the figures and the tolerance when they exceed it. On failure writes
 * `test/output/<name>-actual.png`, `-expected.png` and `-diff.png`.
 */
export function compareImages(actual: Image, expected: Image, options: CompareOptions): ImageDifference {
  const threshold = options.threshold ?? 0.1;
  const maxFraction = options.maxMismatchFraction ?? 0;
  const { diff, ...figures } = measureDifference(actual, expected, options);
  const line = formatDifference(options.name, figures, threshold);
  console.log(line);
  const failures: string[] = [];
  if (figures.fraction > maxFraction)
    failures.push(`mismatch ${(figures.fraction * 100).toFixed(2)}% > allowed ${(maxFraction * 100).toFixed(2)}%`);
  if (options.maxRmse !== undefined && figures.rmse > options.maxRmse)
    failures.push(`RMSE ${figures.rmse.toFixed(2)} > allowed ${options.maxRmse}`);
  if (failures.length > 0) {
    const base = join(outputDir, safeFileName(options.name));
    writePng(`${base}-actual.png`, actual);
    writePng(`${base}-expected.png`, expected);
    writePng(`${base}-diff.png`, { width: actual.width, height: actual.height, data: diff });
    assert.fail(
      `${line}\n  ${failures.join('; ')}\n  images: ${relative(process.cwd(), base)}-{actual,expected,diff}.png`,
    );
  }
  return figures;
}

/** Whether this run rewrites golden images (`npm run test:update-golden` sets UPDATE_GOLDEN=1). */
export function updatingGoldens(): boolean {
  return process.env.UPDATE_GOLDEN === '1';
}

/**
 * Compares `image` with `test/golden/<name>.png`. With UPDATE_GOLDEN=1 it writes the
 * golden instead and returns undefined. A missing golden fails, saying how to make it.
 */
export function expectMatchesGolden(
  image: Image,
  name: string,
  tolerance: Tolerance = {},
): ImageDifference | undefined {
  const path = join(goldenDir, `${safeFileName(name)}.png`);
  if (updatingGoldens()) {
    writePng(path, image);
    console.log(`${name}: golden written to ${relative(process.cwd(), path)}`);
    return undefined;
  }
  if (!existsSync(path)) {
    writePng(join(outputDir, `${safeFileName(name)}-actual.png`), image);
    assert.fail(
      `golden image ${relative(process.cwd(), path)} is missing; check test/output/${safeFileName(name)}-actual.png and create it with \`npm run test:update-golden\``,
    );
  }
  return compareImages(image, readPng(path), { ...tolerance, name });
}

function safeFileName(name: string): string {
  return name.replace(/[^A-Za-z0-9._-]+/g, '-');
}
