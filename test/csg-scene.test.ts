/**
 * CSG in the scene graph (§7.4): the normal form (§7.1) against the tree it came from,
 * point by point on random trees; rendered CSG trees against the ray tracer's own
 * evaluation of the *tree* (interval classification along each ray, independent of the
 * normal form and of the GPU's parity counting); the attribute form against the node
 * form; bounding-box pruning; and refusals.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { OrthographicCamera, PerspectiveCamera } from '../src/scene/camera.js';
import { csgNormalForm } from '../src/scene/csg-normal-form.js';
import {
  CSGComplement,
  CSGIntersection,
  CSGPartialProduct,
  CSGPrimitive,
  CSGSubtraction,
  CSGUnion,
  type CSGOperand,
} from '../src/scene/csg.js';
import { SceneError } from '../src/scene/errors.js';
import { box, cylinder, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import type { SceneNode } from '../src/scene/node.js';
import { DirectionalLight, PointLight } from '../src/scene/light.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Alternative } from '../src/scene/alternative.js';
import { Material } from '../src/scene/material.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Bumpmap } from '../src/scene/surface-shading.js';
import { Texture } from '../src/scene/texture.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { decodePaletteIds, paletteColor } from './helpers/id-palette.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { csgRayEntry, csgVisibility, type CsgExpression } from './reference/csg-visibility.js';
import { CameraRays } from './reference/camera-rays.js';
import { compareLabels, formatLabelMismatch } from './reference/metrics.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

/** A small deterministic generator (mulberry32), so every run tests the same trees. */
function random(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

type Vec3 = [number, number, number];
interface Solid {
  leaf: CSGPrimitive;
  inside: (p: Vec3) => boolean;
}

/** A sphere or box leaf at a random place, with its exact inside test. */
function randomSolid(next: () => number, id: number): Solid {
  const c: Vec3 = [next() * 2 - 1, next() * 2 - 1, next() * 2 - 1];
  const material = new Material({
    diffuse: [0, 0, 0],
    specular: [0, 0, 0],
    emissive: paletteColor(id).map((v) => v / 255) as Vec3,
  });
  if (next() < 0.5) {
    const r = 0.35 + next() * 0.5;
    const leaf = new CSGPrimitive(
      [
        Transform.translate(...c),
        new Shape(sphere({ radius: r, widthSegments: 48, heightSegments: 24 }), {
          name: `sphere ${id}`,
          attributes: [material],
        }),
      ],
      { name: `leaf ${id}` },
    );
    return { leaf, inside: (p) => Math.hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) < r };
  }
  const s: Vec3 = [0.5 + next(), 0.5 + next(), 0.5 + next()];
  const leaf = new CSGPrimitive(
    [
      Transform.translate(...c),
      new Shape(box({ width: s[0], height: s[1], depth: s[2] }), { name: `box ${id}`, attributes: [material] }),
    ],
    { name: `leaf ${id}` },
  );
  return {
    leaf,
    inside: (p) =>
      Math.abs(p[0] - c[0]) < s[0] / 2 && Math.abs(p[1] - c[1]) < s[1] / 2 && Math.abs(p[2] - c[2]) < s[2] / 2,
  };
}

function randomTree(next: () => number, leaves: Solid[]): CSGOperand {
  if (leaves.length === 1) return leaves[0]!.leaf;
  const split = 1 + Math.floor(next() * (leaves.length - 1));
  const left = randomTree(next, leaves.slice(0, split)),
    right = randomTree(next, leaves.slice(split));
  const r = next();
  return r < 0.34
    ? new CSGUnion(left, right)
    : r < 0.67
      ? new CSGIntersection(left, right)
      : new CSGSubtraction(left, right);
}

function treeInside(node: CSGOperand, inside: Map<CSGPrimitive, (p: Vec3) => boolean>, p: Vec3): boolean {
  if (node instanceof CSGPrimitive) return inside.get(node)!(p);
  const op = node as CSGUnion | CSGIntersection | CSGSubtraction;
  const a = treeInside(op.left, inside, p),
    b = treeInside(op.right, inside, p);
  return op.operator === 'union' ? a || b : op.operator === 'intersection' ? a && b : a && !b;
}

