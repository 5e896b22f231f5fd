/**
 * EdgeEnhancement on a transparent (depth-peeled) CSG solid: the lines of every depth
 * layer. The reference takes the solid's boundary crossings from the ray tracer
 * (test/reference/csg-visibility.ts `csgCrossings`), builds layer k's view position and
 * normal per pixel from the k-th crossing, and runs the detection of the edge program
 * on it; the rendered lines are the pixels where the frame differs from the same frame
 * without EdgeEnhancement (the fill is the same unlit colour). In stencil and texture
 * mirrors the reference is the same operator on the layers ray-traced from the mirror's
 * virtual camera, mirrored left to right; on a chrome ball, the lookup of each pixel's
 * reflected ray in the layers ray-traced in six 90° views from the ball's centre.
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { type mat4, vec3 } from 'gl-matrix';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Material } from '../src/scene/material.js';
import { EdgeEnhancement } from '../src/scene/npr-shading.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { faceAxes, faceTexel } from './helpers/combination-checks.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { CameraRays } from './reference/camera-rays.js';
import { csgCrossings } from './reference/csg-visibility.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { join } from 'node:path';

type Rgb = [number, number, number];
const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const camera = new PerspectiveCamera({ fovY: 0.7, near: 0.5, far: 20, position: [1.9, 1.5, 3.4], target: [0, 0, 0] });
const unlit = (name: string, emissive: Rgb, alpha: number) =>
  new Material({ name, diffuse: [0, 0, 0], specular: [0, 0, 0], emissive, alpha });

/** A box by its centre and half extents. */
interface Box {
  readonly centre: readonly [number, number, number];
  readonly half: readonly [number, number, number];
}

/** The boxes of the solid: a block with a slot cut from its top, through its whole depth. */
const block: Box = { centre: [0, 0, 0], half: [0.8, 0.5, 0.4] };
const slot: Box = { centre: [0.1, 0.35, 0], half: [0.25, 0.4, 0.6] };

const edges = new EdgeEnhancement({ name: 'ink', color: [0, 1, 0], width: 1 });

/** The slotted block, alpha 0.5, under `shading` (none: the plain fill). */
function slottedBlock(shading: EdgeEnhancement | null): SceneNode {
  const leaf = (name: string, b: Box, color: Rgb) =>
    new CSGPrimitive([
      Transform.translate(b.centre[0], b.centre[1], b.centre[2]),
      new Shape(box({ width: 2 * b.half[0], height: 2 * b.half[1], depth: 2 * b.half[2] }), {
        name,
        attributes: [unlit(`${name} glass`, color, 0.5)],
      }),
    ]);
  const solid = new CSGSubtraction(leaf('block', block, [0.2, 0.3, 0.9]), leaf('slot', slot, [0.9, 0.3, 0.2]), {
    name: 'slotted block',
  });
  return shading ? new Group([shading, solid]) : solid;
}

function scene(shading: EdgeEnhancement | null): Scene {
  const wall = new Group([
    Transform.translate(0, 0, -2),
    new Shape(plane({ width: 12, height: 12 }), {
      name: 'wall',
      attributes: [unlit('wall paint', [0.5, 0.5, 0.5], 1)],
    }),
  ]);
  return new Scene([wall, slottedBlock(shading)], {
    background: [0, 0, 0, 1],
    transparency: { technique: 'depth-peeling', layers: 'adaptive', maxLayers: 8 },
  });
}

function render(s: Scene, from: PerspectiveCamera = camera): { pixels: Uint8Array; explain: string } {
  const renderer = new Renderer(device);
  try {
    renderer.render(s, from);
    return { pixels: device.readPixels(), explain: renderer.explain() };
  } finally {
    renderer.dispose();
  }
}

/** One pixel of a reference layer: view position and normal (towards the eye), or null for no surface. */
type Texel = { p: vec3; n: vec3 } | null;

/** The outward normal of a box at a point on its surface: the face the point is nearest to, relative to the box's size. */
function boxNormal(b: Box, x: vec3): vec3 {
  let axis = 0,
    best = -1;
  for (let a = 0; a < 3; a++) {
    const r = Math.abs(x[a]! - b.centre[a]!) / b.half[a]!;
    if (r > best) {
      best = r;
      axis = a;
    }
  }
  const n = vec3.create();
  n[axis] = Math.sign(x[axis]! - b.centre[axis]!);
  return n;
}

