import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import type { CSGOptions } from '../src/csg/render-csg.js';
import { checkProduct, rig } from './csg-check.js';
import {
  basicScene,
  chainScene,
  concaveScene,
  gridScene,
  manyHolesScene,
  views,
  widgetScene,
  type Camera,
  type ScenePrimitive,
} from './csg-fixtures.js';

const { device } = rig(160);
const check = (name: string, scene: ScenePrimitive[], cam: Camera, options: CSGOptions) =>
  checkProduct(name, scene, cam, options).reports[0]!;

const cam = views.overview();
const front = views.front();

describe('depth complexity by stencil counting (1-pixel GPU readback)', () => {
  test('SCS: the subtraction sequence shrinks to k repetitions (counted, or bounded by the footprints) and the image stays exact', () => {
    const widget = check('widget', widgetScene(), cam, { algorithm: 'scs', depthComplexity: 'stencil' });
    const chain = check('chain', chainScene(), front, { algorithm: 'scs', depthComplexity: 'stencil' });
    const grid = check('grid', gridScene(), front, { algorithm: 'scs', depthComplexity: 'stencil' });
    // Three cylinders cross at the centre, the chain's three spheres line up on screen, the grid's holes never overlap.
    assert.equal(widget.measuredDepthComplexity, 3);
    assert.equal(chain.measuredDepthComplexity, 3);
    assert.equal(chain.passes, 7, 'k = n: the full sequence (P1 P2 P3)² P1');
    assert.equal(grid.measuredDepthComplexity, undefined, 'the footprints already bound k by 1: nothing to count');
    assert.equal(grid.batches, 1, 'the four holes never share a pixel: one batch (§7.2.3)');
    assert.equal(grid.passes, 1, 'k = 1 and one batch: one subtraction pass instead of 13');
  });
  test('layered Goldfeather: as many layers as the stencil count', () => {
    for (const [name, scene, c] of [
      ['basic', basicScene(), cam],
      ['widget', widgetScene(), cam],
      ['chain', chainScene(), front],
    ] as const) {
      const r = check(name, scene, c, {
        algorithm: 'goldfeather',
        depthComplexity: 'stencil',
        goldfeatherVariant: 'layered',
      });
      assert.equal(r.variant, 'layered');
      assert.equal(r.layers, r.measuredDepthComplexity);
    }
  });
  test('a concave primitive (torus, convexity 2) renders with layered Goldfeather', () => {
    const concaveCam = views.concave();
    check('concave none', concaveScene(), concaveCam, { algorithm: 'auto' });
    const r = check('concave stencil', concaveScene(), concaveCam, { algorithm: 'auto', depthComplexity: 'stencil' });
    assert.equal(r.algorithm, 'goldfeather');
  });
});

describe('depth complexity by occlusion queries (synchronous on headless-gl)', () => {
  test('headless-gl answers queries in the same task, so the query strategy runs as asked', () => {
    assert.equal(device.capabilities.synchronousOcclusionQueries, true);
  });
  test('SCS stops after n unchanged subtractions; layered Goldfeather at the first empty layer', () => {
    const scs = check('chain', chainScene(), front, { algorithm: 'scs', depthComplexity: 'occlusion-query' });
    assert.equal(scs.depthComplexity, 'occlusion-query');
    assert.ok(scs.queries > 0 && scs.passes <= 7);
    const gf = check('widget', widgetScene(), cam, {
      algorithm: 'goldfeather',
      depthComplexity: 'occlusion-query',
      goldfeatherVariant: 'layered',
    });
    assert.equal(gf.variant, 'layered');
    // Through the centre: sphere and cube front faces and three cylinder back faces.
    assert.equal(gf.layers, 5);
    check('basic', basicScene(), cam, { algorithm: 'scs', depthComplexity: 'occlusion-query' });
    const grid = check('grid', gridScene(), front, { algorithm: 'scs', depthComplexity: 'occlusion-query' });
    // The four disjoint holes are one batch and the footprints bound k by 1: one subtraction pass.
    assert.equal(grid.passes, 1);
  });
});

describe('more than 255 primitives', () => {
  test('a slab minus 300 spheres: SCS subtracts each once (the holes lie apart, nothing to count), layered Goldfeather with stencil-counted depth complexity', () => {
    const scene = manyHolesScene(20, 15);
    const scs = check('300 holes', scene, front, { algorithm: 'scs', depthComplexity: 'stencil' });
    // No hole meets another in space, so no subtraction can expose another: k is 1 without a stencil count.
    assert.equal(scs.measuredDepthComplexity, undefined);
    // Neighbouring footprints (with their 1-pixel margin) touch, so the 300 holes form a few batches, each subtracted once.
    assert.ok(scs.batches! < 20, `${scs.batches} batches`);
    assert.equal(scs.passes, scs.batches);
    const gf = check('300 holes', scene, front, {
      algorithm: 'goldfeather',
      depthComplexity: 'stencil',
      goldfeatherVariant: 'layered',
    });
    assert.equal(gf.layers, 2, "slab front face and a hole's back face");
  });
});