describe('normal form (§7.1)', () => {
  test('on 300 random trees of 2–7 primitives, the union of products contains exactly the points the tree does', () => {
    const next = random(7);
    let points = 0,
      products = 0,
      worstProducts = 0;
    for (let t = 0; t < 300; t++) {
      const solids = Array.from({ length: 2 + Math.floor(next() * 6) }, (_, i) => randomSolid(next, i));
      const tree = randomTree(next, solids);
      const inside = new Map(solids.map((s) => [s.leaf, s.inside]));
      const form = csgNormalForm(tree);
      products += form.length;
      worstProducts = Math.max(worstProducts, form.length);
      for (const product of form)
        assert.ok(
          product.some((l) => !l.complemented),
          'a product without an uncomplemented primitive is unbounded',
        );
      for (let k = 0; k < 400; k++) {
        const p: Vec3 = [next() * 4 - 2, next() * 4 - 2, next() * 4 - 2];
        const byForm = form.some((product) => product.every((l) => inside.get(l.primitive)!(p) !== l.complemented));
        assert.equal(byForm, treeInside(tree, inside, p), `tree ${t}, point ${p.join(', ')}`);
        points++;
      }
    }
    console.log(
      `normal form: ${points} points in 300 random trees classified alike; ${products} products in all, at most ${worstProducts} for one tree`,
    );
  });

  test('a CSG operation keeps exactly two operands', () => {
    const a = new CSGPrimitive([]),
      b = new CSGPrimitive([]);
    const u = new CSGUnion(a, b, { name: 'u' });
    assert.throws(
      () => u.add(new CSGPrimitive([])),
      (e: unknown) => e instanceof SceneError && /CSGUnion "u" has exactly two operands/.test(e.message),
    );
    assert.throws(
      () => new CSGSubtraction(a, new Group([]) as never),
      /right: expected a CSGPrimitive or another CSG operation/,
    );
    const c = new CSGPrimitive([]);
    u.right = c;
    assert.deepEqual(u.children, [a, c]);
  });
});

