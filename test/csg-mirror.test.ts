/**
 * Transparent CSG in mirrors. A planar mirror of brightness 1 must show the *virtual
 * scene*: no mirror, the Mirrored shapes once more reflected about its plane, peeled by
 * the camera like any transparent CSG. The pieces here are symmetric about their own
 * z = 0 plane, so their reflection about the mirror plane z = −2 is the same piece moved
 * to z′ = −4 − z (a reflecting transform would turn the primitives inside out). An
 * environment mirror must show, along each pixel's reflected ray, the six 90° views
 * from its centre of the scene without it.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPrimitive, CSGSubtraction, CSGUnion } from '../src/scene/csg.js';
import { box, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { faceAxes, lookup } from './helpers/combination-checks.js';
import {
  camera,
  cutBall,
  cutBallCentre,
  cutBallSurroundings,
  cutBallView,
  flat,
  options,
  pieces,
  wallMirror,
} from './helpers/csg-mirror-scenes.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { differing, regionOf } from './helpers/reflection-reference.js';
import { CameraRays } from './reference/camera-rays.js';
import { csgRayEntry, type CsgExpression } from './reference/csg-visibility.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

type Vec3 = [number, number, number];
const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const dir = join(outputDir, 'csg-mirror');
/** A colour channel may differ by this much (of 255) … */
const CHANNEL = 4;
/** … in at most this share of the compared pixels (edge pixels of the two rasterisations). */
const SHARE = 0.01;

function render(scene: Scene, view = camera): Uint8Array {
  const renderer = new Renderer(device);
  try {
    renderer.render(scene, view);
    return device.readPixels();
  } finally {
    renderer.dispose();
  }
}

describe('transparent CSG in planar mirrors, against the virtual scene', () => {
  for (const technique of ['stencil', 'texture'] as const) {
    test(`${technique} mirror: the reflection of a carved glass block is peeled as the camera peels its reflection`, () => {
      const mirror = new PlanarMirror({ brightness: 1, technique });
      const scene = new Scene([new Mirrored({ mirror }), ...pieces(false), wallMirror(mirror)], options);
      const region = regionOf(new Scene([wallMirror(new PlanarMirror())]), camera, 'mirror', size);
      const got = render(scene);
      const want = render(new Scene([...pieces(false), ...pieces(true)], options));
      const withoutGlass = render(new Scene([...pieces(false), pieces(true)[1]!], options));
      writePng(join(dir, `${technique}.png`), { width: size, height: size, data: got });
      writePng(join(dir, 'virtual-scene.png'), { width: size, height: size, data: want });
      const { pixels, off, worst } = differing(got, want, region, CHANNEL);
      const glass = differing(want, withoutGlass, region, 8).off;
      console.log(
        `${technique} mirror, transparent CSG: ${off} of ${pixels} mirror px differ from the virtual scene by more than ${CHANNEL}/255 (worst ${worst}/255, may be ${Math.floor(pixels * SHARE)}); the reflected solid covers ${glass} px`,
      );
      assert.ok(glass > 400, 'the reflected solid covers too little of the mirror to prove anything');
      assert.ok(off <= pixels * SHARE, `${off} of ${pixels} mirror px differ from the virtual scene`);
    });
  }
});

/** The edge pixels of the union's two rasterisations: its outline and the curve where its products meet. */
const UNION_SHARE = 0.015;

/** A glass block and a ball overlapping it, united (two partial products), centred at z: symmetric about its own z = 0. */
function overlappingUnion(z: number): SceneNode {
  return new Group([
    Transform.translate(2.2, 1.2, z),
    new CSGUnion(
      new CSGPrimitive([
        new Shape(box({ width: 1.6, height: 1.1, depth: 0.8 }), {
          name: 'united block',
          attributes: [flat([0.15, 0.35, 0.95], 0.45)],
        }),
      ]),
      new CSGPrimitive([
        Transform.translate(0.7, 0.4, 0),
        new Shape(sphere({ radius: 0.6, widthSegments: 40, heightSegments: 20 }), {
          name: 'united ball',
          attributes: [flat([0.95, 0.3, 0.1], 0.5)],
        }),
      ]),
      { name: 'block and ball' },
    ),
  ]);
}

