/**
 * Transparent CSG (§7.5): depth layers of CSG solids found by Goldfeather behind the
 * previous layer, peeled together with transparent shapes. Rendered images against
 * the ray tracer's composite of every boundary crossing of the *tree* along each ray
 * (test/reference/csg-visibility.ts `csgCrossings`), unlit so shading cannot differ;
 * layer by layer; the single-product speed-up against the general path; and a union
 * of overlapping products, whose layers are its boundary's.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera, type Camera } from '../src/scene/camera.js';
import { CSGPrimitive, CSGSubtraction, CSGUnion, type CSGOperand } from '../src/scene/csg.js';
import { box, cylinder, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Material } from '../src/scene/material.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import type { TransparencySettings } from '../src/scene/transparency-settings.js';
import { Renderer } from '../src/renderer.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { colorError, composite, type Layer, type ReferencePixel } from './helpers/transparency-reference.js';
import { csgCrossings, type CsgExpression } from './reference/csg-visibility.js';
import { CameraRays } from './reference/camera-rays.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { join } from 'node:path';

type Rgb = [number, number, number];
const size = 96;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const unlit = (name: string, emissive: Rgb, alpha: number) =>
  new Material({ name, diffuse: [0, 0, 0], specular: [0, 0, 0], emissive, alpha });
const camera = new PerspectiveCamera({ fovY: 0.75, near: 0.5, far: 20, position: [1.6, 1.3, 3.6], target: [0, 0, 0] });
const wallColor: Rgb = [0.5, 0.48, 0.42];
const wall = () =>
  new Group([
    Transform.translate(0, 0, -2.2),
    new Shape(plane({ width: 12, height: 12 }), { name: 'wall', attributes: [unlit('wall paint', wallColor, 1)] }),
  ]);

/** A slab with three round holes and a ball carved out of its corner: one partial product of a box and four subtracted primitives. */
function holedSlab(slabAlpha = 0.45, wallAlpha = 0.55): CSGOperand {
  const slab = new CSGPrimitive(
    [
      new Shape(box({ width: 2.4, height: 1.2, depth: 0.6 }), {
        name: 'slab',
        attributes: [unlit('slab glass', [0.15, 0.35, 0.95], slabAlpha)],
      }),
    ],
    { name: 'slab leaf' },
  );
  const hole = (x: number, y: number, r: number, i: number) =>
    new CSGPrimitive(
      [
        Transform.translate(x, y, 0),
        Transform.rotate(Math.PI / 2, [1, 0, 0]),
        new Shape(cylinder({ radius: r, height: 1.4, radialSegments: 40 }), {
          name: `hole ${i}`,
          attributes: [unlit(`hole paint ${i}`, [0.95, 0.25, 0.1], wallAlpha)],
        }),
      ],
      { name: `hole leaf ${i}` },
    );
  const ball = new CSGPrimitive(
    [
      Transform.translate(1.2, 0.6, 0.3),
      new Shape(sphere({ radius: 0.45, widthSegments: 40, heightSegments: 20 }), {
        name: 'ball',
        attributes: [unlit('ball paint', [0.2, 0.85, 0.25], wallAlpha)],
      }),
    ],
    { name: 'ball leaf' },
  );
  let tree: CSGOperand = slab;
  [
    [-0.75, 0.1, 0.28],
    [0, -0.15, 0.22],
    [0.7, 0.05, 0.25],
  ].forEach(([x, y, r], i) => {
    tree = new CSGSubtraction(tree, hole(x!, y!, r!, i));
  });
  return new CSGSubtraction(tree, ball, { name: 'holed slab' });
}

/** The tree as the reference evaluates it, over the tracer's instance numbers. */
function expression(node: CSGOperand, tracer: ReferenceRayTracer): CsgExpression {
  if (node instanceof CSGPrimitive) {
    const shape = findShape(node);
    return { instance: tracer.triangles.instances.findIndex((i) => i.shape === shape) };
  }
  const op = node as CSGSubtraction;
  return { operation: op.operator, operands: [expression(op.left, tracer), expression(op.right, tracer)] };
}

function findShape(node: CSGPrimitive): Shape {
  for (const c of node.children) if (c instanceof Shape) return c;
  throw new Error(`${node.label()} has no shape`);
}