/** Layer k (0-based) of the solid per pixel seen from `from`, from the ray-traced crossings. */
function referenceLayers(from: PerspectiveCamera = camera): Texel[][] {
  const s = new Scene([slottedBlock(null)]);
  const tracer = new ReferenceRayTracer(s);
  try {
    const instance = (name: string) => tracer.triangles.instances.findIndex((i) => i.shape.name === name);
    const blockId = instance('block'),
      slotId = instance('slot');
    const crossings = csgCrossings(tracer, from, size, size, {
      operation: 'subtraction',
      operands: [{ instance: blockId }, { instance: slotId }],
    });
    const rays = new CameraRays(from, size, size);
    const view = Float64Array.from(from.viewMatrix()) as unknown as mat4;
    const layers: Texel[][] = [];
    crossings.forEach((list, pixel) => {
      const ray = rays.pixel(pixel % size, Math.floor(pixel / size));
      list.forEach((c, k) => {
        const world = vec3.scaleAndAdd(vec3.create(), ray.origin as vec3, ray.direction as vec3, c.distance);
        const n = boxNormal(c.instance === blockId ? block : slot, world);
        const p = vec3.transformMat4(vec3.create(), world, view);
        const viewNormal = vec3.normalize(vec3.create(), vec3.transformMat3(vec3.create(), n, mat3Of(view)));
        if (vec3.dot(viewNormal, p) > 0) vec3.negate(viewNormal, viewNormal);
        (layers[k] ??= new Array<Texel>(size * size).fill(null))[pixel] = { p, n: viewNormal };
      });
    });
    return layers;
  } finally {
    tracer.dispose();
  }
}

function mat3Of(m: mat4): Float64Array {
  return Float64Array.from([m[0]!, m[1]!, m[2]!, m[4]!, m[5]!, m[6]!, m[8]!, m[9]!, m[10]!]);
}

/** The edge program's detection on one layer: a pixel is marked when it and its right or upper neighbour are discontinuous. */
function marks(layer: readonly Texel[]): boolean[] {
  const cosCrease = Math.cos((edges.normalThreshold * Math.PI) / 180);
  const at = (x: number, y: number) => layer[Math.min(y, size - 1) * size + Math.min(x, size - 1)]!;
  const discontinuous = (a: Texel, b: Texel): boolean => {
    if (!a && !b) return false;
    if (!a || !b) return true;
    if (vec3.dot(a.n, b.n) < cosCrease) return true;
    const ab = vec3.sub(vec3.create(), b.p, a.p);
    const off = Math.max(Math.abs(vec3.dot(a.n, ab)), Math.abs(vec3.dot(b.n, ab)));
    return off > edges.depthThreshold * Math.min(-a.p[2]!, -b.p[2]!);
  };
  return layer.map((t, i) => {
    const x = i % size,
      y = Math.floor(i / size);
    return discontinuous(t, at(x + 1, y)) || discontinuous(t, at(x, y + 1));
  });
}

/** Pixels of `a` with no pixel of `b` within `radius`. */
function unmatched(a: readonly boolean[], b: readonly boolean[], radius: number): number {
  let n = 0;
  for (let i = 0; i < a.length; i++) {
    if (!a[i]) continue;
    const x = i % size,
      y = Math.floor(i / size);
    let found = false;
    for (let dy = -radius; dy <= radius && !found; dy++)
      for (let dx = -radius; dx <= radius && !found; dx++) {
        const u = x + dx,
          v = y + dy;
        found = u >= 0 && u < size && v >= 0 && v < size && b[v * size + u]!;
      }
    if (!found) n++;
  }
  return n;
}

