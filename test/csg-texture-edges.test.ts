/**
 * TextureEdges on CSG solids: the solid's visible edges are stroked — its primitives'
 * own mesh edges where the solid's visible surface passes through them, and the curves
 * where one primitive cuts another (which no mesh holds). The reference computes the
 * same strokes on the CPU from the ray-traced CSG id and depth image of the tree: per
 * mesh edge, the pixels of its stroke whose edge point the solid's surface passes through
 * (among the ray-traced texels around it, one no farther and one no nearer than the
 * edge, within 4 pixels' worth of view depth); per pair of
 * neighbouring texels of different primitives whose surfaces, each extended linearly
 * from its own side, cross between them, the pixels within half the width of the point
 * half-way between. Every figure a test asserts on is printed.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { mat3, mat4, vec3 } from 'gl-matrix';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { box } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { TextureEdges } from '../src/scene/texture-edges.js';
import { Transform } from '../src/scene/transform.js';
import { meshEdges } from '../src/techniques/highlighting/edge-geometry.js';
import { SOLID_SURFACE_TOLERANCE } from '../src/techniques/highlighting/solid-edges.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { csgVisibility } from './reference/csg-visibility.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const camera = new PerspectiveCamera({ near: 1, far: 20, position: [0.9, 1.1, 2.2], target: [0, 0, 0] });
const dark = { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 0, 0.3] } as const;
const background = [0, 0, 0, 1] as const;
const width = 2;
const strokes = () => new TextureEdges({ name: 'strokes', stroke: 'solid', color: [1, 0.8, 0], width });

/** A unit box with a 0.4-wide slot cut through it from its top down to 0.2 above its bottom. */
function slottedBox(): CSGSubtraction {
  return new CSGSubtraction(
    new CSGPrimitive([new Shape(box({ size: 1 }), { name: 'block', material: dark })], { name: 'block leaf' }),
    new CSGPrimitive(
      [
        Transform.translate(0, 0.2, 0),
        new Shape(box({ width: 0.4, height: 1, depth: 1.6 }), { name: 'slot', material: dark }),
      ],
      { name: 'slot leaf' },
    ),
    { name: 'slotted box' },
  );
}

function render(nodes: readonly SceneNode[]): Uint8Array {
  const renderer = new Renderer(device);
  try {
    renderer.render(new Scene([...nodes], { background }), camera);
    return device.readPixels();
  } finally {
    renderer.dispose();
  }
}

const save = (name: string, p: Uint8Array) =>
  writePng(join(outputDir, `csg-texture-edges-${name}.png`), { width: size, height: size, data: p });

/** Stroke pixels: at least half the stroke's yellow over the dark solid or the black background. */
const strokePixels = (pixels: Uint8Array) =>
  Uint8Array.from({ length: size * size }, (_, p) => (pixels[4 * p]! >= 128 ? 1 : 0));

/** `mask` grown by `r` px (Chebyshev). */
function dilated(mask: Uint8Array, r: number): Uint8Array {
  const out = new Uint8Array(size * size);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      if (!mask[j * size + i]) continue;
      for (let y = Math.max(0, j - r); y <= Math.min(size - 1, j + r); y++)
        for (let x = Math.max(0, i - r); x <= Math.min(size - 1, i + r); x++) out[y * size + x] = 1;
    }
  return out;
}

/** Pixels of either mask with no pixel of the other within 1 px. */
function mismatch(got: Uint8Array, want: Uint8Array): number {
  const gotNear = dilated(got, 1),
    wantNear = dilated(want, 1);
  let off = 0;
  for (let p = 0; p < size * size; p++) if ((want[p] && !gotNear[p]) || (got[p] && !wantNear[p])) off++;
  return off;
}