/**
 * The ray-traced composite: per pixel every boundary crossing of each solid and every
 * hit of a transparent shape, nearest first, each in its shape's unlit colour and
 * alpha, cut at the opaque wall.
 */
function reference(scene: Scene, solids: readonly CSGOperand[], cam: Camera): ReferencePixel[] {
  const tracer = new ReferenceRayTracer(scene);
  try {
    const perSolid = solids.map((s) => csgCrossings(tracer, cam, size, size, expression(s, tracer)));
    const solidInstances = new Set(perSolid.flatMap((img) => img.flatMap((px) => px.map((c) => c.instance))));
    const rays = new CameraRays(cam, size, size);
    const pixels: ReferencePixel[] = [];
    for (let p = 0; p < size * size; p++) {
      const ray = rays.pixel(p % size, Math.floor(p / size));
      const events: { distance: number; shape: Shape }[] = perSolid.flatMap((img) =>
        img[p]!.map((c) => ({ distance: c.distance, shape: tracer.triangles.instances[c.instance]!.shape })),
      );
      let last: { instance: number; distance: number } | null = null;
      for (const hit of tracer.traceAll(ray.origin, ray.direction, ray.length)) {
        const instance = tracer.triangles.instances[hit.instance]!;
        if (isCSG(instance.shape, solids) || solidInstances.has(hit.instance)) continue;
        if (last && last.instance === hit.instance && Math.abs(last.distance - hit.distance) < 1e-7) continue;
        last = hit;
        events.push({ distance: hit.distance, shape: instance.shape });
      }
      events.sort((a, b) => a.distance - b.distance);
      const layers: Layer[] = [];
      let opaque: Rgb = [0, 0, 0];
      for (const e of events) {
        const m = e.shape.material!;
        const color = m.emissive.map(srgbToLinear) as Rgb;
        if (m.alpha >= 1) {
          opaque = color;
          break;
        }
        layers.push({ color, alpha: m.alpha });
      }
      pixels.push({ opaque, layers });
    }
    return pixels;
  } finally {
    tracer.dispose();
  }
}

function isCSG(shape: Shape, solids: readonly CSGOperand[]): boolean {
  const walk = (n: { children: readonly unknown[] }): boolean =>
    n.children.some(
      (c) =>
        c === shape ||
        (typeof c === 'object' && c !== null && 'children' in c && walk(c as { children: readonly unknown[] })),
    );
  return solids.some((s) => walk(s));
}

function render(scene: Scene, cam: Camera = camera): { pixels: Uint8Array; explain: string } {
  const renderer = new Renderer(device);
  try {
    renderer.render(scene, cam);
    return { pixels: device.readPixels(), explain: renderer.explain() };
  } finally {
    renderer.dispose();
  }
}

/**
 * Pixels next to a change in the number of crossings (silhouettes, where a solid's
 * front and back faces meet within a depth step): a pixel centre there can fall on
 * either side of an edge, the 1-px band the CSG tests exclude too.
 */
function silhouetteBand(ref: readonly ReferencePixel[]): boolean[] {
  return ref.map((p, i) => {
    const x = i % size,
      y = Math.floor(i / size);
    for (let dy = -1; dy <= 1; dy++) {
      for (let dx = -1; dx <= 1; dx++) {
        const q = ref[(y + dy) * size + x + dx];
        if (q && x + dx >= 0 && x + dx < size && q.layers.length !== p.layers.length) return true;
      }
    }
    return false;
  });
}

/** The error outside the band, and in all pixels. */
function bandedError(
  pixels: Uint8Array,
  expected: readonly (readonly number[])[],
  band: readonly boolean[],
): { inner: ReturnType<typeof colorError>; all: ReturnType<typeof colorError>; band: number } {
  const keep = band.map((b) => !b);
  const inner = new Uint8Array(keep.filter(Boolean).length * 4);
  let j = 0;
  keep.forEach((k, i) => {
    if (k) inner.set(pixels.subarray(i * 4, i * 4 + 4), 4 * j++);
  });
  return {
    inner: colorError(
      inner,
      expected.filter((_, i) => keep[i]),
    ),
    all: colorError(pixels, expected),
    band: band.filter(Boolean).length,
  };
}