describe('rendered CSG trees against the ray-traced tree', () => {
  const size = 160;
  const device = createHeadlessDevice(size, size);
  after(() => device.dispose());
  const camera = new PerspectiveCamera({ fovY: 0.7, near: 1, far: 30, position: [3.2, 2.6, 5.5], target: [0, 0, 0] });

  function expression(node: CSGOperand, ids: Map<CSGPrimitive, number>): CsgExpression {
    if (node instanceof CSGPrimitive) return { instance: ids.get(node)! };
    const op = node as CSGUnion;
    return { operation: op.operator, operands: [expression(op.left, ids), expression(op.right, ids)] };
  }

  const decode = (pixels: Uint8Array, count: number): Int32Array => decodePaletteIds(pixels, count, 40);

  // Random trees, kept when their solid covers at least 1 500 px (a tree of random
  // intersections is often empty, which proves nothing); the same seeds every run.
  const cases: {
    seed: number;
    solids: Solid[];
    tree: CSGOperand;
    scene: Scene;
    reference: Int32Array;
    covered: number;
  }[] = [];
  for (let seed = 1; cases.length < 6 && seed < 200; seed++) {
    const next = random(100 + seed);
    const solids = Array.from({ length: 3 + (seed % 3) }, (_, i) => randomSolid(next, i));
    const tree = randomTree(next, solids);
    const scene = new Scene([tree], { background: [0, 0, 0, 1] });
    const tracer = new ReferenceRayTracer(scene);
    const ids = new Map<CSGPrimitive, number>();
    for (const instance of tracer.triangles.instances)
      ids.set(solids.find((s) => s.leaf.children.includes(instance.shape))!.leaf, instance.id);
    const reference = csgVisibility(tracer, camera, size, size, expression(tree, ids), { nearCaps: true }).ids;
    tracer.dispose();
    const covered = reference.filter((id) => id >= 0).length;
    if (covered >= 1500) cases.push({ seed, solids, tree, scene, reference, covered });
  }

  for (const c of cases) {
    test(`random tree ${c.seed}: id mismatch ≤ 0.5 % of the solid's pixels outside a 1-px band`, () => {
      const renderer = new Renderer(device);
      renderer.render(c.scene, camera);
      const pixels = device.readPixels();
      const explain = renderer.explain();
      renderer.dispose();
      writePng(join(outputDir, 'csg-scene', `tree-${c.seed}.png`), { width: size, height: size, data: pixels });
      const actual = decode(pixels, c.solids.length);
      const m = compareLabels(actual, c.reference, size, size, 1);
      const products = csgNormalForm(c.tree).length;
      console.log(
        `tree ${c.seed} (${c.solids.length} primitives, ${products} products): ${formatLabelMismatch('ids', m)}; the solid covers ${c.covered} px; ${explain.split('\n').find((l) => l.startsWith('note: CSG'))}`,
      );
      assert.match(explain, /csg \[full-shading\] by CSGTechnique/);
      // Every drawn product is shaded during its transfer: this image is that path's.
      const note = /as (\d+) partial products? .*; (\d+) opaque products? shaded during the visibility transfer/.exec(
        explain,
      );
      assert.ok(note, 'the CSG note says how many products were shaded during the transfer');
      assert.equal(Number(note[2]), Number(note[1]));
      assert.ok(m.outside.mismatched <= c.covered * 0.005, `${m.outside.mismatched} px differ`);
    });
  }

  test('six random trees were found that cover enough of the image', () => {
    assert.equal(cases.length, 6);
  });

  test('two solids in one frame (Abb. 14, CSG × CSG) against the ray-traced union of both trees', () => {
    const mat = (id: number) =>
      new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: paletteColor(id).map((v) => v / 255) as Vec3 });
    const leaf = (id: number, place: Vec3, shape: Shape) =>
      new CSGPrimitive(
        [Transform.translate(...place), new Shape(shape.geometry, { name: shape.name, attributes: [mat(id)] })],
        { name: `leaf ${id}` },
      );
    // Interpenetrating: where one solid's surface lies inside the other, the other's is seen.
    const first = new CSGSubtraction(
      leaf(0, [-0.6, 0, 0], new Shape(box({ size: 1.4 }), { name: 'box' })),
      leaf(
        1,
        [-0.2, 0.4, 0.5],
        new Shape(sphere({ radius: 0.6, widthSegments: 48, heightSegments: 24 }), { name: 'bite' }),
      ),
      { name: 'bitten box' },
    );
    const second = new CSGSubtraction(
      leaf(
        2,
        [0.6, 0.1, -0.2],
        new Shape(sphere({ radius: 0.9, widthSegments: 48, heightSegments: 24 }), { name: 'ball' }),
      ),
      leaf(3, [1.1, 0.4, 0.3], new Shape(box({ size: 0.9 }), { name: 'notch' })),
      { name: 'notched ball' },
    );
    const scene = new Scene([first, second], { background: [0, 0, 0, 1] });
    const tracer = new ReferenceRayTracer(scene);
    const ids = new Map<CSGPrimitive, number>();
    for (const instance of tracer.triangles.instances) {
      for (const solid of [first, second])
        for (const l of solid.children as CSGPrimitive[])
          if (l.children.includes(instance.shape)) ids.set(l, instance.id);
    }
    const reference = csgVisibility(
      tracer,
      camera,
      size,
      size,
      { operation: 'union', operands: [expression(first, ids), expression(second, ids)] },
      { nearCaps: true },
    ).ids;
    tracer.dispose();
    const renderer = new Renderer(device);
    renderer.render(scene, camera);
    const pixels = device.readPixels();
    const explain = renderer.explain();
    renderer.dispose();
    writePng(join(outputDir, 'csg-scene', 'two-solids.png'), { width: size, height: size, data: pixels });
    const m = compareLabels(decode(pixels, 4), reference, size, size, 1);
    const covered = reference.filter((id) => id >= 0).length;
    const seen = new Set(reference.filter((id) => id >= 0));
    console.log(
      `two solids in one frame: ${formatLabelMismatch('ids', m)}; they cover ${covered} px, ${seen.size} primitives seen; ${explain.split('\n').find((l) => l.startsWith('note: CSG'))}`,
    );
    assert.equal(seen.size, 4, 'every primitive shows somewhere, so a lost solid or subtraction fails');
    assert.match(explain, /2 solids as 2 partial products/);
    assert.ok(m.outside.mismatched <= covered * 0.005, `${m.outside.mismatched} px differ`);
  });

  test('the attribute form draws what the equivalent tree draws; pruning drops a product whose boxes cannot meet', () => {
    const mat = (id: number) =>
      new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: paletteColor(id).map((v) => v / 255) as Vec3 });
    const block = () => new Shape(box({ size: 1.6 }), { name: 'block', attributes: [mat(1)] });
    const ball = () =>
      new Shape(sphere({ radius: 1, widthSegments: 48, heightSegments: 24 }), { name: 'ball', attributes: [mat(2)] });
    const attributeForm = new Scene(
      [new CSGPartialProduct(), block(), new Group([Transform.translate(0.5, 0.5, 0.5), new CSGComplement(), ball()])],
      { background: [0, 0, 0, 1] },
    );
    const far = new CSGPrimitive([Transform.translate(8, 0, 0), new Shape(box(), { attributes: [mat(3)] })]);
    const treeForm = new Scene(
      [
        new CSGUnion(
          new CSGSubtraction(
            new CSGPrimitive([block()]),
            new CSGPrimitive([Transform.translate(0.5, 0.5, 0.5), ball()]),
          ),
          // Intersected with a box far away: this product is empty, and its bounding boxes say so.
          new CSGIntersection(new CSGPrimitive([ball()]), far),
        ),
      ],
      { background: [0, 0, 0, 1] },
    );
    const renderer = new Renderer(device);
    renderer.render(attributeForm, camera);
    const a = device.readPixels();
    renderer.render(treeForm, camera);
    const b = device.readPixels();
    const explain = renderer.explain();
    renderer.dispose();
    let differ = 0,
      carved = 0;
    for (let p = 0; p < size * size; p++) {
      if (a[4 * p] !== b[4 * p] || a[4 * p + 1] !== b[4 * p + 1] || a[4 * p + 2] !== b[4 * p + 2]) differ++;
      const c = paletteColor(2);
      if (Math.abs(a[4 * p]! - c[0]) + Math.abs(a[4 * p + 1]! - c[1]) + Math.abs(a[4 * p + 2]! - c[2]) < 10) carved++;
    }
    console.log(
      `attribute vs node form: ${differ} px differ; the carved ball surface shows at ${carved} px; ${explain.split('\n').find((l) => l.startsWith('note: CSG'))}`,
    );
    assert.equal(differ, 0);
    assert.ok(carved > 200, 'the subtraction carved nothing visible');
    assert.match(explain, /1 solid as 1 partial product \(1 dropped/);
  });

  test('CSG with effects not built for it is refused by name, and the renderer stays usable', () => {
    const light = new DirectionalLight({ direction: [0, -1, 0] });
    const solid = new CSGPrimitive(
      [
        new Mirrored({ mirror: new PlanarMirror() }),
        new Alternative({ id: 'design' }),
        new Shape(box(), { name: 'brick' }),
      ],
      { name: 'brick solid' },
    );
    const renderer = new Renderer(device);
    assert.throws(
      () => renderer.render(new Scene([light, solid]), camera),
      (e: unknown) =>
        e instanceof PassPlanningError &&
        /Shape "brick" is part of the CSG solid CSGPrimitive "brick solid", under Alternative/.test(e.message),
    );
    renderer.render(
      new Scene([light, new CSGPrimitive([new Shape(box(), { attributes: [new Material({ emissive: [1, 1, 1] })] })])]),
      camera,
    );
    const pixels = device.readPixels();
    assert.ok(
      pixels.some((v, i) => i % 4 === 0 && v > 200),
      'the next frame drew nothing',
    );
    renderer.dispose();
  });
});

