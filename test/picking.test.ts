import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { OrthographicCamera } from '../src/scene/camera.js';
import { box, plane } from '../src/scene/generators.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { PickQueryError, Picker } from '../src/techniques/picking/picking.js';
import { CameraRays, type Vec3 } from './reference/camera-rays.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { basicScene, traversalScene } from './reference/standard-scenes.js';

/** A deterministic generator (mulberry32), so a failure can be replayed. */
function random(seed: number): () => number {
  let a = seed;
  return () => {
    a = (a + 0x6d2b79f5) | 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const relative = (a: Vec3, b: readonly number[]) =>
  Math.hypot(a[0] - b[0]!, a[1] - b[1]!, a[2] - b[2]!) / Math.max(1, Math.hypot(...a));

describe('picking agrees with the reference ray tracer', () => {
  for (const make of [basicScene, () => traversalScene('perspective')]) {
    const { name, scene, camera } = make();
    const width = 320,
      height = 240;

    test(`${name}: pixels picked in DOM coordinates (y down) hit what the ray tracer sees at that pixel`, () => {
      const picker = new Picker();
      const tracer = new ReferenceRayTracer(scene);
      const rays = new CameraRays(camera, width, height);
      const next = random(7);
      let hits = 0,
        worst = 0;
      for (let n = 0; n < 400; n++) {
        const i = Math.floor(next() * width),
          j = Math.floor(next() * height);
        const ray = rays.pixel(i, j);
        const expected = tracer.traceFirst(ray.origin, ray.direction, { far: ray.length });
        // Row j counts from the bottom (GL); DOM rows count from the top.
        const got = picker.pick(scene, { screen: [i + 0.5, height - j - 0.5], camera, width, height });
        assert.equal(
          got?.instance ?? -1,
          expected?.instance ?? -1,
          `${name}: pixel (${i}, ${j}) picks instance ${got?.instance} instead of ${expected?.instance}`,
        );
        if (!got || !expected) continue;
        hits++;
        const instance = tracer.triangles.instances[expected.instance]!;
        assert.equal(got.shape, instance.shape);
        assert.deepEqual(got.path, instance.path);
        assert.equal(got.triangle, expected.triangle - instance.firstTriangle);
        const error = relative(expected.point, got.point);
        worst = Math.max(worst, error);
        assert.ok(error <= 1e-4, `${name}: pixel (${i}, ${j}): point off by ${error} (relative)`);
        assert.ok(
          relative(expected.faceNormal, got.normal) < 1e-6,
          `${name}: normal ${got.normal} vs ${expected.faceNormal}`,
        );
      }
      tracer.dispose();
      console.log(
        `${name}: 400 pixels picked, ${hits} hits, same instances and triangles; worst point error ${worst.toExponential(2)} (relative)`,
      );
      assert.ok(hits > 100, `only ${hits} of 400 pixels hit something`);
    });

    test(`${name}: random world rays hit the same instance at the same point`, () => {
      const picker = new Picker();
      const tracer = new ReferenceRayTracer(scene);
      const next = random(11);
      let hits = 0,
        worst = 0;
      for (let n = 0; n < 400; n++) {
        const origin: Vec3 = [next() * 12 - 6, next() * 6 - 1, next() * 12 - 6];
        const target: Vec3 = [next() * 4 - 2, next() * 2, next() * 4 - 2];
        const direction: Vec3 = [target[0] - origin[0], target[1] - origin[1], target[2] - origin[2]];
        const length = Math.hypot(...direction);
        const unit: Vec3 = [direction[0] / length, direction[1] / length, direction[2] / length];
        const expected = tracer.traceFirst(origin, unit);
        const got = picker.pick(scene, { origin, direction });
        assert.equal(
          got?.instance ?? -1,
          expected?.instance ?? -1,
          `${name}: ray ${n} from [${origin}] picks ${got?.instance} instead of ${expected?.instance}`,
        );
        if (!got || !expected) continue;
        hits++;
        const error = relative(expected.point, got.point);
        worst = Math.max(worst, error);
        assert.ok(error <= 1e-4, `${name}: ray ${n}: point off by ${error}`);
        assert.ok(Math.abs(got.distance - expected.distance) <= 1e-4 * Math.max(1, expected.distance));
        const normalLength = Math.hypot(...got.normal);
        assert.ok(Math.abs(normalLength - 1) < 1e-9, 'the normal is not unit length');
        assert.ok(
          got.normal[0] * unit[0] + got.normal[1] * unit[1] + got.normal[2] * unit[2] <= 0,
          'the normal does not face the ray',
        );
      }
      tracer.dispose();
      console.log(
        `${name}: 400 world rays, ${hits} hits, same instances; worst point error ${worst.toExponential(2)} (relative)`,
      );
      assert.ok(hits > 100, `only ${hits} of 400 rays hit something`);
    });
  }
});

describe('picking conventions', () => {
  // A 4 × 4 view of a box that fills only the upper half (y > 0) of the image.
  const camera = new OrthographicCamera({
    left: -2,
    right: 2,
    bottom: -2,
    top: 2,
    near: 1,
    far: 20,
    position: [0, 0, 10],
    target: [0, 0, 0],
  });
  const mesh = box({ size: 1 });
  const scene = new Scene([Transform.translate(0, 1, 0), new Shape(mesh, { name: 'upper box' })]);

  test('screen y runs down from the top edge, as in DOM events', () => {
    const picker = new Picker();
    const top = picker.pick(scene, { screen: [200, 100], camera, width: 400, height: 400 });
    const bottom = picker.pick(scene, { screen: [200, 300], camera, width: 400, height: 400 });
    assert.equal(top?.shape.name, 'upper box');
    assert.equal(bottom, null);
    assert.ok(Math.abs(top!.point[2] - 0.5) < 1e-6 && Math.abs(top!.point[1] - 1) < 1e-6, `hit at ${top!.point}`);
    assert.deepEqual(top!.normal, [0, 0, 1]);
  });

  test('a mesh edited in place is picked at its new shape once it records the change', () => {
    const picker = new Picker();
    const query = { origin: [0, 1, 10] as Vec3, direction: [0, 0, -1] as Vec3 };
    assert.ok(Math.abs(picker.pick(scene, query)!.point[2] - 0.5) < 1e-6);
    const positions = mesh.positions;
    for (let k = 2; k < positions.length; k += 3) positions[k] *= 3;
    mesh.markChanged();
    const moved = picker.pick(scene, query)!;
    console.log(`after markChanged the front face is hit at z = ${moved.point[2]}`);
    assert.ok(Math.abs(moved.point[2] - 1.5) < 1e-6, `hit at ${moved.point} after the edit`);
  });

  test('back faces are skipped as the renderer culls them unless asked for', () => {
    const picker = new Picker();
    // The plane faces +z; a ray travelling +z meets its back.
    const wall = new Scene([new Shape(plane({ width: 2, height: 2 }), { name: 'wall' })]);
    const fromBehind = { origin: [0, 0, -5] as Vec3, direction: [0, 0, 1] as Vec3 };
    assert.equal(picker.pick(wall, fromBehind), null);
    const back = picker.pick(wall, fromBehind, { backFaces: 'include' });
    assert.equal(back?.shape.name, 'wall');
    assert.deepEqual(back!.normal, [0, 0, -1]);
  });

  test('a filter hides instances, and a ray that is no ray is refused', () => {
    const picker = new Picker();
    const query = { origin: [0, 1, 10] as Vec3, direction: [0, 0, -1] as Vec3 };
    assert.equal(picker.pick(scene, query, { filter: (shape) => shape.name !== 'upper box' }), null);
    assert.throws(() => picker.pick(scene, { origin: [0, 0, 0], direction: [0, 0, 0] }), PickQueryError);
    assert.throws(() => picker.pick(scene, { origin: [Number.NaN, 0, 0], direction: [0, 0, 1] }), PickQueryError);
  });
});