/** Writes the rendered image and the reference composite beside it, for a reviewer's eyes. */
function save(name: string, pixels: Uint8Array, expected: readonly (readonly number[])[]): void {
  writePng(join(outputDir, `${name}.png`), { width: size, height: size, data: pixels });
  const ref = new Uint8Array(size * size * 4);
  expected.forEach((c, p) => {
    for (let k = 0; k < 3; k++) ref[p * 4 + k] = Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, c[k]!))));
    ref[p * 4 + 3] = 255;
  });
  writePng(join(outputDir, `${name}-reference.png`), { width: size, height: size, data: ref });
}

const peeling = (layers: TransparencySettings['layers']): Partial<TransparencySettings> => ({
  technique: 'depth-peeling',
  layers,
  maxLayers: 10,
});

describe('transparent CSG (§7.5) against the ray-traced boundary crossings of the tree', () => {
  const solid = holedSlab();
  const scene = new Scene([wall(), solid], { background: [0, 0, 0, 1], transparency: peeling('adaptive') });
  const ref = reference(scene, [solid], camera);
  const complexity = Math.max(...ref.map((p) => p.layers.length));
  const exact = ref.map((p) => composite(p));

  test('peeled layer by layer, each count of layers matches the reference cut after as many crossings', () => {
    assert.ok(complexity >= 4, `the slab's holes and ball give rays with ${complexity} ≥ 4 crossings`);
    for (let layers = 1; layers <= complexity; layers++) {
      const { pixels, explain } = render(
        new Scene([wall(), solid], { background: [0, 0, 0, 1], transparency: peeling(layers) }),
      );
      if (layers === 1) assert.match(explain, /note: transparent CSG: 5 shape instances in 1 partial product/);
      const truncated = colorError(
        pixels,
        ref.map((p) => composite(p, layers)),
      );
      save(
        `csg-transparent-slab-${layers}-layers`,
        pixels,
        ref.map((p) => composite(p, layers)),
      );
      console.log(
        `transparent CSG, ${layers} layer(s) peeled: against the nearest ${layers} crossings mean ${truncated.mean.toFixed(3)} max ${truncated.max.toFixed(0)} (${(100 * truncated.over8).toFixed(2)} % of px > 8 steps)`,
      );
      assert.ok(
        truncated.mean < 1 && truncated.over8 < 0.02,
        `layer ${layers}: the peeled layers are the ${layers} nearest crossings (mean ${truncated.mean.toFixed(3)}, ${(100 * truncated.over8).toFixed(2)} % > 8)`,
      );
    }
  });

  test('adaptive peeling stops once every crossing is peeled, and the image is the full composite', () => {
    const { pixels, explain } = render(scene);
    save('csg-transparent-slab', pixels, exact);
    const e = colorError(pixels, exact);
    const opaque = render(new Scene([wall(), holedSlab(1, 1)], { background: [0, 0, 0, 1] }));
    const o = colorError(opaque.pixels, exact);
    console.log(
      `transparent CSG, adaptive: mean ${e.mean.toFixed(3)} max ${e.max.toFixed(0)} (${(100 * e.over8).toFixed(2)} % > 8); the opaque solid against it: mean ${o.mean.toFixed(2)} (${(100 * o.over8).toFixed(1)} % > 8)`,
    );
    assert.ok(e.mean < 1 && e.over8 < 0.02, 'the full composite');
    assert.ok(o.over8 > 0.1, 'the opaque solid is far from it, so the comparison can fail');
    const used = Number(/: (\d+) depth layers? used of \d+ peeled/.exec(explain)?.[1]);
    assert.equal(used, complexity, `adaptive peeling used ${used} layers for depth complexity ${complexity}`);
    assert.match(explain, /inner layers by layered Goldfeather over entering or leaving faces \(one product alone\)/);
  });

  test('with glass beside it every face is a candidate, and solid and glass interleave per pixel', () => {
    const glass = new Group([
      Transform.translate(0.2, 0, 0),
      Transform.rotate(0.5, [0, 1, 0.3]),
      new Shape(plane({ width: 1.6, height: 1.6 }), {
        name: 'pane',
        attributes: [
          new Material({
            name: 'pane glass',
            diffuse: [0, 0, 0],
            specular: [0, 0, 0],
            emissive: [0.9, 0.85, 0.2],
            alpha: 0.35,
            doubleSided: true,
          }),
        ],
      }),
    ]);
    const mixed = new Scene([wall(), solid, glass], { background: [0, 0, 0, 1], transparency: peeling('adaptive') });
    const traced = reference(mixed, [solid], camera);
    const mixedRef = traced.map((p) => composite(p));
    const { pixels, explain } = render(mixed);
    save('csg-transparent-with-glass', pixels, mixedRef);
    const { inner, all, band } = bandedError(pixels, mixedRef, silhouetteBand(traced));
    console.log(
      `transparent CSG through a glass pane: outside the ${band}-px silhouette band mean ${inner.mean.toFixed(3)} max ${inner.max.toFixed(0)} (${(100 * inner.over8).toFixed(2)} % > 8); all px mean ${all.mean.toFixed(3)} (${(100 * all.over8).toFixed(2)} % > 8)`,
    );
    assert.ok(inner.mean < 1 && inner.over8 < 0.005, 'glass and solid layers interleave as the reference sorts them');
    assert.ok(all.over8 < 0.03, 'the silhouette band is the only place of larger error');
    assert.match(explain, /inner layers by layered Goldfeather over all faces/);
  });

  test('the single-product speed-up (entering or leaving faces per layer) draws the image of the general path with fewer draws', () => {
    // A bead hidden behind the wall changes nothing in the image but makes the frame peel glass too: every face becomes a candidate.
    const bead = new Group([
      Transform.translate(0, 0, -3),
      new Shape(sphere({ radius: 0.2 }), {
        name: 'hidden bead',
        attributes: [unlit('bead glass', [0.9, 0.9, 0.2], 0.5)],
      }),
    ]);
    const measure = (nodes: Scene['children']) => {
      const renderer = new Renderer(device);
      try {
        renderer.render(new Scene([...nodes], { background: [0, 0, 0, 1], transparency: peeling(4) }), camera);
        return { pixels: device.readPixels(), draws: renderer.stats.drawCalls, explain: renderer.explain() };
      } finally {
        renderer.dispose();
      }
    };
    const alone = measure([wall(), solid]);
    const general = measure([wall(), solid, bead]);
    assert.match(alone.explain, /entering or leaving faces \(one product alone\) ×3/);
    assert.match(general.explain, /over all faces ×3/);
    const band = silhouetteBand(ref);
    let differing = 0,
      inBand = 0,
      worst = 0;
    for (let p = 0; p < size * size; p++) {
      let d = 0;
      for (let k = 0; k < 3; k++) d = Math.max(d, Math.abs(alone.pixels[4 * p + k]! - general.pixels[4 * p + k]!));
      if (d > 1 && band[p]) inBand++;
      else if (d > 1) {
        differing++;
        worst = Math.max(worst, d);
      }
    }
    console.log(
      `single-product speed-up: ${alone.draws} draw calls vs ${general.draws} for every face (${(alone.draws / general.draws).toFixed(2)}×); outside the silhouette band ${differing} px differ by more than 1 step (largest ${worst}), in it ${inBand}`,
    );
    assert.equal(differing, 0, 'the speed-up draws the same image outside the silhouette band');
    assert.ok(alone.draws < general.draws * 0.8, 'and needs clearly fewer draws');
  });

  test('sorted transparency asked for: transparent CSG peels the frame anyway, and says so', () => {
    const glass = new Group([
      Transform.translate(-1.5, 0.8, 0.6),
      new Shape(sphere({ radius: 0.3 }), { name: 'bead', attributes: [unlit('bead glass', [0.9, 0.9, 0.2], 0.5)] }),
    ]);
    const { explain } = render(new Scene([wall(), solid, glass], { background: [0, 0, 0, 1] }));
    assert.match(explain, /the scene asks for sorted transparency, but transparent CSG exists per pixel only/);
    assert.match(explain, /depth-peeling:layer-1 /);
  });
});