test('scene file: CSG trees and the attribute form save and load to the same scene', () => {
  const json = {
    children: [
      {
        type: 'csg-subtraction',
        name: 'drilled',
        left: { type: 'csg-primitive', children: [{ type: 'shape', geometry: { type: 'box', size: 2 } }] },
        right: {
          type: 'csg-union',
          left: { type: 'csg-primitive', convexity: 2, children: [{ type: 'shape', geometry: { type: 'torus' } }] },
          right: {
            type: 'csg-primitive',
            children: [
              { type: 'transform', translate: [0, 1, 0] },
              { type: 'shape', geometry: { type: 'sphere' } },
            ],
          },
        },
      },
      {
        type: 'group',
        children: [
          { type: 'csg-partial-product' },
          { type: 'shape', geometry: { type: 'box' } },
          { type: 'csg-complement', convexity: 1 },
          { type: 'shape', geometry: { type: 'sphere' } },
        ],
      },
    ],
  };
  const first = loadScene(json);
  const saved = saveScene(first.scene);
  assert.deepEqual(saveScene(loadScene(JSON.parse(JSON.stringify(saved))).scene), saved);
  const tree = first.scene.children[0] as CSGSubtraction;
  assert.ok(
    tree instanceof CSGSubtraction &&
      tree.right instanceof CSGUnion &&
      (tree.right.left as CSGPrimitive).convexity === 2,
  );
  assert.equal(csgNormalForm(tree).length, 1, 'a − (b ∪ c) is one product: a ∩ ¬b ∩ ¬c');
  assert.throws(
    () => loadScene({ children: [{ type: 'csg-union', left: { type: 'csg-primitive' } }] }),
    /scene\.children\[0\]\.right: missing/,
  );
});

