import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { IdPass } from '../src/techniques/picking/id-pass.js';
import type { Vec3 } from './reference/camera-rays.js';
import { csgVisibility } from './reference/csg-visibility.js';
import {
  compareLabels,
  depthError,
  formatDepthError,
  formatLabelMismatch,
  silhouetteBand,
} from './reference/metrics.js';
import { mirrorImage, NOT_A_MIRROR } from './reference/mirror-image.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { shadowMask } from './reference/shadow-mask.js';
import { basicScene, readmeScene, traversalScene } from './reference/standard-scenes.js';

const size = 256;
const device = createHeadlessDevice(size, size);
const idPass = new IdPass(device);
after(() => {
  idPass.dispose();
  device.dispose();
});

/** Outside a 1-pixel band at id changes, rasterisation and ray casting of the same triangles must agree. */
const MAX_MISMATCH_OUTSIDE_BAND = 0.001;
/**
 * Linear view depth, GL (float32 vertex transform, interpolated −z) against float64
 * ray casting, where both see the same instance outside the band: float32 rounding
 * of depths up to ~15 units is ~1e-6; 1e-4 world units leaves room for interpolation.
 */
const MAX_VIEW_DEPTH_ERROR = 1e-4;

describe('the reference ray tracer agrees with the GL id pass', () => {
  for (const make of [
    basicScene,
    readmeScene,
    () => traversalScene('perspective'),
    () => traversalScene('orthographic'),
  ]) {
    const { name, scene, camera } = make();
    test(`${name}: same visible instance at every pixel centre off the silhouettes`, () => {
      const gl = idPass.render(scene, camera, { width: size, height: size });
      const tracer = new ReferenceRayTracer(scene);
      const start = performance.now();
      const reference = tracer.render(camera, size, size);
      const elapsed = performance.now() - start;
      tracer.dispose();
      const seen = new Set(reference.ids);
      assert.ok(
        seen.size >= 3,
        `${name}: the view shows only ${seen.size - 1} instance(s); the comparison would prove little`,
      );
      const ids = compareLabels(gl.ids, reference.ids, size, size, 1);
      console.log(formatLabelMismatch(`${name} ids`, ids));
      const band = silhouetteBand(reference.ids, size, size, 1);
      const depth = depthError(gl.viewDepth, reference.viewDepth, (p) => !band[p] && gl.ids[p] === reference.ids[p]);
      console.log(formatDepthError(`${name} linear view depth`, depth, 'world units'));
      console.log(
        `${name}: ray tracer ${elapsed.toFixed(0)} ms per ${size}² image, ${tracer.instanceCount} instances, ${tracer.triangles.instanceOf.length} triangles`,
      );
      assert.ok(
        ids.outside.fraction <= MAX_MISMATCH_OUTSIDE_BAND,
        `${name}: ${(ids.outside.fraction * 100).toFixed(3)}% of pixels outside the band differ`,
      );
      const covered = reference.ids.filter((id, p) => id >= 0 && !band[p]).length;
      assert.ok(
        depth.compared >= covered * 0.99,
        `${name}: depth compared at only ${depth.compared} of ${covered} covered pixels`,
      );
      assert.ok(depth.max <= MAX_VIEW_DEPTH_ERROR, `${name}: view depth error ${depth.max} > ${MAX_VIEW_DEPTH_ERROR}`);
    });
  }

  test('instances are numbered depth-first, one per path through a shared subgraph, inactive Switch children left out', () => {
    const { scene } = traversalScene();
    const tracer = new ReferenceRayTracer(scene);
    const names = tracer.triangles.instances.map((i) => i.shape.name);
    tracer.dispose();
    assert.deepEqual(names, [
      'floor',
      'shared box',
      'shared cone',
      'shared box',
      'shared cone',
      'torus',
      'squashed cylinder',
      'two-sided wall',
      'one-sided wall',
    ]);
  });
});

/** An orthographic view straight down on the floor y = 0, 6 × 6 world units over the image. */
const topView = new OrthographicCamera({
  left: -3,
  right: 3,
  bottom: -3,
  top: 3,
  near: 1,
  far: 20,
  position: [0, 10, 0],
  target: [0, 0, 0],
  up: [0, 0, -1],
});
const floor = () =>
  new Group([Transform.rotate(-Math.PI / 2, [1, 0, 0]), new Shape(plane({ width: 8, height: 8 }), { name: 'floor' })]);

