/**
 * Error figures of a rendered image against the reference (DESIGN §5: report the
 * error as a number, not just pass/fail). Id and mask images compare exactly, with
 * the pixels next to a silhouette reported apart, since rasterisation and ray
 * casting may legitimately disagree there; depth by max and RMS; colour by
 * pixelmatch plus mean CIE76 ΔE.
 */
import { measureDifference, type Image } from '../helpers/image-compare.js';

/** How an id or mask image differs from the reference. */
export interface LabelMismatch {
  readonly pixels: number;
  readonly mismatched: number;
  /** `mismatched / pixels`. */
  readonly fraction: number;
  /** Pixels within `bandRadius` of a label change in the reference. */
  readonly band: { readonly radius: number; readonly pixels: number; readonly mismatched: number };
  /** Pixels outside the band: where a correct technique must agree. */
  readonly outside: { readonly pixels: number; readonly mismatched: number; readonly fraction: number };
}

/**
 * 1 for every pixel within `radius` pixels of a label change in `labels`: radius 1
 * is both pixels of every differing 4-neighbour pair, each further unit widens it
 * by one pixel (Chebyshev); radius 0 is empty.
 */
export function silhouetteBand(labels: ArrayLike<number>, width: number, height: number, radius: number): Uint8Array {
  const edge = new Uint8Array(width * height);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const p = j * width + i;
      if (i + 1 < width && labels[p] !== labels[p + 1]) edge[p] = edge[p + 1] = 1;
      if (j + 1 < height && labels[p] !== labels[p + width]) edge[p] = edge[p + width] = 1;
    }
  }
  if (radius <= 1) return radius === 1 ? edge : new Uint8Array(width * height);
  const band = new Uint8Array(width * height);
  const reach = radius - 1;
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      if (!edge[j * width + i]) continue;
      for (let y = Math.max(0, j - reach); y <= Math.min(height - 1, j + reach); y++) {
        band.fill(1, y * width + Math.max(0, i - reach), y * width + Math.min(width - 1, i + reach) + 1);
      }
    }
  }
  return band;
}

/**
 * Compares label images (instance ids, or 0/1 masks). The band is the set of pixels
 * touching a label change of the reference (radius 1), widened by `bandRadius − 1`.
 */
export function compareLabels(
  actual: ArrayLike<number>, expected: ArrayLike<number>, width: number, height: number, bandRadius = 1,
): LabelMismatch {
  const pixels = width * height;
  if (actual.length !== pixels || expected.length !== pixels) {
    throw new Error(`label images must hold ${width}x${height} values, got ${actual.length} and ${expected.length}`);
  }
  const band = silhouetteBand(expected, width, height, bandRadius);
  let mismatched = 0, bandPixels = 0, bandMismatched = 0;
  for (let p = 0; p < pixels; p++) {
    const wrong = actual[p] !== expected[p];
    if (wrong) mismatched++;
    if (band[p]) {
      bandPixels++;
      if (wrong) bandMismatched++;
    }
  }
  const outsidePixels = pixels - bandPixels, outsideMismatched = mismatched - bandMismatched;
  return {
    pixels, mismatched, fraction: mismatched / pixels,
    band: { radius: bandRadius, pixels: bandPixels, mismatched: bandMismatched },
    outside: { pixels: outsidePixels, mismatched: outsideMismatched, fraction: outsidePixels === 0 ? 0 : outsideMismatched / outsidePixels },
  };
}

/** e.g. `basic ids: 0.012% differ outside the 1-px band (3/62k); band 4.1% of pixels, 18% of it differs`. */
export function formatLabelMismatch(name: string, m: LabelMismatch): string {
  const bandShare = (m.band.pixels / m.pixels) * 100;
  const bandWrong = m.band.pixels === 0 ? 0 : (m.band.mismatched / m.band.pixels) * 100;
  return `${name}: ${(m.outside.fraction * 100).toFixed(3)}% differ outside the ${m.band.radius}-px silhouette band `
    + `(${m.outside.mismatched}/${m.outside.pixels}); band ${bandShare.toFixed(2)}% of pixels, ${bandWrong.toFixed(1)}% of it differs; `
    + `all pixels ${(m.fraction * 100).toFixed(3)}%`;
}