describe('CSG casts and receives shadows (§7.4.3)', () => {
  // A box drilled along the sun's direction (seed Abb. 46: the hole shows in the
  // shadow). The reference classifies each floor point by marching the exact solid —
  // inside the box and outside the drill's cylinder — along the ray to the sun.
  const n = 128;
  const device = createHeadlessDevice(n, n);
  after(() => device.dispose());
  const sun: Vec3 = [0.8, -1, 0];
  const toSun = ((l) => [-sun[0] / l, -sun[1] / l, -sun[2] / l] as Vec3)(Math.hypot(...sun));
  const centre: Vec3 = [0, 2.1, 0];
  const half = 0.6,
    radius = 0.3;
  const drillAngle = Math.atan2(0.8, 1);
  const solidAt = (p: Vec3) => {
    const q: Vec3 = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
    if (Math.abs(q[0]) >= half || Math.abs(q[1]) >= half || Math.abs(q[2]) >= half) return false;
    // Distance from the drill's axis, which runs along the sun's direction through the centre.
    const along = q[0] * toSun[0] + q[1] * toSun[1] + q[2] * toSun[2];
    return Math.hypot(q[0] - along * toSun[0], q[1] - along * toSun[1], q[2] - along * toSun[2]) >= radius;
  };
  const occluded = (p: Vec3) => {
    for (let t = 0.5; t < 4; t += 0.004)
      if (solidAt([p[0] + t * toSun[0], p[1] + t * toSun[1], p[2] + t * toSun[2]])) return true;
    return false;
  };
  // The floor seen straight from above: pixel (i, j) sees (x, 0, z).
  const extent = 3;
  const worldOf = (k: number) => -extent + (k + 0.5) * ((2 * extent) / n);

  for (const merge of [true, false]) {
    test(`shadow map ${merge ? 'merged into the CSG and main passes' : 'in a light pass'}: the floor's shadow matches the solid's, drill hole included`, () => {
      const light = new DirectionalLight({ direction: sun, shadow: { technique: 'auto', mapSize: 2048 } });
      const white = () => new Material({ diffuse: [1, 1, 1], specular: [0, 0, 0] });
      const drilled = new CSGSubtraction(
        new CSGPrimitive([new Shape(box({ size: 2 * half }), { name: 'block', attributes: [white()] })]),
        new CSGPrimitive([
          Transform.rotate(drillAngle, [0, 0, 1]),
          new Shape(cylinder({ radius, height: 3, radialSegments: 96 }), { name: 'drill', attributes: [white()] }),
        ]),
        { name: 'drilled block' },
      );
      const scene = new Scene(
        [
          light,
          new Group([
            new Shadowed({ light }),
            Transform.rotate(-Math.PI / 2, [1, 0, 0]),
            new Shape(plane({ width: 2 * extent, height: 2 * extent }), { name: 'floor', attributes: [white()] }),
          ]),
          new Group([Transform.translate(...centre), new ShadowCasting({ light }), new Shadowed({ light }), drilled]),
        ],
        { background: [0, 0, 0, 1] },
      );
      const top = new OrthographicCamera({
        left: -extent,
        right: extent,
        bottom: -extent,
        top: extent,
        near: 1,
        far: 20,
        position: [0, 10, 0],
        target: [0, 0, 0],
        up: [0, 0, -1],
      });
      const renderer = new Renderer(device, { mergeShadowLookups: merge });
      renderer.render(scene, top);
      const pixels = device.readPixels();
      const explain = renderer.explain();
      renderer.dispose();
      writePng(join(outputDir, 'csg-scene', `shadow-${merge ? 'merged' : 'separate'}.png`), {
        width: n,
        height: n,
        data: pixels,
      });
      // GL rows run bottom to top; with up = -z the bottom row sees z = +extent.
      const expected = new Int8Array(n * n),
        actual = new Int8Array(n * n);
      for (let j = 0; j < n; j++)
        for (let i = 0; i < n; i++) {
          const x = worldOf(i),
            z = -worldOf(j);
          const p = j * n + i;
          // Where the camera sees the solid itself, the floor is hidden: -1 for both.
          let seesSolid = false;
          for (let y = centre[1] - half; y < centre[1] + half && !seesSolid; y += 0.004) seesSolid = solidAt([x, y, z]);
          expected[p] = seesSolid ? -1 : occluded([x, 0, z]) ? 1 : 0;
          actual[p] = seesSolid ? -1 : pixels[4 * p]! < 60 ? 1 : 0;
        }
      const m = compareLabels(Int32Array.from(actual), Int32Array.from(expected), n, n, 2);
      const shadowed = expected.filter((v) => v === 1).length;
      let hole = 0;
      for (let j = 0; j < n; j++)
        for (let i = 0; i < n; i++)
          if (expected[j * n + i] === 0 && worldOf(i) > 1.6 && worldOf(i) < 2.6 && Math.abs(worldOf(j)) < 0.2) hole++;
      console.log(
        `CSG shadow (${merge ? 'merged' : 'light pass'}): ${formatLabelMismatch('shadow mask', m)}; ${shadowed} shadowed floor px, ${hole} lit px of the drill hole inside the shadow`,
      );
      assert.match(explain, /shadow-map:DirectionalLight/);
      assert.ok(shadowed > 600 && hole > 10, 'the scene proves little: too little shadow or no hole in it');
      assert.ok(
        m.outside.mismatched <= shadowed * 0.01,
        `${m.outside.mismatched} floor px classified differently outside the 2-px band`,
      );
    });
  }

  test('a point light casts the drilled block into its cube map: the floor shadow matches the solid', () => {
    const lamp: Vec3 = [0.9, 4.6, 0.4];
    const light = new PointLight({ position: lamp, intensity: 30, shadow: { technique: 'shadow-map', mapSize: 1024 } });
    const white = () => new Material({ diffuse: [1, 1, 1], specular: [0, 0, 0] });
    const drilled = new CSGSubtraction(
      new CSGPrimitive([new Shape(box({ size: 2 * half }), { attributes: [white()] })]),
      new CSGPrimitive([
        Transform.rotate(drillAngle, [0, 0, 1]),
        new Shape(cylinder({ radius, height: 3, radialSegments: 96 }), { attributes: [white()] }),
      ]),
    );
    const scene = new Scene(
      [
        light,
        new Group([
          new Shadowed({ light }),
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 2 * extent, height: 2 * extent }), { attributes: [white()] }),
        ]),
        new Group([Transform.translate(...centre), new ShadowCasting({ light }), drilled]),
      ],
      { background: [0, 0, 0, 1] },
    );
    const top = new OrthographicCamera({
      left: -extent,
      right: extent,
      bottom: -extent,
      top: extent,
      near: 1,
      far: 20,
      position: [0, 10, 0],
      target: [0, 0, 0],
      up: [0, 0, -1],
    });
    const renderer = new Renderer(device);
    renderer.render(scene, top);
    const pixels = device.readPixels();
    const explain = renderer.explain();
    renderer.dispose();
    writePng(join(outputDir, 'csg-scene', 'shadow-point.png'), { width: n, height: n, data: pixels });
    const expected = new Int8Array(n * n),
      actual = new Int8Array(n * n);
    for (let j = 0; j < n; j++)
      for (let i = 0; i < n; i++) {
        const x = worldOf(i),
          z = -worldOf(j),
          p = j * n + i;
        let seesSolid = false;
        for (let y = centre[1] - half; y < centre[1] + half && !seesSolid; y += 0.004) seesSolid = solidAt([x, y, z]);
        // March from the floor point towards the lamp, up to it.
        const d: Vec3 = [lamp[0] - x, lamp[1], lamp[2] - z];
        const l = Math.hypot(...d);
        let hit = false;
        for (let t = 0.01; t < l && !hit; t += 0.004)
          hit = solidAt([x + (t / l) * d[0], (t / l) * d[1], z + (t / l) * d[2]]);
        expected[p] = seesSolid ? -1 : hit ? 1 : 0;
        // Lit floor falls off with distance but stays far above the unlit black.
        actual[p] = seesSolid ? -1 : pixels[4 * p]! < 25 ? 1 : 0;
      }
    const m = compareLabels(Int32Array.from(actual), Int32Array.from(expected), n, n, 2);
    const shadowed = expected.filter((v) => v === 1).length;
    console.log(`CSG point-light shadow: ${formatLabelMismatch('shadow mask', m)}; ${shadowed} shadowed floor px`);
    assert.match(explain, /shadow-map:PointLight[^\n]*:\+y/);
    assert.ok(shadowed > 400, 'too little shadow to prove anything');
    assert.ok(
      m.outside.mismatched <= shadowed * 0.01,
      `${m.outside.mismatched} floor px classified differently outside the 2-px band`,
    );
  });

  test('soft shadows of CSG casters (§3.4.3): the caster distances come from the solid, the drill hole lets light through', () => {
    const white = () => new Material({ diffuse: [1, 1, 1], specular: [0, 0, 0] });
    const top = new OrthographicCamera({
      left: -extent,
      right: extent,
      bottom: -extent,
      top: extent,
      near: 1,
      far: 20,
      position: [0, 10, 0],
      target: [0, 0, 0],
      up: [0, 0, -1],
    });
    const shoot = (caster: SceneNode) => {
      const light = new DirectionalLight({
        direction: sun,
        shadow: { technique: 'soft-shadow-map', mapSize: 1024, lightSize: 0.15 },
      });
      const scene = new Scene(
        [
          light,
          new Group([
            new Shadowed({ light }),
            Transform.rotate(-Math.PI / 2, [1, 0, 0]),
            new Shape(plane({ width: 2 * extent, height: 2 * extent }), { attributes: [white()] }),
          ]),
          new Group([Transform.translate(...centre), new ShadowCasting({ light }), caster]),
        ],
        { background: [0, 0, 0, 1] },
      );
      const renderer = new Renderer(device);
      try {
        renderer.render(scene, top);
        return { pixels: device.readPixels(), explain: renderer.explain() };
      } finally {
        renderer.dispose();
      }
    };
    // A box with a ball hollowed out inside it looks like the box from outside, and its
    // bounds are the box's (the light's frustum is fitted to them): its soft shadow must be the plain box's.
    const plain = shoot(new Shape(box({ size: 2 * half }), { attributes: [white()] }));
    const trimmed = shoot(
      new CSGSubtraction(
        new CSGPrimitive([new Shape(box({ size: 2 * half }), { attributes: [white()] })]),
        new CSGPrimitive([new Shape(sphere({ radius: 0.3 }), { attributes: [white()] })]),
      ),
    );
    let worst = 0,
      sum = 0,
      penumbra = 0;
    for (let p = 0; p < n * n; p++) {
      const d = Math.abs(plain.pixels[4 * p]! - trimmed.pixels[4 * p]!);
      worst = Math.max(worst, d);
      sum += d;
      if (plain.pixels[4 * p]! > 20 && plain.pixels[4 * p]! < 200) penumbra++;
    }
    const drilled = shoot(
      new CSGSubtraction(
        new CSGPrimitive([new Shape(box({ size: 2 * half }), { attributes: [white()] })]),
        new CSGPrimitive([
          Transform.rotate(drillAngle, [0, 0, 1]),
          new Shape(cylinder({ radius, height: 3, radialSegments: 96 }), { attributes: [white()] }),
        ]),
      ),
    );
    writePng(join(outputDir, 'csg-scene', 'soft-shadow-drilled.png'), { width: n, height: n, data: drilled.pixels });
    writePng(join(outputDir, 'csg-scene', 'soft-shadow-plain.png'), { width: n, height: n, data: plain.pixels });
    writePng(join(outputDir, 'csg-scene', 'soft-shadow-trimmed.png'), { width: n, height: n, data: trimmed.pixels });
    // The drill hole's light on the floor: brighter than the shadow's core beside it.
    const at = (x: number, z: number) =>
      drilled.pixels[
        4 *
          (Math.round(((-z + extent) * n) / (2 * extent) - 0.5) * n +
            Math.round(((x + extent) * n) / (2 * extent) - 0.5))
      ]!;
    const holeCentre: [number, number] = [centre[1] * (-sun[0] / sun[1]), 0];
    const holeLight = at(...holeCentre),
      core = at(holeCentre[0] + 0.45, 0.4);
    console.log(
      `CSG soft shadow: hollowed box vs the plain box: max ${worst}/255, mean ${(sum / (n * n)).toFixed(3)} over ${n * n} px (${penumbra} penumbra px); drilled block: floor under the hole ${holeLight}, shadow core ${core}`,
    );
    assert.match(trimmed.explain, /SoftShadowMapTechnique/);
    assert.ok(penumbra > 100, 'the light is large enough to make a penumbra');
    assert.ok(worst <= 2, `the solid's soft shadow is the plain box's (max ${worst}/255)`);
    assert.ok(holeLight > core + 60, `light passes the drill hole (${holeLight} vs ${core} in the shadow)`);
  });

  test('CSG casters refuse shadow volumes by name (§3.8.2); auto takes a shadow map', () => {
    const light = new DirectionalLight({ name: 'sun', direction: sun, shadow: { technique: 'shadow-volume' } });
    const floor = new Group([
      new Shadowed({ light }),
      Transform.translate(0, -1, 0),
      new Shape(box({ width: 6, height: 0.2, depth: 6 })),
    ]);
    const scene = new Scene([
      light,
      floor,
      new Group([
        new ShadowCasting({ light }),
        new CSGPrimitive([new Shape(box(), { name: 'brick' })], { name: 'brick solid' }),
      ]),
    ]);
    const renderer = new Renderer(device);
    const camera = new PerspectiveCamera({ position: [3, 3, 3], target: [0, 0, 0] });
    assert.throws(
      () => renderer.render(scene, camera),
      /DirectionalLight "sun" asks for shadow volumes, but caster Shape "brick" is part of the CSG solid CSGPrimitive "brick solid"/,
    );
    light.shadow = { technique: 'auto' };
    renderer.render(scene, camera);
    assert.match(renderer.explain(), /auto: shadow map because caster Shape "brick" is part of the CSG solid/);
    renderer.dispose();
  });
});