describe('a transparent union of overlapping products in a planar mirror, against the virtual scene', () => {
  test('stencil mirror: the reflection peels the union on its boundary, as the camera peels its reflection', () => {
    const mirror = new PlanarMirror({ brightness: 1, technique: 'stencil' });
    const scene = new Scene([new Mirrored({ mirror }), overlappingUnion(1.4), wallMirror(mirror)], options);
    const region = regionOf(new Scene([wallMirror(new PlanarMirror())]), camera, 'mirror', size);
    const got = render(scene);
    const want = render(new Scene([overlappingUnion(1.4), overlappingUnion(-5.4)], options));
    const withoutGlass = render(new Scene([overlappingUnion(1.4)], options));
    writePng(join(dir, 'overlapping-union-stencil.png'), { width: size, height: size, data: got });
    writePng(join(dir, 'overlapping-union-virtual-scene.png'), { width: size, height: size, data: want });
    const { pixels, off, worst } = differing(got, want, region, CHANNEL);
    const glass = differing(want, withoutGlass, region, 8).off;
    console.log(
      `stencil mirror, transparent union of overlapping products: ${off} of ${pixels} mirror px differ from the virtual scene by more than ${CHANNEL}/255 (worst ${worst}/255, may be ${Math.floor(pixels * UNION_SHARE)}); the reflected solid covers ${glass} px`,
    );
    assert.ok(glass > 400, 'the reflected solid covers too little of the mirror to prove anything');
    assert.ok(off <= pixels * UNION_SHARE, `${off} of ${pixels} mirror px differ from the virtual scene`);
  });
});

describe('transparent CSG in an environment mirror', () => {
  test("a chrome ball shows the carved glass block peeled in each cube face, as the camera peels it from the ball's centre", () => {
    const centre: Vec3 = [0, 1.1, 1.4];
    const ball = (mirror?: EnvironmentMirror) =>
      new Group([
        Transform.translate(...centre),
        ...(mirror ? [mirror] : []),
        new Shape(sphere({ radius: 0.6, widthSegments: 64, heightSegments: 32 }), {
          name: 'chrome',
          attributes: [flat([0, 0, 0])],
        }),
      ]);
    const mirror = new EnvironmentMirror({ brightness: 1, size });
    const scene = new Scene([new Mirrored({ mirror }), ...pieces(false), ball(mirror)], options);
    const view = new PerspectiveCamera({ fovY: 0.3, near: 0.1, far: 50, position: [2.8, 1.2, 4.4], target: centre });
    const got = render(scene, view);
    const surface = tracedShape(new Scene([ball()]), 'chrome', view);
    const want = environmentReference(pieces(false), centre, surface);
    const withoutGlass = environmentReference([pieces(false)[1]!], centre, surface);
    writePng(join(dir, 'environment.png'), { width: size, height: size, data: got });
    writePng(join(dir, 'environment-reference.png'), { width: size, height: size, data: want.image });
    const { pixels, off, worst } = differing(got, want.image, want.region, CHANNEL);
    const glass = differing(want.image, withoutGlass.image, want.region, 8).off;
    console.log(
      `environment mirror, transparent CSG: ${off} of ${pixels} ball px differ from the lookup into six views by more than ${CHANNEL}/255 (worst ${worst}/255, may be ${Math.floor(pixels * ENVIRONMENT_SHARE)}); the reflected solid covers ${glass} px`,
    );
    assert.ok(glass > 400, 'the reflected solid covers too little of the ball to prove anything');
    assert.ok(off <= pixels * ENVIRONMENT_SHARE, `${off} of ${pixels} ball px differ from the lookup`);
  });
});

