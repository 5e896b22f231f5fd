import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import type { CSGOptions } from '../src/csg/render-csg.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { GpuProgram } from '../src/gl/program.js';
import {
  basicScene, camera, chainScene, compare, concaveScene, gridScene, manyHolesScene, depthEncodingShaders, gpuPrimitives, referenceDepth, renderProduct, widgetScene,
  type Camera, type ScenePrimitive,
} from './csg-fixtures.js';

const size = 160;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const depthProgram = new GpuProgram(device, depthEncodingShaders.vertex, depthEncodingShaders.fragment, 'test depth encoding');

function check(name: string, scene: ScenePrimitive[], cam: Camera, options: CSGOptions) {
  const primitives = gpuPrimitives(device, scene, cam);
  const ref = referenceDepth(scene, cam, size, size);
  renderProduct(device, depthProgram, primitives, options);
  const { pixels, ms, report } = renderProduct(device, depthProgram, primitives, options);
  const c = compare(pixels, ref);
  console.log(`${name} [${report.algorithm}${report.variant ? `/${report.variant}` : ''}, ${report.depthComplexity}]: mismatch ${(c.mismatch * 100).toFixed(3)} %, ` +
    `depth error max ${c.maxDepthError.toExponential(2)} rms ${c.rmsDepthError.toExponential(2)}, ${ms.toFixed(1)} ms, k=${report.measuredDepthComplexity ?? '-'}, ` +
    `layers ${report.layers ?? '-'}, passes ${report.passes}, ${report.draws} draws, ${report.queries} queries`);
  assert.ok(c.covered > size * size * 0.05);
  assert.ok(c.mismatch <= 0.005, `coverage mismatch ${(c.mismatch * 100).toFixed(3)} %`);
  assert.ok(c.maxDepthError < 1e-4, `max depth error ${c.maxDepthError}`);
  return report;
}

const cam = camera([2.2, 1.8, 3.6], 1);
const front = camera([0.3, 0.4, 6], 1, 2, 12);

describe('depth complexity by stencil counting (1-pixel GPU readback)', () => {
  test('SCS: the subtraction sequence shrinks to k repetitions and the image stays exact', () => {
    const widget = check('widget', widgetScene(), cam, { algorithm: 'scs', depthComplexity: 'stencil' });
    const chain = check('chain', chainScene(), front, { algorithm: 'scs', depthComplexity: 'stencil' });
    const grid = check('grid', gridScene(), front, { algorithm: 'scs', depthComplexity: 'stencil' });
    // Three cylinders cross at the centre, the chain's three spheres line up on screen, the grid's holes never overlap.
    assert.equal(widget.measuredDepthComplexity, 3);
    assert.equal(chain.measuredDepthComplexity, 3);
    assert.equal(chain.passes, 7, 'k = n: the full sequence (P1 P2 P3)² P1');
    assert.equal(grid.measuredDepthComplexity, 1);
    assert.equal(grid.passes, 4, 'k = 1: each hole once instead of 13 subtractions');
  });
  test('layered Goldfeather: as many layers as the stencil count', () => {
    for (const [name, scene, c] of [['basic', basicScene(), cam], ['widget', widgetScene(), cam], ['chain', chainScene(), front]] as const) {
      const r = check(name, scene, c, { algorithm: 'goldfeather', depthComplexity: 'stencil' });
      assert.equal(r.variant, 'layered');
      assert.equal(r.layers, r.measuredDepthComplexity);
    }
  });
  test('a concave primitive (torus, convexity 2) renders with layered Goldfeather', () => {
    const concaveCam = camera([0.5, 2.6, 3.4], 1);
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
    const gf = check('widget', widgetScene(), cam, { algorithm: 'goldfeather', depthComplexity: 'occlusion-query' });
    assert.equal(gf.variant, 'layered');
    // Through the centre: sphere and cube front faces and three cylinder back faces.
    assert.equal(gf.layers, 5);
    check('basic', basicScene(), cam, { algorithm: 'scs', depthComplexity: 'occlusion-query' });
    const grid = check('grid', gridScene(), front, { algorithm: 'scs', depthComplexity: 'occlusion-query' });
    // Each hole changes the depth once; the second round of four finds nothing to do and stops.
    assert.equal(grid.passes, 8);
  });
});

describe('more than 255 primitives', () => {
  test('a slab minus 300 spheres: SCS and layered Goldfeather with stencil-counted depth complexity', () => {
    const scene = manyHolesScene(20, 15);
    const scs = check('300 holes', scene, front, { algorithm: 'scs', depthComplexity: 'stencil' });
    assert.equal(scs.measuredDepthComplexity, 1);
    assert.equal(scs.passes, 300);
    const gf = check('300 holes', scene, front, { algorithm: 'goldfeather', depthComplexity: 'stencil' });
    assert.equal(gf.layers, 2, 'slab front face and a hole\'s back face');
  });
});