/** Depth differences over the compared pixels. */
export interface DepthError {
  readonly compared: number;
  readonly max: number;
  readonly rms: number;
  /** Pixel index of the largest difference, −1 when nothing was compared. */
  readonly maxAt: number;
}

/**
 * Depth error where `include(p)` holds (default: where both depths are finite).
 * Pass a mask to leave out the silhouette band or pixels whose ids differ.
 */
export function depthError(actual: ArrayLike<number>, expected: ArrayLike<number>, include?: (pixel: number) => boolean): DepthError {
  let compared = 0, max = 0, sumSq = 0, maxAt = -1;
  for (let p = 0; p < expected.length; p++) {
    const a = actual[p]!, e = expected[p]!;
    if (!Number.isFinite(a) || !Number.isFinite(e) || (include && !include(p))) continue;
    const d = Math.abs(a - e);
    compared++;
    sumSq += d * d;
    if (d > max || maxAt < 0) {
      max = d;
      maxAt = p;
    }
  }
  return { compared, max, rms: compared === 0 ? 0 : Math.sqrt(sumSq / compared), maxAt };
}

/** e.g. `basic view depth: max 3.1e-5, RMS 4.0e-6 over 51234 pixels (world units)`. */
export function formatDepthError(name: string, e: DepthError, unit: string): string {
  return `${name}: max ${e.max.toExponential(2)}, RMS ${e.rms.toExponential(2)} over ${e.compared} pixels (${unit})`;
}

/** Colour differences of two RGBA8 images (sRGB). */
export interface ColorError {
  /** Pixels pixelmatch counts as different, and their fraction. */
  readonly mismatched: number;
  readonly fraction: number;
  /** pixelmatch threshold used. */
  readonly threshold: number;
  /** Mean and largest CIE76 ΔE over all pixels (1 ≈ just noticeable). */
  readonly meanDeltaE: number;
  readonly maxDeltaE: number;
  /** RMSE over R, G, B, 0..255. */
  readonly rmse: number;
}

/** pixelmatch count (via the shared test helper) plus CIE76 ΔE in L*a*b* (D65) from sRGB. */
export function colorError(actual: Image, expected: Image, threshold = 0.1): ColorError {
  const { mismatched, fraction, rmse } = measureDifference(actual, expected, { threshold });
  let sum = 0, max = 0;
  const pixels = actual.width * actual.height;
  for (let p = 0; p < pixels; p++) {
    const a = srgbToLab(actual.data[p * 4]!, actual.data[p * 4 + 1]!, actual.data[p * 4 + 2]!);
    const e = srgbToLab(expected.data[p * 4]!, expected.data[p * 4 + 1]!, expected.data[p * 4 + 2]!);
    const d = Math.hypot(a[0] - e[0], a[1] - e[1], a[2] - e[2]);
    sum += d;
    if (d > max) max = d;
  }
  return { mismatched, fraction, threshold, meanDeltaE: pixels === 0 ? 0 : sum / pixels, maxDeltaE: max, rmse };
}

/** e.g. `shadows colour: 0.40% pixels differ (pixelmatch t=0.1), mean ΔE 0.21, max ΔE 12.3, RMSE 1.2/255`. */
export function formatColorError(name: string, e: ColorError): string {
  return `${name}: ${(e.fraction * 100).toFixed(2)}% pixels differ (pixelmatch t=${e.threshold}), `
    + `mean ΔE ${e.meanDeltaE.toFixed(2)}, max ΔE ${e.maxDeltaE.toFixed(1)}, RMSE ${e.rmse.toFixed(1)}/255`;
}

/** CIE L*a*b* (D65 white) of an 8-bit sRGB colour. */
export function srgbToLab(r: number, g: number, b: number): [number, number, number] {
  const linear = (c: number) => {
    const v = c / 255;
    return v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4;
  };
  const R = linear(r), G = linear(g), B = linear(b);
  const x = (0.4124564 * R + 0.3575761 * G + 0.1804375 * B) / 0.95047;
  const y = 0.2126729 * R + 0.7151522 * G + 0.072175 * B;
  const z = (0.0193339 * R + 0.119192 * G + 0.9503041 * B) / 1.08883;
  const f = (t: number) => (t > (6 / 29) ** 3 ? Math.cbrt(t) : t / (3 * (6 / 29) ** 2) + 4 / 29);
  const fx = f(x), fy = f(y), fz = f(z);
  return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)];
}
