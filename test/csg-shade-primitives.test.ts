/**
 * shadeCSGPrimitives on OpenCSG's exact scenes: each primitive shaded inside the box its
 * transfers drew (or skipped where none did) gives the very image of shadeCSG's pass over
 * all primitives, and that image matches the ray-traced CSG depth; which primitive shades
 * each pixel matches the ray tracer's (where one primitive's twin in another product lies
 * at exactly the same depth, only the one transferred there shades it, not the last drawn);
 * the boxes are narrower than the products' written area, and primitives no transfer drew
 * are left out.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { shadeCSGPrimitives } from '../src/csg/index.js';
import type { Primitive } from '../src/csg/primitive.js';
import { beginProduct, noteWritten, primitiveShadingScissors } from '../src/csg/shading-area.js';
import type { ResourceOwner } from '../src/gl/resources.js';
import { reference, rig } from './csg-check.js';
import { gpuPrimitives, releasePrimitives } from './csg-fixtures.js';
import { compare, compareIds } from './csg-reference.js';
import { exactCases } from './opencsg-exact-matrix.js';
import { differingPixels } from './helpers/image-compare.js';

const settings = new Set(['auto', 'SCS', 'GF', 'GF layered+OQ', 'SCS+OQ']);

describe("shadeCSGPrimitives on OpenCSG's exact scenes", () => {
  for (const c of exactCases()) {
    const chosen = c.settings.filter((s) => settings.has(s.label));
    if (chosen.length === 0) continue;
    test(`${c.scene} ${c.camera}, ${c.size}²: ${chosen.map((s) => s.label).join(', ')}: the image of shadeCSG, ≤ 0.1 % against the ray tracer`, () => {
      const { device, harness } = rig(c.size);
      const ref = reference(c.products, c.view, c.size);
      const gpu = c.products.map((p) => gpuPrimitives(device, p, c.view));
      try {
        for (const s of chosen) {
          harness.render(gpu, s.options);
          const all = harness.render(gpu, s.options);
          const each = harness.render(gpu, s.options, undefined, true);
          const shaded = differingPixels(all.shaded, each.shaded, { alpha: true });
          const ids = differingPixels(all.ids, each.ids, { alpha: true });
          const error = compare(each.shaded, ref);
          const idError = compareIds(each.ids, ref);
          console.log(
            `${c.scene} ${c.camera} ${s.label}: ${shaded} px of the shaded image and ${ids} px of the ID image differ from shadeCSG's; mismatch ${(error.mismatch * 100).toFixed(3)} %, ID mismatch ${(idError.mismatch * 100).toFixed(3)} % (shadeCSG's ${(compareIds(all.ids, ref).mismatch * 100).toFixed(3)} %)`,
          );
          assert.equal(shaded, 0, 'shaded image differs from shadeCSG');
          assert.ok(error.mismatch <= 0.001, `mismatch ${error.mismatch}`);
          assert.ok(idError.mismatch <= 0.001, `ID mismatch ${idError.mismatch}`);
        }
      } finally {
        for (const p of gpu) releasePrimitives(device.gl, p);
      }
    });
  }

  test('the boxes: narrower than the written area, and a primitive no transfer drew is not shaded (Grid3D, SCS)', () => {
    const c = exactCases().find((x) => x.scene === 'Grid3D' && x.camera === 'outside_rot0')!;
    const { device, harness } = rig(c.size);
    const { gl } = device;
    const gpu = c.products.map((p) => gpuPrimitives(device, p, c.view));
    try {
      harness.render(gpu, { algorithm: 'scs' });
      gl.bindFramebuffer(gl.FRAMEBUFFER, harness.framebuffer);
      const all = gpu.flat();
      const boxes: number[][] = [];
      shadeCSGPrimitives(device, all, (g) => boxes.push([...(g.getParameter(g.SCISSOR_BOX) as Int32Array)]));
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      const x0 = Math.min(...boxes.map((b) => b[0]!));
      const y0 = Math.min(...boxes.map((b) => b[1]!));
      const x1 = Math.max(...boxes.map((b) => b[0]! + b[2]!));
      const y1 = Math.max(...boxes.map((b) => b[1]! + b[3]!));
      const union = (x1 - x0) * (y1 - y0);
      const shaded = boxes.reduce((sum, b) => sum + b[2]! * b[3]!, 0);
      console.log(
        `Grid3D rot0 SCS: ${boxes.length} of ${all.length} primitives shaded, ${shaded} px of boxes against ${all.length} × ${union} px of the written area`,
      );
      assert.ok(boxes.length < all.length, `${boxes.length} of ${all.length} primitives shaded`);
      assert.ok(shaded < 0.5 * boxes.length * union, `boxes ${shaded} px, written area ${union} px`);
    } finally {
      for (const p of gpu) releasePrimitives(device.gl, p);
    }
  });
});

describe('the per-primitive boxes kept between renderCSG and a shading pass', () => {
  const caller = { enabled: false, box: [0, 0, 0, 0] as [number, number, number, number] };
  const primitive = () => ({}) as Primitive;

  test('hold every primitive of a frame, and are forgotten once more than 4,096 are rendered without a shading pass', () => {
    const owner = {} as ResourceOwner;
    beginProduct(owner, null);
    const few = [primitive(), primitive(), primitive()];
    for (const [k, p] of few.entries()) noteWritten(owner, null, [k, k, 2, 2], p);
    assert.equal(primitiveShadingScissors(owner, null, caller)?.size, 3);
    // An application that renders CSG every frame and shades with a pass of its own.
    beginProduct(owner, null);
    for (let frame = 0; frame < 2000; frame++) {
      beginProduct(owner, null);
      for (let k = 0; k < 3; k++) noteWritten(owner, null, [k, k, 2, 2], primitive());
    }
    assert.equal(primitiveShadingScissors(owner, null, caller), undefined, 'boxes dropped: every primitive is shaded');
    beginProduct(owner, null);
    noteWritten(owner, null, [1, 1, 2, 2], few[0]!);
    assert.equal(primitiveShadingScissors(owner, null, caller)?.size, 1, 'a shading pass starts a new area');
  });
});