describe('reference hard shadows', () => {
  // A unit cube over y ∈ [1, 2], light travelling along (1, −1, 0): each point moves
  // by +y in x on the floor, so the shadow is [0.5, 2.5] × [−0.5, 0.5], area 2, and
  // it lies beside the cube's footprint, all of it visible from above.
  const scene = new Scene([floor(), Transform.translate(0, 1.5, 0), new Shape(box({ size: 1 }), { name: 'caster' })]);
  const tracer = new ReferenceRayTracer(scene);
  const image = tracer.render(topView, size, size);
  after(() => tracer.dispose());
  const pixelArea = (6 / size) ** 2;
  const light = { direction: [1, -1, 0] as Vec3 };

  /** The mask of pixel centres inside the analytic shadow, compared pixel by pixel (1-pixel band excused) and by area. */
  function expectShadow(
    name: string,
    mask: Uint8Array,
    inShadow: (x: number, z: number) => boolean,
    area: number,
  ): void {
    const pixel = 6 / size;
    const truth = Uint8Array.from({ length: size * size }, (_, p) => {
      const x = -3 + ((p % size) + 0.5) * pixel,
        z = 3 - (Math.floor(p / size) + 0.5) * pixel;
      return inShadow(x, z) ? 1 : 0;
    });
    const measured = mask.reduce((n, v) => n + v, 0) * pixelArea;
    const error = Math.abs(measured - area) / area;
    const labels = compareLabels(mask, truth, size, size, 1);
    console.log(
      `${name}: shadow area ${measured.toFixed(4)} vs analytic ${area.toFixed(4)} (${(error * 100).toFixed(2)}%, pixel-grid quantisation)`,
    );
    console.log(formatLabelMismatch(`${name} mask vs analytic`, labels));
    assert.ok(
      truth.some((v) => v === 1),
      `${name}: the analytic shadow is not in view`,
    );
    assert.equal(
      labels.outside.mismatched,
      0,
      `${name}: ${labels.outside.mismatched} pixels off the shadow's edge differ`,
    );
    // Half a pixel of the boundary per unit of its length may fall either way.
    assert.ok(error < 0.04, `${name}: area ${measured} vs ${area}`);
  }

  test('a cube casts a shadow of its projected area on the floor', () => {
    const mask = shadowMask(tracer, image, light, { casts: (i) => i === 1, receives: (i) => i === 0 });
    expectShadow('directional', mask, (x, z) => x > 0.5 && x < 2.5 && Math.abs(z) < 0.5, 2);
  });

  test('without ShadowCasting on the cube, or Shadowed on the floor, there is no shadow', () => {
    const none = shadowMask(tracer, image, light, { casts: () => false, receives: () => true });
    const unshadowed = shadowMask(tracer, image, light, { casts: () => true, receives: () => false });
    assert.equal(
      none.reduce((n, v) => n + v, 0),
      0,
    );
    assert.equal(
      unshadowed.reduce((n, v) => n + v, 0),
      0,
    );
  });

  test('a point light right above the cube casts a square shadow scaled by similar triangles', () => {
    // Light at y = 4: seen from it the cube's outline is its top face (y = 2), which
    // projects with factor 4 / (4 − 2) to a square of side 2 around the origin; the
    // cube hides the middle unit square from the camera: visible shadow area 4 − 1.
    const mask = shadowMask(
      tracer,
      image,
      { position: [0, 4, 0] },
      { casts: (i) => i === 1, receives: (i) => i === 0 },
    );
    const square = (x: number, z: number, half: number) => Math.abs(x) < half && Math.abs(z) < half;
    expectShadow('point light', mask, (x, z) => square(x, z, 1) && !square(x, z, 0.5), 3);
  });
});

