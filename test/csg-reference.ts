/**
 * The CPU reference of the CSG tests and the benchmark, and the comparison with it.
 * The reference is the project's one ray tracer (test/reference/ray-tracer.ts, a BVH
 * over float64 world-space triangles) with its CSG visibility
 * (test/reference/csg-visibility.ts: inside-ness by the parity of crossings beyond
 * the point, rays from the near plane, near-plane caps) over the very triangles and
 * transforms the GPU draws — a different method from the GPU's parity counting in
 * the stencil buffer. Node only (three-mesh-bvh).
 */
import assert from 'node:assert/strict';
import type { CSGReport } from '../src/csg/index.js';
import { Group } from '../src/scene/group.js';
import { Mesh as SceneMesh } from '../src/scene/mesh.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import type { Camera, ScenePrimitive } from './csg-fixtures.js';
import { csgVisibility, NEAR_PLANE_CAP, type CsgExpression } from './reference/csg-visibility.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

/**
 * Per pixel (rows bottom to top, as GL): the instance seen (−1 none, {@link NEAR_PLANE_CAP}) and its window depth
 * (1 where none). An instance repeated in several products (same mesh, same matrix: the Pipe's subtracted
 * cylinders and cube) is one surface, so `ids` names its first instance, and {@link twins} maps every instance to it.
 */
export interface ReferenceImage {
  readonly ids: Int32Array;
  /** Instance index → the first instance with the same mesh and matrix. */
  readonly twins: Int32Array;
  readonly windowDepth: Float64Array;
  readonly width: number;
  readonly height: number;
  /** Time the ray tracing took. */
  readonly ms: number;
  /** Pixels where the near plane cuts the result. */
  readonly caps: number;
  /** Pixels where the result is seen (caps included). */
  readonly covered: number;
}

export { NEAR_PLANE_CAP };

/**
 * Ray-casts the union of partial products through every pixel centre. Instances are
 * numbered through the products in order, so seams between products count as edges
 * for {@link compare}'s band.
 */
export function unionReference(
  products: readonly (readonly ScenePrimitive[])[],
  cam: Camera,
  width: number,
  height: number,
): ReferenceImage {
  const start = performance.now();
  const meshes = new Map<ScenePrimitive['mesh'], SceneMesh>();
  const sceneMesh = (m: ScenePrimitive['mesh']) =>
    meshes.get(m) ?? meshes.set(m, new SceneMesh({ positions: m.positions })).get(m)!;
  const root = new Group(
    products
      .flat()
      .map((p) => new Group([new Transform(Array.from(p.model)), new Shape(sceneMesh(p.mesh), { name: p.name })])),
  );
  let instance = 0;
  const tree: CsgExpression = {
    operation: 'union',
    operands: products.map((product) => {
      const intersected: CsgExpression[] = [],
        subtracted: CsgExpression[] = [];
      for (const p of product)
        (p.operation === 'intersection' ? intersected : subtracted).push({ instance: instance++ });
      return {
        operation: 'subtraction',
        operands: [{ operation: 'intersection', operands: intersected }, ...subtracted],
      };
    }),
  };
  const flat = products.flat();
  const twins = Int32Array.from(flat, (p) =>
    flat.findIndex(
      (q) => q.mesh.positions === p.mesh.positions && Array.from(q.model).every((v, k) => v === p.model[k]),
    ),
  );
  const tracer = new ReferenceRayTracer(root);
  try {
    const image = csgVisibility(tracer, cam.view, width, height, products.length === 1 ? tree.operands[0]! : tree, {
      nearCaps: true,
    });
    for (let i = 0; i < image.ids.length; i++) if (image.ids[i]! >= 0) image.ids[i] = twins[image.ids[i]!]!;
    let caps = 0,
      covered = 0;
    for (const id of image.ids) {
      if (id === NEAR_PLANE_CAP) caps++;
      if (id !== -1) covered++;
    }
    return {
      ids: image.ids,
      twins,
      windowDepth: image.windowDepth,
      width,
      height,
      ms: performance.now() - start,
      caps,
      covered,
    };
  } finally {
    tracer.dispose();
  }
}

/** The reference of one partial product. */
export function referenceDepth(
  scene: readonly ScenePrimitive[],
  cam: Camera,
  width: number,
  height: number,
): ReferenceImage {
  return unionReference([scene], cam, width, height);
}

