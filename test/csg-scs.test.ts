import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { chooseAlgorithm, renderCSG, type CSGAlgorithm } from '../src/csg/render-csg.js';
import { subtractionSequence } from '../src/csg/scs.js';
import type { Primitive } from '../src/csg/primitive.js';
import { checkProduct, rig } from './csg-check.js';
import { encodedDepth } from './csg-reference.js';
import {
  basicScene,
  chainScene,
  gpuPrimitives,
  releasePrimitives,
  views,
  widgetScene,
  type Camera,
  type ScenePrimitive,
} from './csg-fixtures.js';

const size = 160;
const { device, harness } = rig(size);

const check = (name: string, scene: ScenePrimitive[], cam: Camera, algorithm: CSGAlgorithm) =>
  checkProduct(name, scene, cam, { algorithm }).reports[0]!;

describe('SCS (convex primitives, subtraction sequence)', () => {
  const cam = views.overview();
  test('basic: two spheres intersected minus an ellipsoid matches the ray-cast reference', () => {
    assert.equal(check('basic', basicScene(), cam, 'scs').algorithm, 'scs');
  });
  test('widget: sphere ∩ cube − 3 cylinders matches the ray-cast reference', () => {
    assert.equal(check('widget', widgetScene(), cam, 'scs').algorithm, 'scs');
  });
  test('chained subtractions: a subtracted sphere exposed only through another one needs the full sequence', () => {
    const scene = chainScene();
    const front = views.front();
    check('chain scs', scene, front, 'scs');
    check('chain goldfeather', scene, front, 'goldfeather');
  });
  test('the subtraction sequence is (P1…Pn)^(n−1) P1, or k repetitions for depth complexity k (§7.2.2)', () => {
    assert.deepEqual(subtractionSequence(['a']), ['a']);
    assert.deepEqual(subtractionSequence(['a', 'b', 'c']), ['a', 'b', 'c', 'a', 'b', 'c', 'a']);
    assert.deepEqual(subtractionSequence(['a', 'b', 'c', 'd'], 1), ['a', 'b', 'c', 'd']);
    assert.deepEqual(subtractionSequence(['a', 'b', 'c'], 9), ['a', 'b', 'c', 'a', 'b', 'c', 'a']);
    // Depth complexity n − 1: no chain of all n, so the closing P1 is not needed.
    assert.deepEqual(subtractionSequence(['a', 'b', 'c'], 2), ['a', 'b', 'c', 'a', 'b', 'c']);
  });
});

describe('renderCSG contract', () => {
  const cam = views.overview();
  test("'auto' chooses SCS for convex products and Goldfeather for concave ones, and says why", () => {
    const prims = gpuPrimitives(device, widgetScene(), cam);
    const convex = chooseAlgorithm(prims, 'auto');
    const concave = chooseAlgorithm([...prims.slice(0, 4), { ...prims[4]!, convexity: 2 }], 'auto');
    console.log(`auto: ${convex.reason} | ${concave.reason}`);
    assert.equal(convex.algorithm, 'scs');
    assert.equal(concave.algorithm, 'goldfeather');
    assert.match(concave.reason, /concave/);
    assert.throws(
      () => renderCSG(device, [{ ...prims[0]!, convexity: 2 }], { algorithm: 'scs' }),
      /convex primitives only/,
    );
  });
  test('NaN in a transform is rejected with a clear error', () => {
    const prims = gpuPrimitives(device, basicScene(), cam);
    const bad = new Float32Array(prims[0]!.transform);
    bad[5] = NaN;
    assert.throws(() => renderCSG(device, [{ ...prims[0]!, transform: bad }]), /finite/);
  });
  test('a geometryKey that is neither a string nor a finite number is rejected, naming the primitive', () => {
    const prims = gpuPrimitives(device, basicScene(), cam);
    for (const geometryKey of [Number.NaN, {}, null]) {
      const bad = { ...prims[1]!, geometryKey } as unknown as Primitive;
      assert.throws(
        () => renderCSG(device, [prims[0]!, bad]),
        /primitive 1: geometryKey must be a string or a finite number/,
      );
    }
    assert.doesNotThrow(() => renderCSG(device, [{ ...prims[0]!, geometryKey: 7 }]));
  });
  for (const algorithm of ['goldfeather', 'scs'] as const) {
    test(`${algorithm}: depth already in the buffer hides the product where it is nearer (less-than)`, () => {
      const prims = gpuPrimitives(device, widgetScene(), cam);
      const free = harness.render([prims], { algorithm }).shaded;
      const { gl } = device;
      // Nearer depth on the left half: a scissored clear to depth 0.
      const blocked = harness.render([prims], { algorithm }, () => {
        device.state.push({ scissor: { enabled: true, box: [0, 0, size / 2, size] }, depth: { write: true } });
        gl.clearDepth(0);
        gl.clear(gl.DEPTH_BUFFER_BIT);
        gl.clearDepth(1);
        device.state.pop();
      }).shaded;
      releasePrimitives(gl, prims);
      // Shaded = covered at a depth above 0: shadeNearCaps fills the cleared-to-0 half like a near-plane cap.
      const shadedAt = (image: Uint8Array, i: number) => image[i * 4 + 3]! > 0 && encodedDepth(image, i) > 0;
      let leftFree = 0,
        leftBlocked = 0,
        rightSame = 0,
        rightFree = 0;
      for (let y = 0; y < size; y++)
        for (let x = 0; x < size; x++) {
          const i = y * size + x;
          if (x < size / 2) {
            if (shadedAt(free, i)) leftFree++;
            if (shadedAt(blocked, i)) leftBlocked++;
          } else {
            if (shadedAt(free, i)) rightFree++;
            if (shadedAt(free, i) === shadedAt(blocked, i)) rightSame++;
          }
        }
      console.log(
        `${algorithm}: left half ${leftFree} px covered without, ${leftBlocked} with nearer depth; right half ${rightFree} px unchanged`,
      );
      assert.ok(leftFree > 100);
      assert.equal(leftBlocked, 0);
      assert.equal(rightSame, (size * size) / 2);
    });
  }
});