describe('reference mirror images', () => {
  test('a planar floor mirror shows the sphere where the eye ray meets the sphere mirrored below the floor', () => {
    // Looking down obliquely at a floor mirror; the sphere at height 1.2 appears as
    // its mirror image at height −1.2, computed here analytically.
    const radius = 0.5,
      centre: Vec3 = [0.8, 1.2, 0];
    const scene = new Scene([
      floor(),
      Transform.translate(...centre),
      new Shape(sphere({ radius, widthSegments: 96, heightSegments: 48 }), { name: 'sphere' }),
    ]);
    const camera = new OrthographicCamera({
      left: -3,
      right: 3,
      bottom: -3,
      top: 3,
      near: 1,
      far: 30,
      position: [-6, 5, 0],
      target: [0, 0, 0],
    });
    const tracer = new ReferenceRayTracer(scene);
    const image = tracer.render(camera, size, size);
    const ids = mirrorImage(tracer, image, {
      isMirror: (i) => (i === 0 ? 'planar' : false),
      visibleInMirror: () => true,
    });
    let mirrorPixels = 0,
      wrong = 0,
      sphereSeen = 0;
    image.hits.forEach((hit, p) => {
      if (hit?.instance !== 0) {
        assert.equal(ids[p], NOT_A_MIRROR);
        return;
      }
      mirrorPixels++;
      const ray = image.rays.pixel(p % size, Math.floor(p / size));
      const expected = hitsSphere(ray.origin, ray.direction, [centre[0], -centre[1], centre[2]], radius) ? 1 : -1;
      if (expected === 1) sphereSeen++;
      if (ids[p] !== expected) wrong++;
    });
    const none = mirrorImage(tracer, image, {
      isMirror: (i) => (i === 0 ? 'planar' : false),
      visibleInMirror: () => false,
    });
    tracer.dispose();
    console.log(
      `planar mirror: ${wrong}/${mirrorPixels} mirror pixels differ from the analytic image (${sphereSeen} show the sphere)`,
    );
    assert.ok(sphereSeen > 500, `the sphere is seen in only ${sphereSeen} mirror pixels`);
    assert.ok(wrong / sphereSeen < 0.02, `${wrong} pixels differ`);
    assert.ok(
      none.every((id, p) => id === (image.ids[p] === 0 ? -1 : NOT_A_MIRROR)),
      'a mirror that shows nothing still shows something',
    );
  });

  test('an environment-mirror sphere reflects a wall behind the camera where the reflected ray meets it', () => {
    // Viewed along −z; the wall at z = 6 faces −z, so the camera sees its back (culled)
    // and the reflection its front. The analytic reflected ray of the unit sphere hits it.
    const scene = new Scene([
      new Shape(sphere({ radius: 1, widthSegments: 128, heightSegments: 64 }), { name: 'mirror ball' }),
      Transform.translate(0, 0, 6),
      Transform.rotate(Math.PI, [0, 1, 0]),
      new Shape(plane({ width: 40, height: 40 }), { name: 'wall' }),
    ]);
    const camera = new OrthographicCamera({
      left: -1.2,
      right: 1.2,
      bottom: -1.2,
      top: 1.2,
      near: 1,
      far: 30,
      position: [0, 0, 10],
      target: [0, 0, 0],
    });
    const tracer = new ReferenceRayTracer(scene);
    const image = tracer.render(camera, size, size);
    assert.ok(!image.ids.includes(1), "the camera must not see the wall's back face");
    const ids = mirrorImage(tracer, image, {
      isMirror: (i) => (i === 0 ? 'environment' : false),
      visibleInMirror: () => true,
    });
    tracer.dispose();
    let ballPixels = 0,
      wrong = 0;
    const pixel = 2.4 / size;
    image.ids.forEach((id, p) => {
      if (id !== 0) return;
      ballPixels++;
      const x = -1.2 + ((p % size) + 0.5) * pixel,
        y = -1.2 + (Math.floor(p / size) + 0.5) * pixel;
      const z = Math.sqrt(Math.max(0, 1 - x * x - y * y));
      // r = d − 2 (d·n) n with d = (0, 0, −1), n = (x, y, z).
      const r: Vec3 = [2 * z * x, 2 * z * y, -1 + 2 * z * z];
      const t = r[2] > 0 ? (6 - z) / r[2] : Infinity;
      const expected = Number.isFinite(t) && Math.abs(x + t * r[0]) < 20 && Math.abs(y + t * r[1]) < 20 ? 1 : -1;
      if (ids[p] !== expected) wrong++;
    });
    console.log(`environment mirror: ${wrong}/${ballPixels} ball pixels differ from the analytic reflection`);
    assert.ok(ballPixels > 10000);
    assert.ok(wrong / ballPixels < 0.01, `${wrong} pixels differ`);
  });
});