/** Coverage and depth of a read-back depth-encoded image against the reference. */
export interface Comparison {
  /** Pixels whose coverage differs outside a 1-pixel band around reference edges, as a fraction of all pixels. */
  readonly mismatch: number;
  readonly mismatchPixels: number;
  /** Max and RMS window-depth error over pixels covered in both, outside the band. */
  readonly maxDepthError: number;
  readonly rmsDepthError: number;
  /**
   * Max depth error in pixels of the local depth slope (the error divided by the
   * largest depth step to a 4-neighbour in the reference): a rasteriser that snaps
   * vertices to a coarser subpixel grid errs by a fraction of a pixel, which at
   * grazing faces is a large depth error.
   */
  readonly maxSlopeError: number;
  /** Pixels the reference covers. */
  readonly covered: number;
  /** Reference cap pixels the image covers (at any depth). */
  readonly capsCovered: number;
}

/** Decodes the 24-bit depth encoding of test/csg-harness.ts at pixel `i`. */
export function encodedDepth(pixels: Uint8Array, i: number): number {
  return ((pixels[i * 4]! << 16) | (pixels[i * 4 + 1]! << 8) | pixels[i * 4 + 2]!) / 16777215;
}

/** Compares a depth-encoded image (alpha > 0 = covered) with the reference, outside the band where any 8-neighbour sees another id. */
export function compare(pixels: Uint8Array, ref: ReferenceImage): Comparison {
  const { width, height, ids } = ref;
  let mismatchPixels = 0,
    maxErr = 0,
    sumSq = 0,
    n = 0,
    maxSlopeError = 0,
    capsCovered = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const i = y * width + x;
      const refCovered = ids[i] !== -1;
      const gpuCovered = pixels[i * 4 + 3]! > 0;
      if (ids[i] === NEAR_PLANE_CAP && gpuCovered) capsCovered++;
      // The band: any neighbour seeing a different primitive (silhouettes and CSG seams).
      let band = false;
      for (let dy = -1; dy <= 1 && !band; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const xx = x + dx,
            yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
          if (ids[yy * width + xx] !== ids[i]) {
            band = true;
            break;
          }
        }
      }
      if (band) continue;
      if (gpuCovered !== refCovered) {
        mismatchPixels++;
        continue;
      }
      if (!gpuCovered) continue;
      const err = Math.abs(encodedDepth(pixels, i) - ref.windowDepth[i]!);
      maxErr = Math.max(maxErr, err);
      let slope = 0;
      for (const [dx, dy] of [
        [1, 0],
        [-1, 0],
        [0, 1],
        [0, -1],
      ] as const) {
        const xx = x + dx,
          yy = y + dy;
        if (xx >= 0 && yy >= 0 && xx < width && yy < height)
          slope = Math.max(slope, Math.abs(ref.windowDepth[yy * width + xx]! - ref.windowDepth[i]!));
      }
      // Flat regions (slope below the 24-bit quantum) count in quanta instead.
      maxSlopeError = Math.max(maxSlopeError, err / Math.max(slope, 2 ** -24));
      sumSq += err * err;
      n++;
    }
  }
  return {
    mismatch: mismatchPixels / (width * height),
    mismatchPixels,
    maxDepthError: maxErr,
    rmsDepthError: Math.sqrt(sumSq / Math.max(1, n)),
    maxSlopeError,
    covered: ref.covered,
    capsCovered,
  };
}

/** How an ID image of test/csg-harness.ts differs from the reference's ids, outside the band. */
export interface IdComparison {
  /** Pixels showing another primitive (or nothing, or a cap) than the reference, outside the band, as a fraction of all pixels. */
  readonly mismatch: number;
  readonly mismatchPixels: number;
}

/** The reference's id at pixel `i` of an ID image: index over all products, −1 for nothing, {@link NEAR_PLANE_CAP} for caps (white). */
export function decodedId(pixels: Uint8Array, i: number): number {
  if (pixels[i * 4 + 3]! === 0) return -1;
  const v = (pixels[i * 4]! << 16) | (pixels[i * 4 + 1]! << 8) | pixels[i * 4 + 2]!;
  return v === 0xffffff ? NEAR_PLANE_CAP : v - 1;
}

