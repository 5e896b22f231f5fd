/**
 * OpenCSG's example scenes that the other CSG tests do not cover — Grid2D, Grid3D, a
 * three-product pipe and Cuberack — on headless-gl against the CPU ray caster, for
 * every algorithm × depth-complexity setting that is fast enough for a test.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import type { CSGOptions } from '../src/csg/render-csg.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import type { GLDevice } from '../src/gl/device.js';
import { GpuProgram } from '../src/gl/program.js';
import {
  camera, compare, cubeLatticeScene, depthEncodingShaders, gpuPrimitives, grid2DScene, groovesScene, pipeProducts, renderUnion, stackedHolesScene, unionReference,
  type Camera, type ScenePrimitive,
} from './csg-fixtures.js';

/** A device of one size with the depth-encoding shading program, made on first use. */
const rigs = new Map<number, { device: GLDevice; depthProgram: GpuProgram }>();
function rig(size: number): { device: GLDevice; depthProgram: GpuProgram } {
  let r = rigs.get(size);
  if (!r) {
    const device = createHeadlessDevice(size, size);
    r = { device, depthProgram: new GpuProgram(device, depthEncodingShaders.vertex, depthEncodingShaders.fragment, 'test depth encoding') };
    rigs.set(size, r);
  }
  return r;
}
after(() => { for (const r of rigs.values()) r.device.dispose(); });

const settings: readonly CSGOptions[] = (['goldfeather', 'scs'] as const).flatMap((algorithm) =>
  (['none', 'stencil', 'occlusion-query'] as const).map((depthComplexity) => ({ algorithm, depthComplexity })));

/** Renders the union of `products` with every setting in `options` and checks each against one reference. */
function check(name: string, products: ScenePrimitive[][], cam: Camera, options: readonly CSGOptions[], width = 160): void {
  const { device, depthProgram } = rig(width);
  const ref = unionReference(products, cam, width, width);
  const gpu = products.map((p) => gpuPrimitives(device, p, cam));
  for (const o of options) {
    renderUnion(device, depthProgram, gpu, o); // warm-up: programs compile on first use
    const { pixels, ms, reports } = renderUnion(device, depthProgram, gpu, o);
    const c = compare(pixels, ref);
    const r = reports[0]!;
    console.log(`${name} [${o.algorithm}+${o.depthComplexity} → ${r.algorithm}${r.variant ? `/${r.variant}` : ''}, ${r.depthComplexity}]: ` +
      `mismatch ${(c.mismatch * 100).toFixed(3)} % (${c.mismatchPixels} px of ${c.covered} covered), depth error max ${c.maxDepthError.toExponential(2)} ` +
      `rms ${c.rmsDepthError.toExponential(2)}; ${ms.toFixed(0)} ms, k=${reports.map((x) => x.measuredDepthComplexity ?? '-').join('/')}, ` +
      `layers ${reports.map((x) => x.layers ?? '-').join('/')}, passes ${reports.map((x) => x.passes).join('/')}, ${reports.reduce((s, x) => s + x.draws, 0)} draws; reference ${ref.ms.toFixed(0)} ms`);
    assert.equal(r.algorithm, o.algorithm);
    assert.ok(c.covered > width * width * 0.1, 'the scene covers a good part of the image');
    assert.ok(c.mismatch <= 0.005, `coverage mismatch ${(c.mismatch * 100).toFixed(3)} % exceeds 0.5 %`);
    assert.ok(c.maxDepthError < 1e-4, `max depth error ${c.maxDepthError}`);
  }
}

const cam = camera([2.2, 1.8, 3.6], 1);

describe("OpenCSG's example scenes against the ray-cast reference", () => {
  test('Grid2D (slab − 25 spheres), all six settings', () => {
    check('grid2d', [grid2DScene()], camera([1.2, 1.6, 3.8], 1), settings);
  });
  test('Grid3D (cube − 27 spheres), all six settings', () => {
    check('grid3d', [cubeLatticeScene(3)], cam, settings);
  });
  test('pipe (three partial products rendered in turn into one depth buffer), all six settings', () => {
    check('pipe', pipeProducts(), cam, settings);
  });
  test('Cuberack (cube − 343 spheres) at 96², SCS with stencil-counted depth complexity', () => {
    // Only SCS + stencil: without a measured k, SCS runs 343·342 + 1 subtractions and
    // per-primitive Goldfeather 344² parity draws; occlusion queries stop SCS only after
    // ~k·n subtractions with a query each, and layered Goldfeather tests every layer
    // against all 344 primitives (OpenCSG: 35–74 s per frame for these, bench/ times them).
    check('cuberack', [cubeLatticeScene(7)], cam, [{ algorithm: 'scs', depthComplexity: 'stencil' }], 96);
  });
});

describe("the scaling benchmark's scenes render correctly (bench/csg-bench.ts times them without a reference)", () => {
  const front = camera([0.3, 0.4, 6], 1, 2, 12);
  const some = settings.filter((o) => o.depthComplexity !== 'occlusion-query');
  test('slab − 32 spheres in 4-deep chains', () => {
    check('chains 32×4', [stackedHolesScene(32, 4)], front, some);
  });
  test('slab − 32 diagonal rods with overlapping screen boxes', () => {
    check('grooves 32', [groovesScene(32)], front, some);
  });
});