/** The reference strokes from the ray-traced tree: mesh edges on the visible surface, and intersection curves. */
function referenceStrokes(): { meshEdges: Uint8Array; curves: Uint8Array; covered: number } {
  const tree = slottedBox();
  const tracer = new ReferenceRayTracer(new Scene([tree]));
  const instances = tracer.triangles.instances;
  const idOf = (name: string) => instances.findIndex((i) => i.shape.name === name);
  const image = csgVisibility(tracer, camera, size, size, {
    operation: 'subtraction',
    operands: [{ instance: idOf('block') }, { instance: idOf('slot') }],
  });
  const { ids, windowDepth, viewDepth } = image;
  const covered = ids.filter((id) => id >= 0).length;
  const half = width / 2;

  // Intersection curves: texel pairs of different primitives whose surfaces cross between them.
  const id = (i: number, j: number) => (i < 0 || j < 0 || i >= size || j >= size ? -1 : ids[j * size + i]!);
  const z = (i: number, j: number) => windowDepth[j * size + i]!;
  const boundaries: [number, number][] = [];
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++)
      for (const [di, dj] of [
        [1, 0],
        [0, 1],
      ] as const) {
        const a = id(i, j),
          b = id(i + di, j + dj);
        if (a < 0 || b < 0 || a === b) continue;
        const za = z(i, j),
          zb = z(i + di, j + dj);
        const sa = id(i - di, j - dj) === a ? za - z(i - di, j - dj) : 0;
        const sb = id(i + 2 * di, j + 2 * dj) === b ? z(i + 2 * di, j + 2 * dj) - zb : 0;
        const f0 = za - (zb - sb),
          f1 = za + sa - zb;
        const eps = 2 ** -22;
        if (Math.min(f0, f1) <= eps && Math.max(f0, f1) >= -eps) boundaries.push([i + 0.5 + di / 2, j + 0.5 + dj / 2]);
      }
  const curves = new Uint8Array(size * size);
  for (const [bx, by] of boundaries)
    for (let j = Math.floor(by - half - 1); j <= by + half + 1; j++)
      for (let i = Math.floor(bx - half - 1); i <= bx + half + 1; i++)
        if (i >= 0 && j >= 0 && i < size && j < size && Math.hypot(i + 0.5 - bx, j + 0.5 - by) <= half)
          curves[j * size + i] = 1;

  // Mesh edges: creases (90° on a box, above the 30° default) kept where the surface passes through the edge point.
  const view = Float64Array.from(camera.viewMatrix()) as unknown as mat4;
  const projection = Float64Array.from(camera.projectionMatrix(1)) as unknown as mat4;
  const pixelSize = 2 / (projection[5] * size);
  const edges = new Uint8Array(size * size);
  const creaseCos = Math.cos((30 * Math.PI) / 180);
  for (const instance of instances) {
    const modelView = mat4.multiply(new Float64Array(16) as unknown as mat4, view, instance.worldMatrix as mat4);
    const normalMatrix = mat3.normalFromMat4(new Float64Array(9) as unknown as mat3, modelView)!;
    const { data, count } = meshEdges(instance.shape.geometry);
    for (let e = 0; e < count; e++) {
      const at = (k: number) => vec3.fromValues(data[12 * e + k]!, data[12 * e + k + 1]!, data[12 * e + k + 2]!);
      const n1 = vec3.transformMat3(vec3.create(), at(6), normalMatrix);
      const n2 = vec3.transformMat3(vec3.create(), at(9), normalMatrix);
      const open = vec3.squaredLength(at(9)) < 0.25;
      const a = vec3.transformMat4(vec3.create(), at(0), modelView);
      const b = vec3.transformMat4(vec3.create(), at(3), modelView);
      const mid = vec3.lerp(vec3.create(), a, b, 0.5);
      const facing = (n: vec3) => vec3.dot(n, vec3.negate(vec3.create(), mid)) > 0;
      const crease = vec3.dot(vec3.normalize(n1, n1), vec3.normalize(n2, n2)) < creaseCos;
      if (!(open || crease || facing(n1) !== facing(n2))) continue;
      const screen = (p: vec3): [number, number] => {
        const c = vec3.transformMat4(vec3.create(), p, projection);
        return [(c[0] * 0.5 + 0.5) * size, (c[1] * 0.5 + 0.5) * size];
      };
      const sa = screen(a),
        sb = screen(b);
      const da = -a[2],
        db = -b[2];
      const length = Math.hypot(sb[0] - sa[0], sb[1] - sa[1]);
      const dir = length > 1e-4 ? [(sb[0] - sa[0]) / length, (sb[1] - sa[1]) / length] : [1, 0];
      const onSurface = (along: number) => {
        const s = Math.min(Math.max(along, 0), length) / Math.max(length, 1e-9);
        const cx = sa[0] + dir[0]! * s * length,
          cy = sa[1] + dir[1]! * s * length;
        // The edge's view depth at c: 1/depth is affine in screen space.
        const depth = 1 / ((1 - s) / da + s / db);
        const ti = Math.floor(cx),
          tj = Math.floor(cy);
        const slack = SOLID_SURFACE_TOLERANCE * pixelSize * depth;
        let nearer = false,
          farther = false;
        for (let dj = -1; dj <= 1; dj++)
          for (let di = -1; di <= 1; di++) {
            if (id(ti + di, tj + dj) < 0) continue;
            const d = viewDepth[(tj + dj) * size + ti + di]!;
            nearer ||= d <= depth + slack;
            farther ||= d >= depth - slack;
          }
        return nearer && farther;
      };
      const lo = [Math.min(sa[0], sb[0]) - half - 1, Math.min(sa[1], sb[1]) - half - 1];
      const hi = [Math.max(sa[0], sb[0]) + half + 1, Math.max(sa[1], sb[1]) + half + 1];
      for (let j = Math.max(0, Math.floor(lo[1]!)); j <= Math.min(size - 1, hi[1]!); j++)
        for (let i = Math.max(0, Math.floor(lo[0]!)); i <= Math.min(size - 1, hi[0]!); i++) {
          const px = i + 0.5 - sa[0],
            py = j + 0.5 - sa[1];
          const along = px * dir[0]! + py * dir[1]!;
          const across = -px * dir[1]! + py * dir[0]!;
          if (Math.abs(across) > half || along < -half || along > length + half) continue;
          if (onSurface(along)) edges[j * size + i] = 1;
        }
    }
  }
  tracer.dispose();
  return { meshEdges: edges, curves, covered };
}