/** Compares an ID image with the reference's ids outside the band where any 8-neighbour sees another id. */
export function compareIds(pixels: Uint8Array, ref: ReferenceImage): IdComparison {
  const { width, height, ids, twins } = ref;
  let mismatchPixels = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const i = y * width + x;
      let band = false;
      for (let dy = -1; dy <= 1 && !band; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const xx = x + dx,
            yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < width && yy < height && ids[yy * width + xx] !== ids[i]) {
            band = true;
            break;
          }
        }
      }
      const id = decodedId(pixels, i);
      if (!band && (id >= 0 && id < twins.length ? twins[id] : id) !== ids[i]) mismatchPixels++;
    }
  }
  return { mismatch: mismatchPixels / (width * height), mismatchPixels };
}

/** Covered pixels of the depth attachment (not caps) that the EQUAL shading pass left empty: its depth is not the caller's own. */
export function unshadedPixels(shaded: Uint8Array, depth: Uint8Array, ref: ReferenceImage): number {
  let unshaded = 0;
  for (let i = 0; i < ref.width * ref.height; i++) {
    if (ref.ids[i] !== -1 && ref.ids[i] !== NEAR_PLANE_CAP && depth[i * 4 + 3]! > 0 && shaded[i * 4 + 3] === 0)
      unshaded++;
  }
  return unshaded;
}

/** One line of figures of a render against the reference (headless-gl and Chromium tests). */
export function describeCheck(
  name: string,
  r: {
    reports: readonly CSGReport[];
    depth: Comparison;
    shaded: Comparison;
    ids: IdComparison;
    unshaded: number;
    ms: number;
    ref: ReferenceImage;
  },
): string {
  const first = r.reports[0]!;
  const many = (f: (x: CSGReport) => unknown) => r.reports.map((x) => f(x) ?? '-').join('/');
  return (
    `${name} [${first.algorithm}${first.variant ? `/${first.variant}` : ''}, ${first.depthComplexity}, clamp ${first.depthClamp}]: ` +
    `mismatch ${(r.depth.mismatch * 100).toFixed(3)} % (${r.depth.mismatchPixels} px of ${r.ref.covered} covered, ${r.ref.caps} cap px), ` +
    `depth error max ${r.depth.maxDepthError.toExponential(2)} (${r.depth.maxSlopeError.toFixed(3)} px of slope) rms ${r.depth.rmsDepthError.toExponential(2)}; ` +
    `EQUAL shading mismatch ${(r.shaded.mismatch * 100).toFixed(3)} %, id mismatch ${(r.ids.mismatch * 100).toFixed(3)} % (${r.ids.mismatchPixels} px), ${r.unshaded} non-cap px missed, caps filled ${r.shaded.capsCovered}/${r.ref.caps}; ` +
    `${r.ms.toFixed(1)} ms, k=${many((x) => x.measuredDepthComplexity)}, layers ${many((x) => x.layers)}, passes ${many((x) => x.passes)}, ` +
    `${r.reports.reduce((s, x) => s + x.draws, 0)} draws, ${r.reports.reduce((s, x) => s + x.queries, 0)} queries, reference ${r.ref.ms.toFixed(0)} ms; ${first.reason}`
  );
}

/** Asserts the figures of a render: coverage of both images, their depth error, the EQUAL pass and the caps. */
export function assertCheck(
  r: { depth: Comparison; shaded: Comparison; ids: IdComparison; unshaded: number; ref: ReferenceImage },
  bounds: { maxMismatch: number; minCoverage: number; depthOk: (c: Comparison) => string | null },
): void {
  const { ref } = r;
  assert.ok(ref.covered > ref.width * ref.height * bounds.minCoverage, 'the scene covers a good part of the image');
  for (const [what, c] of [
    ['depth attachment', r.depth],
    ['EQUAL shading', r.shaded],
  ] as const) {
    assert.ok(
      c.mismatch <= bounds.maxMismatch,
      `${what}: coverage mismatch ${(c.mismatch * 100).toFixed(3)} % exceeds ${(bounds.maxMismatch * 100).toFixed(1)} %`,
    );
    const depthProblem = bounds.depthOk(c);
    assert.equal(depthProblem, null, `${what}: ${depthProblem}`);
  }
  assert.ok(
    r.ids.mismatch <= bounds.maxMismatch,
    `primitive ids: ${(r.ids.mismatch * 100).toFixed(3)} % of the pixels show another primitive than the reference`,
  );
  assert.ok(r.unshaded <= ref.covered * 0.002, `${r.unshaded} pixels fail the EQUAL shading pass`);
  assert.ok(
    ref.caps - r.shaded.capsCovered <= ref.caps * 0.02,
    `${ref.caps - r.shaded.capsCovered} cap pixels left unshaded`,
  );
}