describe('CSG in mirrors (§7.4.3): stencil mirrors need the solid drawn apart', () => {
  // A drilled, carved block Mirrored in a wall mirror, seen past its side. The reference
  // follows each mirror pixel's reflected ray into the CSG tree (interval classification).
  const n = 160;
  const device = createHeadlessDevice(n, n);
  after(() => device.dispose());
  const camera = new PerspectiveCamera({
    fovY: 0.6,
    near: 0.1,
    far: 40,
    position: [2.2, 1.5, 2.6],
    target: [-0.9, 1.2, -2],
  });
  const flat = (id: number) =>
    new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: paletteColor(id).map((v) => v / 255) as Vec3 });
  const background = [0.02, 0.02, 0.02, 1] as const;

  for (const technique of ['stencil', 'texture'] as const) {
    test(`${technique} mirror: the reflected solid's ids match the ray-traced tree within 0.5 % outside a 1-px band`, () => {
      const mirror = new PlanarMirror({ brightness: 1, technique });
      const block = new CSGPrimitive([new Shape(box({ size: 1.2 }), { name: 'block', attributes: [flat(1)] })]);
      const ball = new CSGPrimitive([
        Transform.translate(0.45, 0.45, 0.45),
        new Shape(sphere({ radius: 0.6, widthSegments: 64, heightSegments: 32 }), {
          name: 'ball',
          attributes: [flat(2)],
        }),
      ]);
      const drill = new CSGPrimitive([
        Transform.rotate(Math.PI / 2, [1, 0, 0]),
        new Shape(cylinder({ radius: 0.28, height: 2, radialSegments: 64 }), { name: 'drill', attributes: [flat(3)] }),
      ]);
      const solid = new CSGSubtraction(new CSGSubtraction(block, ball), drill);
      const scene = new Scene(
        [
          new Mirrored({ mirror }),
          new Group([Transform.translate(-1.1, 1.1, -1), Transform.rotate(0.5, [0, 1, 0]), solid]),
          new Group([
            Transform.translate(0, 1.5, -2),
            mirror,
            new Shape(plane({ width: 6, height: 3 }), { name: 'mirror', attributes: [flat(0)] }),
          ]),
        ],
        { background: [...background] },
      );
      const tracer = new ReferenceRayTracer(scene);
      const idOf = (name: string) => tracer.triangles.instances.find((i) => i.shape.name === name)!.id;
      const tree: CsgExpression = {
        operation: 'subtraction',
        operands: [
          { operation: 'subtraction', operands: [{ instance: idOf('block') }, { instance: idOf('ball') }] },
          { instance: idOf('drill') },
        ],
      };
      const paletteOf = new Map([
        [idOf('block'), 1],
        [idOf('ball'), 2],
        [idOf('drill'), 3],
      ]);
      const mirrorId = idOf('mirror');
      const rays = new CameraRays(camera, n, n);
      const reference = new Int32Array(n * n).fill(-2);
      let region = 0;
      for (let j = 0; j < n; j++)
        for (let i = 0; i < n; i++) {
          const ray = rays.pixel(i, j);
          const direct = tracer.traceFirst(ray.origin, ray.direction, { accept: (k) => k === mirrorId });
          const solidHit = csgRayEntry(tracer, tree, ray.origin, ray.direction);
          if (!direct || (solidHit && solidHit.distance < direct.distance)) continue;
          const d = ray.direction,
            nrm = direct.faceNormal;
          const k = 2 * (d[0] * nrm[0] + d[1] * nrm[1] + d[2] * nrm[2]);
          const reflected: Vec3 = [d[0] - k * nrm[0], d[1] - k * nrm[1], d[2] - k * nrm[2]];
          const seen = csgRayEntry(tracer, tree, direct.point as Vec3, reflected);
          reference[j * n + i] = seen ? paletteOf.get(seen.instance)! : -1;
          region++;
        }
      tracer.dispose();
      const renderer = new Renderer(device);
      renderer.render(scene, camera);
      const pixels = device.readPixels();
      const explain = renderer.explain();
      renderer.dispose();
      writePng(join(outputDir, 'csg-scene', `mirror-${technique}.png`), { width: n, height: n, data: pixels });
      const actual = Int32Array.from({ length: n * n }, (_, p) => {
        if (reference[p] === -2) return -2;
        let best = -1,
          bestDistance = Math.hypot(
            pixels[4 * p]! - background[0] * 255,
            pixels[4 * p + 1]! - background[1] * 255,
            pixels[4 * p + 2]! - background[2] * 255,
          );
        for (const id of [1, 2, 3]) {
          const c = paletteColor(id);
          const dist = Math.hypot(pixels[4 * p]! - c[0], pixels[4 * p + 1]! - c[1], pixels[4 * p + 2]! - c[2]);
          if (dist < bestDistance) {
            bestDistance = dist;
            best = id;
          }
        }
        return best;
      });
      const m = compareLabels(actual, reference, n, n, 1);
      const solidInMirror = reference.filter((v) => v > 0).length;
      const carved = reference.filter((v) => v === 2 || v === 3).length;
      console.log(
        `${technique} mirror: ${formatLabelMismatch('mirror ids', m)}; ${region} mirror px, the solid shows at ${solidInMirror} (carved surfaces at ${carved})`,
      );
      assert.match(explain, /CSGTechnique for CSG in reflections/);
      assert.ok(solidInMirror > 1500 && carved > 150, 'the reflection shows too little of the solid');
      assert.ok(m.outside.mismatched <= region * 0.005, `${m.outside.mismatched} mirror px differ`);
    });
  }
});

