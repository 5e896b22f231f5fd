/**
 * TextureEdges on CSG solids: the solid's visible edges are stroked — its primitives'
 * own mesh edges where the solid's visible surface passes through them, and the curves
 * where one primitive cuts another (which no mesh holds). The reference computes the
 * same strokes on the CPU from the ray-traced CSG id and depth image of the tree
 * (test/helpers/solid-strokes.ts). Every figure a test asserts on is printed.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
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
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { solidStrokes } from './helpers/solid-strokes.js';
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
  const tracer = new ReferenceRayTracer(new Scene([slottedBox()]));
  const instances = tracer.triangles.instances;
  const idOf = (name: string) => instances.findIndex((i) => i.shape.name === name);
  const image = csgVisibility(tracer, camera, size, size, {
    operation: 'subtraction',
    operands: [{ instance: idOf('block') }, { instance: idOf('slot') }],
  });
  tracer.dispose();
  const primitives = instances.map((i) => ({ mesh: i.shape.geometry, worldMatrix: i.worldMatrix }));
  return {
    ...solidStrokes(image, primitives, camera, size, { width, stroke: 'solid' }),
    covered: image.ids.filter((id) => id >= 0).length,
  };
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
