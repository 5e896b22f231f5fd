import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { chooseAlgorithm, renderCSG, type CSGAlgorithm } from '../src/csg/render-csg.js';
import { subtractionSequence } from '../src/csg/scs.js';
import type { Primitive } from '../src/csg/primitive.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { GpuProgram } from '../src/gl/program.js';
import {
  basicScene, camera, compare, depthEncodingShaders, chainScene, gpuPrimitives, referenceDepth, renderProduct, widgetScene,
  type Camera, type ScenePrimitive,
} from './csg-fixtures.js';

const size = 160;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const depthProgram = new GpuProgram(device, depthEncodingShaders.vertex, depthEncodingShaders.fragment, 'test depth encoding');

const render = (primitives: readonly Primitive[], algorithm: CSGAlgorithm, prepare?: () => void) =>
  renderProduct(device, depthProgram, primitives, { algorithm }, prepare);

function check(name: string, scene: ScenePrimitive[], cam: Camera, algorithm: CSGAlgorithm, maxMismatch = 0.005) {
  const primitives = gpuPrimitives(device, scene, cam);
  const ref = referenceDepth(scene, cam, size, size);
  render(primitives, algorithm); // warm-up: programs compile on first use
  const { pixels, ms, report } = render(primitives, algorithm);
  const c = compare(pixels, ref);
  console.log(`${name} [${report.algorithm}, clamp ${report.depthClamp}]: mismatch ${(c.mismatch * 100).toFixed(3)} % (${c.mismatchPixels} px of ${c.covered} covered), ` +
    `depth error max ${c.maxDepthError.toExponential(2)} rms ${c.rmsDepthError.toExponential(2)}, renderCSG ${ms.toFixed(1)} ms, ${report.draws} draws, ${report.passes} passes; ${report.reason}`);
  assert.ok(c.covered > size * size * 0.05, 'the scene covers a part of the image');
  assert.ok(c.mismatch <= maxMismatch, `coverage mismatch ${(c.mismatch * 100).toFixed(3)} % exceeds ${maxMismatch * 100} %`);
  assert.ok(c.maxDepthError < 1e-4, `max depth error ${c.maxDepthError}`);
  return report;
}

describe('SCS (convex primitives, subtraction sequence)', () => {
  const cam = camera([2.2, 1.8, 3.6], 1);
  test('basic: two spheres intersected minus an ellipsoid matches the ray-cast reference', () => {
    assert.equal(check('basic', basicScene(), cam, 'scs').algorithm, 'scs');
  });
  test('widget: sphere ∩ cube − 3 cylinders matches the ray-cast reference', () => {
    assert.equal(check('widget', widgetScene(), cam, 'scs').algorithm, 'scs');
  });
  test('chained subtractions: a subtracted sphere exposed only through another one needs the full sequence', () => {
    const scene = chainScene();
    const front = camera([0.3, 0.4, 6], 1, 2, 12);
    check('chain scs', scene, front, 'scs');
    check('chain goldfeather', scene, front, 'goldfeather');
  });
  test('the subtraction sequence is (P1…Pn)^(n−1) P1, or k repetitions for depth complexity k (§7.2.2)', () => {
    assert.deepEqual(subtractionSequence(['a']), ['a']);
    assert.deepEqual(subtractionSequence(['a', 'b', 'c']), ['a', 'b', 'c', 'a', 'b', 'c', 'a']);
    assert.deepEqual(subtractionSequence(['a', 'b', 'c', 'd'], 1), ['a', 'b', 'c', 'd']);
    assert.deepEqual(subtractionSequence(['a', 'b', 'c'], 9), ['a', 'b', 'c', 'a', 'b', 'c', 'a']);
  });
});

describe('renderCSG contract', () => {
  const cam = camera([2.2, 1.8, 3.6], 1);
  test("'auto' chooses SCS for convex products and Goldfeather for concave ones, and says why", () => {
    const prims = gpuPrimitives(device, widgetScene(), cam);
    const convex = chooseAlgorithm(prims, 'auto');
    const concave = chooseAlgorithm([...prims.slice(0, 4), { ...prims[4]!, convexity: 2 }], 'auto');
    console.log(`auto: ${convex.reason} | ${concave.reason}`);
    assert.equal(convex.algorithm, 'scs');
    assert.equal(concave.algorithm, 'goldfeather');
    assert.match(concave.reason, /concave/);
    assert.throws(() => renderCSG(device, [{ ...prims[0]!, convexity: 2 }], { algorithm: 'scs' }), /convex primitives only/);
  });
  test('NaN in a transform is rejected with a clear error', () => {
    const prims = gpuPrimitives(device, basicScene(), cam);
    const bad = new Float32Array(prims[0]!.transform); bad[5] = NaN;
    assert.throws(() => renderCSG(device, [{ ...prims[0]!, transform: bad }]), /finite/);
  });
  for (const algorithm of ['goldfeather', 'scs'] as const) {
    test(`${algorithm}: depth already in the buffer hides the product where it is nearer (less-than)`, () => {
      const prims = gpuPrimitives(device, widgetScene(), cam);
      const free = render(prims, algorithm).pixels;
      const { gl } = device;
      // Nearer depth on the left half: a scissored clear to depth 0.
      const blocked = render(prims, algorithm, () => {
        device.state.push({ scissor: { enabled: true, box: [0, 0, size / 2, size] }, depth: { write: true } });
        gl.clearDepth(0); gl.clear(gl.DEPTH_BUFFER_BIT); gl.clearDepth(1);
        device.state.pop();
      }).pixels;
      let leftFree = 0, leftBlocked = 0, rightSame = 0, rightFree = 0;
      for (let y = 0; y < size; y++) for (let x = 0; x < size; x++) {
        const a = (y * size + x) * 4 + 3;
        if (x < size / 2) { if (free[a]! > 0) leftFree++; if (blocked[a]! > 0) leftBlocked++; }
        else { if (free[a]! > 0) rightFree++; if ((free[a]! > 0) === (blocked[a]! > 0)) rightSame++; }
      }
      console.log(`${algorithm}: left half ${leftFree} px covered without, ${leftBlocked} with nearer depth; right half ${rightFree} px unchanged`);
      assert.ok(leftFree > 100);
      assert.equal(leftBlocked, 0);
      assert.equal(rightSame, size * size / 2);
    });
  }
});