test('scene file: ids inside CSG trees and shared normal maps survive a round trip', () => {
  const red = new Material({ name: 'red', diffuse: [1, 0, 0] });
  const stone = new Texture(
    { width: 1, height: 1, data: new Uint8Array([128, 128, 255, 255]) },
    { colorSpace: 'linear', name: 'stone' },
  );
  const scene = new Scene([
    new CSGSubtraction(
      new CSGPrimitive([new Bumpmap({ normalMap: stone }), new Shape(box(), { attributes: [red] })]),
      new CSGPrimitive([new Shape(sphere(), { attributes: [red] })]),
    ),
    new Bumpmap({ normalMap: stone }),
    new Shape(box(), { attributes: [red] }),
  ]);
  const saved = saveScene(scene);
  const loaded = loadScene(JSON.parse(JSON.stringify(saved))).scene;
  assert.deepEqual(saveScene(loaded), saved);
  const tree = loaded.children[0] as CSGSubtraction;
  const [bump] = (tree.left as CSGPrimitive).children as [Bumpmap];
  assert.equal(bump.normalMap, (loaded.children[1] as Bumpmap).normalMap, 'the shared normal map stays one texture');
  const inTree = ((tree.right as CSGPrimitive).children[0] as Shape).attributes[0];
  assert.equal(inTree, (loaded.children[2] as Shape).attributes[0], 'the shared material stays one node');
  assert.equal(scene.givenHighlightStyles, undefined, 'saving does not give the scene a style sheet');
});