describe('several transparent solids, and what is refused', () => {
  test("two solids and a union of parts apart: every solid's crossings, interleaved", () => {
    const ring = (x: number, name: string, color: Rgb): CSGOperand =>
      new CSGSubtraction(
        new CSGPrimitive([
          Transform.translate(x, 0, 0),
          new Shape(sphere({ radius: 0.6, widthSegments: 40, heightSegments: 20 }), {
            name: `${name} ball`,
            attributes: [unlit(`${name} paint`, color, 0.5)],
          }),
        ]),
        new CSGPrimitive([
          Transform.translate(x, 0, 0),
          Transform.rotate(Math.PI / 2, [1, 0, 0]),
          new Shape(cylinder({ radius: 0.3, height: 2, radialSegments: 40 }), {
            name: `${name} bore`,
            attributes: [unlit(`${name} bore paint`, [0.9, 0.9, 0.9], 0.4)],
          }),
        ]),
        { name },
      );
    const a = ring(-0.45, 'left ring', [0.9, 0.2, 0.2]);
    const pair = new CSGUnion(
      ring(0.9, 'right ring', [0.2, 0.8, 0.3]),
      new CSGPrimitive([
        Transform.translate(0.9, 1.1, 0),
        new Shape(box({ size: 0.4 }), { name: 'cap', attributes: [unlit('cap paint', [0.2, 0.3, 0.9], 0.5)] }),
      ]),
      { name: 'ring and cap' },
    );
    const scene = new Scene([wall(), a, pair], { background: [0, 0, 0, 1], transparency: peeling('adaptive') });
    const traced = reference(scene, [a, pair], camera);
    const ref = traced.map((p) => composite(p));
    const { pixels, explain } = render(scene);
    save('csg-transparent-two-solids', pixels, ref);
    const { inner, all, band } = bandedError(pixels, ref, silhouetteBand(traced));
    console.log(
      `two transparent solids (one a union of parts apart): outside the ${band}-px silhouette band mean ${inner.mean.toFixed(3)} max ${inner.max.toFixed(0)} (${(100 * inner.over8).toFixed(2)} % > 8); all px mean ${all.mean.toFixed(3)} (${(100 * all.over8).toFixed(2)} % > 8)`,
    );
    assert.ok(inner.mean < 1 && inner.over8 < 0.005, 'both solids peeled');
    assert.ok(all.over8 < 0.03, 'the silhouette band is the only place of larger error');
    assert.match(explain, /in 3 partial products/);
  });

  test('a transparent union whose products overlap: its layers are the boundary of the union, layer by layer', () => {
    const blob = () =>
      new CSGUnion(
        new CSGPrimitive([
          new Shape(box({ size: 1 }), { name: 'left block', attributes: [unlit('block glass', [0.5, 0.5, 0.9], 0.5)] }),
        ]),
        new CSGPrimitive([
          Transform.translate(0.5, 0.3, 0),
          new Shape(sphere({ radius: 0.6, widthSegments: 40, heightSegments: 20 }), {
            name: 'overlapping ball',
            attributes: [unlit('ball glass', [0.9, 0.5, 0.5], 0.5)],
          }),
        ]),
        { name: 'blob' },
      );
    const u = blob();
    const adaptive = new Scene([wall(), u], { background: [0, 0, 0, 1], transparency: peeling('adaptive') });
    const traced = reference(adaptive, [u], camera);
    const band = silhouetteBand(traced);
    // Product by product, the block's faces inside the ball and the ball's inside the block would be layers too.
    const parts = u.children.filter((c): c is CSGPrimitive => c instanceof CSGPrimitive);
    const perProduct = reference(adaptive, parts, camera).map((p) => composite(p));
    const complexity = Math.max(...traced.map((p) => p.layers.length));
    assert.ok(complexity >= 2, `rays cross the union's boundary up to ${complexity} times`);
    for (let layers = 2; layers <= complexity + 1; layers++) {
      const { pixels } = render(new Scene([wall(), u], { background: [0, 0, 0, 1], transparency: peeling(layers) }));
      save(
        `csg-transparent-overlapping-union-${layers}-layers`,
        pixels,
        traced.map((p) => composite(p, layers)),
      );
      const { inner, all } = bandedError(
        pixels,
        traced.map((p) => composite(p, layers)),
        band,
      );
      console.log(
        `transparent union of overlapping products, ${layers} layers peeled: against the nearest ${layers} boundary crossings outside the silhouette band mean ${inner.mean.toFixed(3)} max ${inner.max.toFixed(0)} (${(100 * inner.over8).toFixed(2)} % > 8); all px mean ${all.mean.toFixed(3)}`,
      );
      // Where the two products' surfaces meet (the curve the union's boundary bends along) a pixel centre falls on either side.
      assert.ok(inner.mean < 1 && inner.over8 < 0.01, `${layers} layers: the union's boundary crossings`);
    }
    const { pixels, explain } = render(adaptive);
    const exact = traced.map((p) => composite(p));
    save('csg-transparent-overlapping-union', pixels, exact);
    const { inner, all } = bandedError(pixels, exact, band);
    const wrong = bandedError(pixels, perProduct, band);
    console.log(
      `transparent union of overlapping products, adaptive: outside the ${band.filter(Boolean).length}-px band mean ${inner.mean.toFixed(3)} max ${inner.max.toFixed(0)} (${(100 * inner.over8).toFixed(2)} % > 8), all px ${(100 * all.over8).toFixed(2)} % > 8; against the products' own crossings (the surfaces inside each other as layers) ${(100 * wrong.inner.over8).toFixed(2)} % > 8`,
    );
    assert.ok(inner.mean < 1 && inner.over8 < 0.01, "the union's boundary, every layer");
    assert.ok(all.over8 < 0.03, 'the silhouette band is the only place of larger error');
    assert.ok(wrong.inner.over8 > 0.02, 'the products peeled apart are far from it, so the comparison can fail');
    assert.match(explain, /inner layers of a union of 2 overlapping products, on its boundary/);
  });

  test('a transparent union of overlapping products cut by subtractions: the search follows a ray in and out of each product', () => {
    const glass = (name: string, emissive: Rgb) => [unlit(name, emissive, 0.5)];
    const cut = (name: string, z: number, depth: number) =>
      new CSGPrimitive([
        Transform.translate(0, 0, z),
        new Shape(box({ width: 4, height: 4, depth }), { name, attributes: glass(`${name} glass`, [0.9, 0.9, 0.3]) }),
      ]);
    // Along a view ray the block is three intervals and the bar two: more steps than products.
    const block = new CSGSubtraction(
      new CSGSubtraction(
        new CSGPrimitive([
          new Shape(box({ width: 1.4, height: 1, depth: 1.4 }), {
            name: 'cut block',
            attributes: glass('block glass', [0.5, 0.5, 0.9]),
          }),
        ]),
        cut('front cut', 0.3, 0.16),
      ),
      cut('back cut', -0.3, 0.16),
    );
    const bar = new CSGSubtraction(
      new CSGPrimitive([
        Transform.translate(0.45, 0.2, 0),
        new Shape(box({ width: 1, height: 0.6, depth: 1.8 }), {
          name: 'cut bar',
          attributes: glass('bar glass', [0.9, 0.5, 0.5]),
        }),
      ]),
      cut('middle cut', 0, 0.2),
    );
    const u = new CSGUnion(block, bar, { name: 'cut blob' });
    const scene = new Scene([wall(), u], { background: [0, 0, 0, 1], transparency: peeling('adaptive') });
    const traced = reference(scene, [u], camera);
    const { pixels, explain } = render(scene);
    const exact = traced.map((p) => composite(p));
    save('csg-transparent-concave-union', pixels, exact);
    // The thin cuts put many edges inside the solid where the crossing count stays: the band
    // is every pixel next to an edge of the reference image (a step of more than 8/255).
    const srgb = exact.map((c) => c.map((x) => 255 * linearToSrgb(Math.min(1, Math.max(0, x)))));
    const band = srgb.map((c, i) => {
      const x = i % size,
        y = Math.floor(i / size);
      for (let dy = -1; dy <= 1; dy++)
        for (let dx = -1; dx <= 1; dx++) {
          const q = srgb[(y + dy) * size + x + dx];
          if (q && x + dx >= 0 && x + dx < size && q.some((v, k) => Math.abs(v - c[k]!) > 8)) return true;
        }
      return false;
    });
    const { inner, all } = bandedError(pixels, exact, band);
    const steps = explain.split('\n').find((l) => /union of 2 overlapping products/.test(l));
    console.log(
      `transparent union of products cut by subtractions, adaptive: outside the ${band.filter(Boolean).length}-px edge band mean ${inner.mean.toFixed(3)} max ${inner.max.toFixed(0)} (${(100 * inner.over8).toFixed(2)} % > 8), all px ${(100 * all.over8).toFixed(2)} % > 8; ${steps?.trim()}`,
    );
    assert.ok(inner.mean < 1 && inner.over8 < 0.008, "the union's boundary, every layer");
  });
});