describe('EdgeEnhancement on a transparent CSG solid: the lines of every peeled layer', () => {
  test('the lines are those of the ray-traced layers of the solid, each detected alone', () => {
    const layers = referenceLayers();
    const perLayer = layers.map(marks);
    const expected = perLayer[0]!.map((_, i) => perLayer.some((m) => m[i]));
    const withLines = render(scene(edges));
    const plain = render(scene(null));
    const drawn = expected.map((_, i) => {
      let d = 0;
      for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(withLines.pixels[4 * i + c]! - plain.pixels[4 * i + c]!));
      return d > 4;
    });
    const image = new Uint8Array(size * size * 4);
    expected.forEach((e, i) => {
      image.set([drawn[i] ? 255 : 0, e ? 255 : 0, 0, 255], 4 * i);
    });
    writePng(join(outputDir, 'csg-transparent-edges.png'), { width: size, height: size, data: withLines.pixels });
    writePng(join(outputDir, 'csg-transparent-edges-masks.png'), { width: size, height: size, data: image });
    const nExpected = expected.filter(Boolean).length,
      nDrawn = drawn.filter(Boolean).length;
    const missed = unmatched(expected, drawn, 1),
      extra = unmatched(drawn, expected, 1);
    const behindFront = perLayer.slice(1).reduce((n, m) => n + m.filter((v, i) => v && !perLayer[0]![i]).length, 0);
    console.log(
      `transparent slotted block, ${layers.length} ray-traced layers: ${nExpected} reference line px (${behindFront} of them from layers behind the first only), ${nDrawn} drawn; ${missed} reference px without a drawn one within 1 px, ${extra} drawn px without a reference one within 1 px; without the feature all ${nExpected} would be missed`,
    );
    assert.ok(layers.length >= 4, `the slot gives rays with ${layers.length} ≥ 4 crossings`);
    assert.ok(behindFront > 100, 'the inner layers have lines of their own, which the front layer lacks');
    assert.ok(missed <= 0.02 * nExpected, `${missed} of ${nExpected} reference line px missed`);
    assert.ok(extra <= 0.02 * nDrawn, `${extra} of ${nDrawn} drawn px are no reference line`);
    assert.match(
      withLines.explain,
      /EdgeEnhancement draws the lines of every peeled depth layer of transparent CSG solids \(2 shape instances\)/,
    );
  });
});