describe('TextureEdges on a CSG solid', () => {
  test("strokes the solid's visible edges: its primitives' mesh edges on its surface and the curves where the slot cuts the block, as computed from the ray-traced solid, within 1 px", () => {
    const got = render([strokes(), slottedBox()]);
    const plain = render([slottedBox()]);
    // The primitives stroked as plain shapes: what a solid-blind TextureEdges draws.
    const primitives = render([
      strokes(),
      new Shape(box({ size: 1 }), { material: dark }),
      new Group([
        Transform.translate(0, 0.2, 0),
        new Shape(box({ width: 0.4, height: 1, depth: 1.6 }), { material: dark }),
      ]),
    ]);
    save('strokes', got);
    save('primitives', primitives);
    const ref = referenceStrokes();
    const want = Uint8Array.from(ref.meshEdges, (v, p) => v | ref.curves[p]!);
    const reference = new Uint8Array(size * size * 4);
    for (let p = 0; p < size * size; p++)
      reference.set(want[p] ? [255, 204, 0, 255] : plain.subarray(4 * p, 4 * p + 4), 4 * p);
    save('reference', reference);
    const gotStrokes = strokePixels(got);
    const drawn = want.reduce((n, v) => n + v, 0);
    const curveOnly = Uint8Array.from(ref.curves, (v, p) => (v && !dilated(ref.meshEdges, 1)[p] ? 1 : 0));
    const curvePx = curveOnly.reduce((n, v) => n + v, 0);
    const gotNear = dilated(gotStrokes, 1);
    let curvesMissed = 0;
    for (let p = 0; p < size * size; p++) if (curveOnly[p] && !gotNear[p]) curvesMissed++;
    const off = mismatch(gotStrokes, want);
    const blind = mismatch(strokePixels(primitives), want);
    const withoutCurves = mismatch(gotStrokes, ref.meshEdges);
    const tolerance = Math.ceil(drawn * 0.02);
    console.log(
      `solid ${ref.covered} px; reference strokes ${drawn} px (${curvePx} of them only on intersection curves); ${off} stroke px of either have none of the other within 1 px (tolerance ${tolerance}); intersection-curve px missed: ${curvesMissed}; the primitives stroked as plain shapes would be off by ${blind}, the mesh edges alone by ${withoutCurves}`,
    );
    assert.ok(ref.covered > 1500, 'the solid is in view');
    assert.ok(drawn > 300, 'the strokes are drawn');
    assert.ok(curvePx > 40, 'the intersection curves add strokes of their own');
    assert.ok(blind > 100, 'the reference tells the solid from its primitives');
    assert.ok(withoutCurves > 40, 'the reference tells strokes with the intersection curves from strokes without');
    assert.ok(off <= tolerance, `${off} px off`);
  });

  test('a TextureEdges on one primitive of a solid only is refused, naming both shapes and the TextureEdges', () => {
    const tree = new CSGSubtraction(
      new CSGPrimitive([strokes(), new Shape(box({ size: 1 }), { name: 'block' })]),
      new CSGPrimitive([new Shape(box({ size: 0.5 }), { name: 'hole' })]),
    );
    assert.throws(
      () => render([tree]),
      (e: Error) => {
        console.log(`refused: ${e.message}`);
        return (
          e instanceof PassPlanningError &&
          /block/.test(e.message) &&
          /hole/.test(e.message) &&
          /strokes/.test(e.message)
        );
      },
    );
  });
});