describe('a CSG solid as an environment mirror', () => {
  test("a chrome ball with a corner cut out reflects, on its visible surface and along the solid's normals, the six views from its centre", () => {
    const centre = cutBallCentre;
    const solid = cutBall;
    const surroundings = cutBallSurroundings;
    const mirror = new EnvironmentMirror({ brightness: 1, size });
    const view = cutBallView;
    const got = render(new Scene([new Mirrored({ mirror }), ...surroundings(), solid(mirror)], options), view);
    const surface = tracedSolid(solid(), view);
    const want = environmentReference(surroundings(), centre, surface);
    writePng(join(dir, 'csg-environment-mirror.png'), { width: size, height: size, data: got });
    writePng(join(dir, 'csg-environment-mirror-reference.png'), { width: size, height: size, data: want.image });
    const { pixels, off, worst } = differing(got, want.image, want.region, CHANNEL);
    const cut = surface.cut.reduce((n, v, p) => n + (v && want.region[p] ? 1 : 0), 0);
    const lit = differing(want.image, new Uint8Array(4 * size * size), want.region, 24).off;
    console.log(
      `CSG solid as an environment mirror: ${off} of ${pixels} px of its visible surface (${cut} on the cut) differ from the lookup into six views by more than ${CHANNEL}/255 (worst ${worst}/255, may be ${Math.floor(pixels * ENVIRONMENT_SHARE)}); ${lit} reflect something brighter than 24/255`,
    );
    assert.ok(cut > 400 && lit > 2000, 'the cut or the reflection covers too little of the solid to prove anything');
    assert.ok(off <= pixels * ENVIRONMENT_SHARE, `${off} of ${pixels} px differ from the lookup`);
  });
});

describe('CSG solids as mirrors that are refused', () => {
  const cutBall = (outer: SceneNode[], inner: SceneNode[]) =>
    new Scene([
      new Group([
        ...outer,
        new CSGSubtraction(
          new CSGPrimitive([...inner, new Shape(sphere({ radius: 0.7 }), { name: 'ball' })]),
          new CSGPrimitive([Transform.translate(0.4, 0.4, 0.4), new Shape(box({ size: 0.8 }), { name: 'cut' })]),
          { name: 'cut ball' },
        ),
      ]),
    ]);
  const refusal = (scene: Scene) => {
    const renderer = new Renderer(device);
    try {
      renderer.render(scene, camera);
    } catch (error) {
      return (error as Error).message;
    } finally {
      renderer.dispose();
    }
    return 'rendered';
  };
  test('an EnvironmentMirror on only some shapes of a solid is refused naming the solid and both shapes', () => {
    const message = refusal(cutBall([], [new EnvironmentMirror({ name: 'chrome' })]));
    console.log(message);
    assert.match(message, /Shape "ball".*CSGSubtraction "cut ball".*EnvironmentMirror "chrome".*Shape "cut"/);
  });
  test('a PlanarMirror on a solid is refused naming the shape, the solid and the mirror', () => {
    const message = refusal(cutBall([new PlanarMirror({ name: 'wall' })], []));
    console.log(message);
    assert.match(message, /CSG solid CSGSubtraction "cut ball" and under PlanarMirror "wall"/);
  });
});

/**
 * The visible surface of the ball minus the box of `solid` in `view`, ray-traced as CSG:
 * pixels whose 3×3 neighbourhood enters the solid through the same primitive (its outline
 * and the cut's edge left out), the normal there, and which of them are on the cut.
 */