describe('EdgeEnhancement on a transparent CSG solid in reflected views: the lines of every layer the view peels', () => {
  // From the side, so the reflection shows beside the solid, not behind it.
  const sideCamera = new PerspectiveCamera({
    fovY: 0.9,
    near: 0.5,
    far: 30,
    position: [2.8, 1.3, 2.2],
    target: [-0.7, 0, -1.2],
  });
  const mirrorZ = -1.2;
  /** The side camera reflected about the mirror's plane z = mirrorZ (normal +z): the mirror's virtual camera. */
  const reflectedCamera = new PerspectiveCamera({
    fovY: 0.9,
    near: 0.5,
    far: 30,
    position: [2.8, 1.3, 2 * mirrorZ - 2.2],
    target: [-0.7, 0, 2 * mirrorZ + 1.2],
  });
  const mirrorWall = (mirror: PlanarMirror | null, paint: Rgb) =>
    new Group([
      Transform.translate(0, 0, mirrorZ),
      ...(mirror ? [mirror] : []),
      new Shape(plane({ width: 8, height: 5 }), { name: 'wall mirror', attributes: [unlit('mirror', paint, 1)] }),
    ]);
  const mirrorScene = (mirror: PlanarMirror, shading: EdgeEnhancement | null) =>
    new Scene([new Mirrored({ mirror }), slottedBlock(shading), mirrorWall(mirror, [0, 0, 0])], {
      background: [0, 0, 0, 1],
      transparency: { technique: 'depth-peeling', layers: 'adaptive', maxLayers: 8 },
    });
  /** A mask of the frame mirrored left to right: the virtual camera's image as the mirror shows it. */
  const flipped = <T>(mask: readonly T[]): T[] =>
    mask.map((_, i) => mask[Math.floor(i / size) * size + size - 1 - (i % size)]!);
  const changedPx = (a: Uint8Array, b: Uint8Array, threshold: number): boolean[] =>
    Array.from({ length: size * size }, (_, i) => {
      let d = 0;
      for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a[4 * i + c]! - b[4 * i + c]!));
      return d > threshold;
    });
  const grown = (mask: readonly boolean[], r: number): boolean[] =>
    mask.map((_, i) => {
      const x = i % size,
        y = Math.floor(i / size);
      for (let dy = -r; dy <= r; dy++)
        for (let dx = -r; dx <= r; dx++) {
          const u = x + dx,
            v = y + dy;
          if (u >= 0 && u < size && v >= 0 && v < size && mask[v * size + u]) return true;
        }
      return false;
    });
  const black = new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0));

  for (const technique of ['stencil', 'texture'] as const) {
    test(`in a ${technique} mirror the reflected solid's lines are those of the ray-traced layers of the solid seen from the mirror's virtual camera`, () => {
      const mirror = () => new PlanarMirror({ technique, brightness: 1 });
      const withLines = render(mirrorScene(mirror(), edges), sideCamera);
      const plain = render(mirrorScene(mirror(), null), sideCamera);
      // The mirror's region: the wall's pixels, less the solid in front of it (and 2 px around, where its own lines are).
      const wallOnly = render(new Scene([mirrorWall(null, [1, 1, 1])], { background: [0, 0, 0, 1] }), sideCamera);
      const directOnly = render(new Scene([slottedBlock(edges)], { background: [0, 0, 0, 1] }), sideCamera);
      const direct = grown(changedPx(directOnly.pixels, black, 2), 2);
      const region = changedPx(wallOnly.pixels, black, 8).map((v, i) => v && !direct[i]);
      const perLayer = referenceLayers(reflectedCamera).map(marks);
      const expected = flipped(perLayer[0]!.map((_, i) => perLayer.some((m) => m[i]))).map((v, i) => v && region[i]!);
      const front = flipped(perLayer[0]!);
      const drawn = changedPx(withLines.pixels, plain.pixels, 4).map((v, i) => v && region[i]!);
      const image = new Uint8Array(size * size * 4);
      expected.forEach((e, i) => {
        image.set([drawn[i] ? 255 : 0, e ? 255 : 0, region[i] ? 80 : 0, 255], 4 * i);
      });
      writePng(join(outputDir, `csg-transparent-edges-${technique}-mirror.png`), {
        width: size,
        height: size,
        data: withLines.pixels,
      });
      writePng(join(outputDir, `csg-transparent-edges-${technique}-mirror-masks.png`), {
        width: size,
        height: size,
        data: image,
      });
      const nRegion = region.filter(Boolean).length,
        nExpected = expected.filter(Boolean).length,
        nDrawn = drawn.filter(Boolean).length;
      const behindFront = expected.filter((v, i) => v && !front[i]).length;
      const missed = unmatched(expected, drawn, 1),
        extra = unmatched(drawn, expected, 1);
      console.log(
        `${technique} mirror, ${perLayer.length} ray-traced layers from the virtual camera: ${nRegion} mirror px, ${nExpected} reference line px in them (${behindFront} from layers behind the first only), ${nDrawn} drawn; ${missed} reference px without a drawn one within 1 px, ${extra} drawn px without a reference one within 1 px (tolerance 0 each); without the feature all ${nExpected} would be missed`,
      );
      assert.ok(perLayer.length >= 4, `the slot gives rays with ${perLayer.length} ≥ 4 crossings`);
      assert.ok(nExpected > 200, 'the reflected solid is in the mirror, with lines');
      assert.ok(behindFront > 50, 'the inner layers have lines of their own, which the front layer lacks');
      assert.equal(missed, 0, `${missed} of ${nExpected} reference line px missed`);
      assert.equal(extra, 0, `${extra} of ${nDrawn} drawn px are no reference line`);
      assert.match(
        withLines.explain,
        /in every reflected view that peels them \(stencil and texture mirrors, cube faces\)/,
      );
    });
  }

  test("in an environment mirror the reflected solid's lines are the lookup of its reflected rays in the ray-traced layers of six views from the ball's centre", () => {
    // Behind the solid, seen past it: the solid faces the ball, and its reflection faces the camera.
    // A large ball, so the reflection is about as big on screen as the solid is in a cube face.
    const centre = [0, 0.2, -3.4] as const;
    const ball = (mirror?: EnvironmentMirror) =>
      new Group([
        Transform.translate(...centre),
        ...(mirror ? [mirror] : []),
        new Shape(sphere({ radius: 2.2, widthSegments: 128, heightSegments: 64 }), {
          name: 'ball',
          attributes: [unlit('chrome', [0, 0, 0], 1)],
        }),
      ]);
    const closeUp = new PerspectiveCamera({
      fovY: 0.6,
      near: 0.1,
      far: 30,
      position: [2.6, 0.7, -0.2],
      target: [0.6, 0.1, -1.4],
    });
    const chromeScene = (shading: EdgeEnhancement | null) => {
      const chrome = new EnvironmentMirror({ name: 'chrome', size, brightness: 1 });
      return new Scene([new Mirrored({ mirror: chrome }), slottedBlock(shading), ball(chrome)], {
        background: [0, 0, 0, 1],
        transparency: { technique: 'depth-peeling', layers: 'adaptive', maxLayers: 8 },
      });
    };
    const withLines = render(chromeScene(edges), closeUp);
    const plain = render(chromeScene(null), closeUp);
    const drawnAll = changedPx(withLines.pixels, plain.pixels, 4);
    // Six 90° views from the ball's centre, each with the solid's ray-traced layers and their lines.
    const faces = faceAxes.map(({ forward, up }) => {
      const perLayer = referenceLayers(
        new PerspectiveCamera({
          fovY: Math.PI / 2,
          near: 0.05,
          far: 30,
          position: [...centre],
          target: [centre[0] + forward[0], centre[1] + forward[1], centre[2] + forward[2]],
          up: [...up],
        }),
      ).map(marks);
      return { lines: perLayer[0]?.map((_, i) => perLayer.some((m) => m[i])) ?? [], front: perLayer[0] ?? [] };
    });
    const dot = (a: readonly number[], b: readonly number[]) => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
    /** The nearest texel along direction `d`: its face and index. */
    const texel = (d: readonly number[]) => {
      const { face, index } = faceTexel(d, size);
      return { face: faces[face]!, index };
    };
    const tracer = new ReferenceRayTracer(new Scene([ball()]));
    const seen = tracer.render(closeUp, size, size);
    tracer.dispose();
    const isBall = seen.hits.map((h) => h !== null);
    // The ball less the solid in front of it (and 2 px around, where its own lines are) and the ball's rim.
    const directOnly = render(new Scene([slottedBlock(edges)], { background: [0, 0, 0, 1] }), closeUp);
    const direct = grown(changedPx(directOnly.pixels, black, 2), 2);
    const rim = grown(
      isBall.map((v, i) => v !== (isBall[i + 1] ?? v) || v !== (isBall[i + size] ?? v)),
      1,
    );
    const region = isBall.map((v, i) => v && !direct[i] && !rim[i]);
    const expected = new Array<boolean>(size * size).fill(false);
    const front = new Array<boolean>(size * size).fill(false);
    seen.hits.forEach((hit, p) => {
      if (!hit || !region[p]) return;
      const d = seen.rays.pixel(p % size, Math.floor(p / size)).direction;
      const k = 2 * dot(d, hit.normal);
      const { face, index } = texel([d[0] - k * hit.normal[0], d[1] - k * hit.normal[1], d[2] - k * hit.normal[2]]);
      expected[p] = face.lines[index] ?? false;
      front[p] = face.front[index] ?? false;
    });
    const drawn = drawnAll.map((v, i) => v && region[i]!);
    const image = new Uint8Array(size * size * 4);
    expected.forEach((e, i) => {
      image.set([drawn[i] ? 255 : 0, e ? 255 : 0, region[i] ? 80 : 0, 255], 4 * i);
    });
    writePng(join(outputDir, 'csg-transparent-edges-environment-mirror.png'), {
      width: size,
      height: size,
      data: withLines.pixels,
    });
    writePng(join(outputDir, 'csg-transparent-edges-environment-mirror-masks.png'), {
      width: size,
      height: size,
      data: image,
    });
    const nRegion = region.filter(Boolean).length,
      nExpected = expected.filter(Boolean).length,
      nDrawn = drawn.filter(Boolean).length;
    const behindFront = expected.filter((v, i) => v && !front[i]).length;
    // The cube is sampled filtered where the reference takes the nearest texel (a line's faint fringe counts as
    // drawn), and a line is a texel wide in the cube, not on the ball: a band of 2 px, as against 1 in planar mirrors.
    const band = 2;
    const missed = unmatched(expected, drawn, band),
      extra = unmatched(drawn, expected, band);
    console.log(
      `environment mirror: ${nRegion} ball px, ${nExpected} reference line px in them (${behindFront} from layers behind the first only), ${nDrawn} drawn; ${missed} reference px without a drawn one within ${band} px, ${extra} drawn px without a reference one within ${band} px (tolerance 0 each; within 1 px: ${unmatched(expected, drawn, 1)} and ${unmatched(drawn, expected, 1)}); without the feature all ${nExpected} would be missed`,
    );
    assert.ok(nExpected > 50, 'the reflected solid is on the ball, with lines');
    assert.ok(behindFront > 10, 'the inner layers have lines of their own, which the front layer lacks');
    assert.equal(missed, 0, `${missed} of ${nExpected} reference line px missed`);
    assert.equal(extra, 0, `${extra} of ${nDrawn} drawn px are no reference line`);
  });
});