describe('reference CSG visibility', () => {
  // Unit spheres A at x = −0.5 and B at x = +0.5, seen along −z from z = 10.
  const scene = new Scene([
    new Group([
      Transform.translate(-0.5, 0, 0),
      new Shape(sphere({ radius: 1, widthSegments: 128, heightSegments: 64 }), { name: 'A' }),
    ]),
    new Group([
      Transform.translate(0.5, 0, 0),
      new Shape(sphere({ radius: 1, widthSegments: 128, heightSegments: 64 }), { name: 'B' }),
    ]),
  ]);
  const camera = new OrthographicCamera({
    left: -1.6,
    right: 1.6,
    bottom: -1.6,
    top: 1.6,
    near: 1,
    far: 30,
    position: [0, 0, 10],
    target: [0, 0, 0],
  });
  const tracer = new ReferenceRayTracer(scene);
  after(() => tracer.dispose());
  const pixel = 3.2 / size;
  /** Front and back z of a unit sphere centred at (cx, 0, 0) at (x, y), or null. */
  const span = (cx: number, x: number, y: number): [number, number] | null => {
    const q = 1 - (x - cx) ** 2 - y * y;
    return q > 0 ? [Math.sqrt(q), -Math.sqrt(q)] : null;
  };

  /** Compares with the analytic surface `expected(x, y)` → [instance, z] or null; 1-pixel band excused. */
  function check(
    name: string,
    result: ReturnType<typeof csgVisibility>,
    expected: (x: number, y: number) => [number, number] | null,
  ): void {
    const truth = new Int32Array(size * size).fill(-1);
    const depth = new Float64Array(size * size).fill(Infinity);
    for (let p = 0; p < size * size; p++) {
      const x = -1.6 + ((p % size) + 0.5) * pixel,
        y = -1.6 + (Math.floor(p / size) + 0.5) * pixel;
      const e = expected(x, y);
      if (e) {
        truth[p] = e[0];
        depth[p] = 10 - e[1];
      }
    }
    const ids = compareLabels(result.ids, truth, size, size, 1);
    const band = silhouetteBand(truth, size, size, 1);
    // Where the surface is steep a facet's radial offset grows by 1/n_z in depth; n_z = |z| on a unit sphere.
    const error = depthError(
      result.viewDepth,
      depth,
      (p) => !band[p] && result.ids[p] === truth[p] && Math.abs(10 - depth[p]!) >= 0.5,
    );
    console.log(formatLabelMismatch(`${name} ids vs analytic`, ids));
    console.log(formatDepthError(`${name} depth vs analytic`, error, 'world units'));
    assert.ok(ids.outside.fraction < 0.002, `${name}: ${ids.outside.mismatched} pixels off the band differ`);
    // 128 × 64 segments: a facet lies within 2 · (π/64)² / 8 ≈ 6e-4 of the sphere radially, ×2 in depth where n_z ≥ 0.5.
    assert.ok(error.max < 1.2e-3, `${name}: depth error ${error.max}`);
    assert.ok(error.compared > 4000, `${name}: only ${error.compared} pixels compared`);
  }

  test('A ∩ B: the lens, each half the surface of the sphere farther away', () => {
    const result = csgVisibility(tracer, camera, size, size, [
      { instance: 0, operation: 'intersection' },
      { instance: 1, operation: 'intersection' },
    ]);
    check('A ∩ B', result, (x, y) => {
      const a = span(-0.5, x, y),
        b = span(0.5, x, y);
      if (!a || !b) return null;
      return a[0] < b[0] ? [0, a[0]] : [1, b[0]];
    });
  });

  test("A − B: A's front outside B, else B's back face inside A", () => {
    const result = csgVisibility(tracer, camera, size, size, {
      operation: 'subtraction',
      operands: [{ instance: 0 }, { instance: 1 }],
    });
    check('A − B', result, (x, y) => {
      const a = span(-0.5, x, y),
        b = span(0.5, x, y);
      if (!a) return null;
      if (!b || a[0] > b[0]) return [0, a[0]];
      return b[1] > a[1] ? [1, b[1]] : null;
    });
  });
});

function hitsSphere(origin: Vec3, direction: Vec3, centre: Vec3, radius: number): boolean {
  const o = [origin[0] - centre[0], origin[1] - centre[1], origin[2] - centre[2]];
  const b = o[0]! * direction[0] + o[1]! * direction[1] + o[2]! * direction[2];
  const c = o[0]! ** 2 + o[1]! ** 2 + o[2]! ** 2 - radius * radius;
  return b * b - c > 0 && -b - Math.sqrt(b * b - c) > 0;
}