function tracedSolid(solid: SceneNode, view: PerspectiveCamera): Reflector & { cut: Uint8Array } {
  const tracer = new ReferenceRayTracer(new Scene([solid]));
  const index = (name: string) => tracer.triangles.instances.findIndex((i) => i.shape.name === name);
  const cutId = index('cut');
  const tree: CsgExpression = {
    operation: 'subtraction',
    operands: [{ instance: index('chrome ball') }, { instance: cutId }],
  };
  const rays = new CameraRays(view, size, size);
  const ids = new Int32Array(size * size).fill(-1);
  const normals: (Vec3 | null)[] = [];
  const directions: Vec3[] = [];
  for (let p = 0; p < size * size; p++) {
    const ray = rays.pixel(p % size, Math.floor(p / size));
    directions.push(ray.direction);
    const entry = csgRayEntry(tracer, tree, ray.origin, ray.direction);
    normals.push(entry ? tracer.surface(entry, ray.origin, ray.direction).normal : null);
    if (entry) ids[p] = entry.instance;
  }
  tracer.dispose();
  const region = new Uint8Array(size * size);
  const cut = new Uint8Array(size * size);
  for (let j = 1; j < size - 1; j++)
    for (let i = 1; i < size - 1; i++) {
      const id = ids[j * size + i]!;
      let same = id >= 0;
      for (let dj = -1; dj <= 1 && same; dj++)
        for (let di = -1; di <= 1 && same; di++) same = ids[(j + dj) * size + i + di] === id;
      region[j * size + i] = same ? 1 : 0;
      cut[j * size + i] = same && id === cutId ? 1 : 0;
    }
  return { region, normals, directions, cut };
}

/** Of an environment mirror's pixels, the share that may be off: the cube's texels are filtered, the reference's bilinear. */
const ENVIRONMENT_SHARE = 0.03;

/** What a reflector shows in a view: its pixels (1/0) and, at each, the unit normal facing the eye and the view ray. */
interface Reflector {
  readonly region: Uint8Array;
  readonly normals: readonly (Vec3 | null)[];
  readonly directions: readonly Vec3[];
}

/** The pixels of the shape `name` alone in `view` (a 1-pixel band at its outline left out), ray-traced. */
function tracedShape(scene: Scene, name: string, view: PerspectiveCamera): Reflector {
  const region = regionOf(scene, view, name, size);
  const tracer = new ReferenceRayTracer(scene);
  const traced = tracer.render(view, size, size);
  tracer.dispose();
  return {
    region,
    normals: traced.hits.map((h) => (h ? h.normal : null)),
    directions: traced.hits.map((_, p) => traced.rays.pixel(p % size, Math.floor(p / size)).direction),
  };
}

/**
 * What a reflector around `centre` shows in `view`: per reflector pixel the six 90°
 * views from `centre` of `surroundings`, looked up along the view ray reflected about
 * the reflector's normal.
 */
function environmentReference(
  surroundings: readonly SceneNode[],
  centre: Vec3,
  reflector: Reflector,
): { image: Uint8Array; region: Uint8Array } {
  const faces = faceAxes.map(({ forward, up }) =>
    linear(
      render(
        new Scene([...surroundings], options),
        new PerspectiveCamera({
          fovY: Math.PI / 2,
          near: 0.05,
          far: 50,
          position: centre,
          target: [centre[0] + forward[0], centre[1] + forward[1], centre[2] + forward[2]],
          up,
        }),
      ),
    ),
  );
  const { region, normals, directions } = reflector;
  const image = new Uint8Array(4 * size * size);
  for (let p = 0; p < size * size; p++) {
    const n = normals[p];
    if (!region[p] || !n) continue;
    const d = directions[p]!;
    const k = 2 * (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    const c = lookup(faces, [d[0] - k * n[0], d[1] - k * n[1], d[2] - k * n[2]], size);
    image.set([encode(c[0]!), encode(c[1]!), encode(c[2]!), 255], 4 * p);
  }
  return { image, region };
}

const decode = (v: number) => {
  const c = v / 255;
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
};
const linear = (pixels: Uint8Array) => Float64Array.from(pixels, (v, k) => (k % 4 === 3 ? v / 255 : decode(v)));
const encode = (v: number) =>
  Math.round(255 * Math.min(1, Math.max(0, v <= 0.0031308 ? v * 12.92 : 1.055 * v ** (1 / 2.4) - 0.055)));
