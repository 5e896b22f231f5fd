/**
 * The check every headless-gl CSG test runs: upload a scene, render it with one
 * setting through {@link CSGHarness}, compare both images (EQUAL shading and the
 * depth attachment) with the ray-traced reference, print the figures, assert the
 * issue's bound (coverage mismatch ≤ 0.5 % outside the 1-pixel band) and a depth error
 * far below a depth step.
 */
import { after } from 'node:test';
import type { CSGOptions, CSGReport } from '../src/csg/index.js';
import type { GLDevice } from '../src/gl/device.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { gpuPrimitives, releasePrimitives, type Camera, type ScenePrimitive } from './csg-fixtures.js';
import { CSGHarness } from './csg-harness.js';
import {
  assertCheck,
  compare,
  compareIds,
  describeCheck,
  unionReference,
  unshadedPixels,
  type Comparison,
  type IdComparison,
  type ReferenceImage,
} from './csg-reference.js';

/** A headless device of one size with its harness, made on first use and disposed after the file's tests. */
export interface Rig {
  readonly device: GLDevice;
  readonly harness: CSGHarness;
  readonly size: number;
  warm: boolean;
}

const rigs = new Map<number, Rig>();
after(() => {
  for (const r of rigs.values()) {
    r.harness.dispose();
    r.device.dispose();
  }
  rigs.clear();
});

export function rig(size = 160): Rig {
  let r = rigs.get(size);
  if (!r) {
    const device = createHeadlessDevice(size, size);
    r = { device, harness: new CSGHarness(device, size), size, warm: false };
    rigs.set(size, r);
  }
  return r;
}

/** Reference images by scene, camera and size: several settings compare against one. */
const references = new WeakMap<object, Map<string, ReferenceImage>>();

/** The reference of `products` seen by `cam` at `size`², computed once per scene (its first product array), camera and size. */
export function reference(products: readonly (readonly ScenePrimitive[])[], cam: Camera, size: number): ReferenceImage {
  let byCamera = references.get(products[0]!);
  if (!byCamera) references.set(products[0]!, (byCamera = new Map()));
  const key = `${products.length}:${Array.from(cam.viewProjection).join(',')}@${size}`;
  let ref = byCamera.get(key);
  if (!ref) byCamera.set(key, (ref = unionReference(products, cam, size, size)));
  return ref;
}

/** What {@link checkCSG} measured. */
export interface CheckResult {
  readonly reports: CSGReport[];
  /** The depth attachment against the reference. */
  readonly depth: Comparison;
  /** The EQUAL-shaded image (plus shadeNearCaps) against the reference. */
  readonly shaded: Comparison;
  /** The primitive each pixel shows (EQUAL pass writing primitive ids) against the reference's. */
  readonly ids: IdComparison;
  /** Non-cap pixels the EQUAL pass missed although the depth attachment has them. */
  readonly unshaded: number;
  readonly ms: number;
  readonly ref: ReferenceImage;
}

/** How {@link checkCSG} runs and what it allows. */
export interface CheckOptions {
  readonly size?: number;
  /** Depth already in the buffer before renderCSG. */
  readonly prepare?: () => void;
  /** Largest allowed coverage mismatch (fraction of all pixels); default 0.005, the bound. */
  readonly maxMismatch?: number;
  /** Largest allowed window-depth error; default 1e-4 (llvmpipe errs by < 1e-5). */
  readonly maxDepthError?: number;
  /** Smallest fraction of the image the reference must cover; default 0.05. */
  readonly minCoverage?: number;
}

/**
 * Renders the union of `products` seen by `cam` with `options` (after a warm-up
 * render on a fresh context), compares, prints and asserts.
 */
export function checkCSG(
  name: string,
  products: readonly (readonly ScenePrimitive[])[],
  cam: Camera,
  options: CSGOptions,
  o: CheckOptions = {},
): CheckResult {
  const size = o.size ?? 160;
  const r = rig(size);
  const { device, harness } = r;
  const ref = reference(products, cam, size);
  const gpu = products.map((p) => gpuPrimitives(device, p, cam));
  try {
    // Warm-up on a fresh context: programs compile on first use.
    if (!r.warm) {
      harness.render(gpu, options, o.prepare);
      r.warm = true;
    }
    const images = harness.render(gpu, options, o.prepare);
    const result: CheckResult = {
      reports: images.reports,
      depth: compare(images.depth, ref),
      shaded: compare(images.shaded, ref),
      ids: compareIds(images.ids, ref),
      unshaded: unshadedPixels(images.shaded, images.depth, ref),
      ms: images.ms,
      ref,
    };
    console.log(describeCheck(name, result));
    const maxDepthError = o.maxDepthError ?? 1e-4;
    assertCheck(result, {
      maxMismatch: o.maxMismatch ?? 0.005,
      minCoverage: o.minCoverage ?? 0.05,
      depthOk: (c) =>
        c.maxDepthError < maxDepthError ? null : `max depth error ${c.maxDepthError} ≥ ${maxDepthError}`,
    });
    return result;
  } finally {
    for (const p of gpu) releasePrimitives(device.gl, p);
  }
}

/** {@link checkCSG} for a single partial product. */
export function checkProduct(
  name: string,
  scene: readonly ScenePrimitive[],
  cam: Camera,
  options: CSGOptions,
  o: CheckOptions = {},
): CheckResult {
  return checkCSG(name, [scene], cam, options, o);
}
