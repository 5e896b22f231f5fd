/**
 * The bounding-box optimisations of §7.2.3 and `auto`'s choice: primitive batches
 * (primitives whose footprints do not overlap are tested / subtracted together), the
 * footprints' bound of the depth complexity, the draw estimates `auto` weighs, and
 * that an earlier call's offscreen data outside a product's area never leaks into it.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { boxesMayMeet, boxInSpace } from '../src/csg/box-overlap.js';
import type { Primitive } from '../src/csg/primitive.js';
import { layerReach } from '../src/csg/layered-goldfeather.js';
import { footprintDepth, primitiveBatches } from '../src/csg/primitive-batches.js';
import type { Rect } from '../src/csg/screen-bounds.js';
import { checkCSG, checkProduct, rig } from './csg-check.js';
import { gridScene, groovesScene, opencsgCases, views } from './csg-fixtures.js';

const fake = (operation: Primitive['operation']): Primitive => ({
  operation,
  convexity: 1,
  bounds: { min: [0, 0, 0], max: [1, 1, 1] },
  transform: new Float32Array(16),
  draw: () => {},
});

describe('primitive batches and the footprints’ depth bound (§7.2.3)', () => {
  test('primitives with disjoint footprints share a batch, overlapping ones do not, an intersected one (covering the area) is alone', () => {
    const slab = fake('intersection'),
      a = fake('subtraction'),
      b = fake('subtraction'),
      c = fake('subtraction');
    const rects = new Map<Primitive, Rect>([
      [slab, [0, 0, 100, 100]],
      [a, [0, 0, 10, 10]],
      [b, [20, 0, 10, 10]],
      [c, [5, 5, 10, 10]],
    ]);
    const batches = primitiveBatches([slab, a, b, c], (p) => rects.get(p)!, [0, 0, 100, 100]);
    assert.deepEqual(
      batches.map((x) => x.members),
      [[slab], [a, b], [c]],
    );
    assert.deepEqual(batches[1]!.rect, [0, 0, 30, 10], "the scissor of a batch is its members' bounding rectangle");
  });
  test('footprints clipped to the area: overlap outside it does not separate primitives', () => {
    const a = fake('subtraction'),
      b = fake('subtraction');
    const rects = new Map<Primitive, Rect>([
      [a, [0, 0, 60, 10]],
      [b, [40, 0, 60, 10]],
    ]);
    assert.equal(primitiveBatches([a, b], (p) => rects.get(p)!, [0, 0, 50, 100]).length, 2);
    assert.equal(primitiveBatches([a, b], (p) => rects.get(p)!, [0, 0, 45, 100]).length, 2);
    assert.equal(primitiveBatches([a, b], (p) => rects.get(p)!, [0, 0, 40, 100]).length, 1);
  });
  test("a layer's transfer leaves out the candidates that cannot reach it: their own faces and the earlier overlapping ones'", () => {
    const rects: Rect[] = [
      [0, 0, 100, 100],
      [0, 0, 10, 10],
      [20, 0, 10, 10],
      [5, 5, 10, 10],
      [50, 50, 10, 10],
    ];
    // A torus-like first candidate (2 faces), then convex ones: the last overlaps only the first.
    assert.deepEqual(layerReach(rects, [2, 1, 1, 1, 1]), [2, 3, 3, 4, 3]);
    assert.deepEqual(layerReach(rects.slice(1), [1, 1, 1, 1]), [1, 1, 2, 1], 'disjoint footprints reach layer 0 only');
  });
  test('the depth bound is the most footprints over one pixel, weighted by convexity', () => {
    const rects: Rect[] = [
      [0, 0, 10, 10],
      [5, 5, 10, 10],
      [8, 8, 10, 10],
      [30, 30, 5, 5],
    ];
    assert.equal(footprintDepth(rects), 3);
    assert.equal(footprintDepth(rects, [1, 1, 1, 4]), 4);
    assert.equal(
      footprintDepth([
        [0, 0, 10, 10],
        [10, 0, 10, 10],
      ]),
      1,
      'touching edges do not overlap',
    );
    assert.equal(footprintDepth([]), 0);
  });
});

describe('primitives that meet in space (the chains SCS must order)', () => {
  // Perspective (fovy 90°, near 1, far 100) after a camera 10 back on z, then the box's placement.
  const at = (x: number, y: number, z: number): Primitive => {
    const t = new Float32Array([
      1,
      0,
      0,
      0,
      0,
      1,
      0,
      0,
      0,
      0,
      -1.0202,
      -1,
      x,
      y,
      -1.0202 * (z - 10) - 2.0202,
      -(z - 10),
    ]);
    return {
      operation: 'subtraction',
      convexity: 1,
      bounds: { min: [-1, -1, -1], max: [1, 1, 1] },
      transform: t,
      draw: () => {},
    };
  };
  const meet = (a: Primitive, b: Primitive, cut = false) => boxesMayMeet(boxInSpace(a, cut), boxInSpace(b, false));
  test('boxes apart in x or in depth do not meet; overlapping or touching ones do; a box cut by the near plane meets everything', () => {
    assert.equal(meet(at(0, 0, 0), at(2.5, 0, 0)), false);
    assert.equal(
      meet(at(0, 0, 0), at(0, 0, -2.5)),
      false,
      'one behind the other: the footprints overlap, the boxes do not',
    );
    assert.equal(meet(at(0, 0, 0), at(1.5, 0.5, -1)), true);
    assert.equal(meet(at(0, 0, 0), at(2, 0, 0)), true, 'touching faces count as meeting');
    assert.equal(meet(at(0, 0, 0), at(0, 0, -2.5), true), true);
  });
});

describe('batches in the algorithms', () => {
  const front = views.front();
  test('Goldfeather tests the slab alone and its four disjoint holes as one batch: one transfer, 5 parity passes instead of 8', () => {
    const r = checkProduct('grid GF', gridScene(), front, {
      algorithm: 'goldfeather',
      goldfeatherVariant: 'per-primitive',
    }).reports[0]!;
    assert.equal(r.batches, 2);
    assert.equal(r.transfers, 1);
    assert.equal(r.passes, 5, 'the slab against 4 holes, the hole batch against the slab');
  });
  test('SCS subtracts batches: rods whose footprints all overlap stay one per batch; apart in space, one round of them, not the full sequence n(n − 1) + 1', () => {
    const r = checkProduct('grooves 8 SCS', groovesScene(8), front, { algorithm: 'scs' }).reports[0]!;
    assert.equal(r.batches, 8);
    assert.equal(r.passes, 8, 'parallel rods never meet: no subtraction can expose another');
  });
});

describe('auto weighs SCS against Goldfeather by draw estimates and reports them', () => {
  for (const name of ['widget', 'grid2d', 'grid3d', 'pipe'] as const) {
    for (const depthComplexity of ['none', 'stencil', 'occlusion-query'] as const) {
      test(`${name}, auto + ${depthComplexity}: the algorithm with the smaller estimate runs, and the reason names both`, () => {
        const c = opencsgCases[name];
        const r = checkProduct(`${name} auto+${depthComplexity}`, c.products()[0]!, c.camera(), {
          algorithm: 'auto',
          depthComplexity,
        }).reports[0]!;
        const { goldfeather, scs } = r.estimates ?? {};
        assert.ok(goldfeather !== undefined && scs !== undefined, 'both estimates reported');
        assert.equal(r.algorithm, goldfeather < scs ? 'goldfeather' : 'scs');
        assert.match(r.reason, /Goldfeather ≈ \d+/);
        assert.match(r.reason, /SCS ≈ \d+|SCS even with k = 1/);
      });
    }
  }
});

describe('offscreen data of earlier calls', () => {
  test('a product after another: IDs an earlier call left outside its area are not transferred', () => {
    rig(160);
    // The pipe's tubes leave IDs 1 and 2 where the concave product's torus (ID 1) has faces outside the slab's footprint.
    const pipe = opencsgCases.pipe;
    checkCSG('pipe first', pipe.products(), pipe.camera(), { algorithm: 'scs' });
    const c = opencsgCases.concave;
    // Before the transfer was scissored to the product’s area, 24 px of the concave product were wrong here.
    checkProduct('concave after it', c.products()[0]!, c.camera(), { algorithm: 'auto' }, { maxMismatch: 0 });
  });
});