test("a CSG caster's shadow map is rendered again when only the solid changes, and reused otherwise", () => {
  const device = createHeadlessDevice(64, 64);
  const light = new DirectionalLight({ direction: [0.3, -1, 0.2], shadow: { technique: 'shadow-map', mapSize: 256 } });
  const tree = new CSGSubtraction(
    new CSGPrimitive([new Shape(box({ size: 1.2 }))]),
    new CSGPrimitive([new Shape(sphere({ radius: 0.8 }))]),
  );
  const floor = new Group([
    new Shadowed({ light }),
    Transform.translate(0, -1, 0),
    new Shape(box({ width: 6, height: 0.2, depth: 6 })),
  ]);
  const scene = new Scene([light, floor, new Group([new ShadowCasting({ light }), tree])]);
  const renderer = new Renderer(device);
  const maps = (renderer as unknown as { resources: { shadowMaps: { renders: number } } }).resources.shadowMaps;
  const camera = new PerspectiveCamera({ position: [3, 3, 4], target: [0, 0, 0] });
  renderer.render(scene, camera);
  const first = maps.renders;
  renderer.render(scene, camera);
  const reused = maps.renders - first;
  // The same two leaves, now intersected: the casters' meshes and matrices are unchanged.
  scene.remove(scene.children[2]!);
  scene.add(new Group([new ShadowCasting({ light }), new CSGIntersection(tree.left, tree.right)]));
  renderer.render(scene, camera);
  const changed = maps.renders - first - reused;
  console.log(
    `CSG shadow map: ${first} render(s) first, ${reused} when nothing changed, ${changed} after the subtraction became an intersection`,
  );
  renderer.dispose();
  device.dispose();
  assert.equal(reused, 0);
  assert.equal(changed, 1);
});
