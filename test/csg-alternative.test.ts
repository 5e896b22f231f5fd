/**
 * A CSG solid under an Alternative: its front layer — the solid's nearest surface,
 * carved parts included — is blended over the opaque scene with the alternative's
 * alpha. The reference is the blend, in linear light, of the same frame with the solid
 * opaque and without it (what the alternative's front layer means). Every figure a test
 * asserts on is printed.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Alternative } from '../src/scene/alternative.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';

const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const camera = new PerspectiveCamera({ near: 1, far: 20, position: [0.9, 1.1, 2.2], target: [0, 0, 0] });
const background = [0, 0, 0, 1] as const;
const unlit = (emissive: [number, number, number]) => ({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive }) as const;

/** A unit box with a 0.4-wide slot cut through it from its top down to 0.2 above its bottom; the parts in two colours. */
function slottedBox(): CSGSubtraction {
  return new CSGSubtraction(
    new CSGPrimitive([new Shape(box({ size: 1 }), { name: 'block', material: unlit([0.9, 0.5, 0.1]) })]),
    new CSGPrimitive([
      Transform.translate(0, 0.2, 0),
      new Shape(box({ width: 0.4, height: 1, depth: 1.6 }), { name: 'slot', material: unlit([0.2, 0.8, 0.3]) }),
    ]),
    { name: 'slotted box' },
  );
}

/** The primitives of the solid as plain shapes. */
const primitives = () => [
  new Shape(box({ size: 1 }), { material: unlit([0.9, 0.5, 0.1]) }),
  new Group([
    Transform.translate(0, 0.2, 0),
    new Shape(box({ width: 0.4, height: 1, depth: 1.6 }), { material: unlit([0.2, 0.8, 0.3]) }),
  ]),
];

/** A wall behind the solid, and a post in front of part of it: the opaque scene the front layer is blended over. */
const opaqueScene = () => [
  new Group([
    Transform.translate(0, 0, -1.2),
    new Shape(plane({ width: 6, height: 6 }), { name: 'wall', material: unlit([0.1, 0.2, 0.7]) }),
  ]),
  new Group([
    Transform.translate(0.55, 0, 0.9),
    new Shape(box({ width: 0.12, height: 2, depth: 0.12 }), { name: 'post', material: unlit([0.7, 0.7, 0.7]) }),
  ]),
];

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
  writePng(join(outputDir, `csg-alternative-${name}.png`), { width: size, height: size, data: p });

/** Per pixel: the blend, in linear light, of `front` over `behind` with `alpha`. */
const blend = (front: Uint8Array, behind: Uint8Array, alpha: number) =>
  Uint8Array.from(front, (v, k) =>
    k % 4 === 3
      ? 255
      : Math.round(255 * linearToSrgb(alpha * srgbToLinear(v / 255) + (1 - alpha) * srgbToLinear(behind[k]! / 255))),
  );

/** Pixels within 1 px of a change between `a` and `b` (the solid's outline, where rasterisers may differ). */
function outlineBand(a: Uint8Array, b: Uint8Array): Uint8Array {
  const changed = Uint8Array.from({ length: size * size }, (_, p) =>
    [0, 1, 2].some((c) => Math.abs(a[4 * p + c]! - b[4 * p + c]!) > 8) ? 1 : 0,
  );
  const out = new Uint8Array(size * size);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      const v = changed[j * size + i];
      const edge =
        (i + 1 < size && changed[j * size + i + 1] !== v) || (j + 1 < size && changed[(j + 1) * size + i] !== v);
      if (!edge) continue;
      for (let y = Math.max(0, j - 1); y <= Math.min(size - 1, j + 2); y++)
        for (let x = Math.max(0, i - 1); x <= Math.min(size - 1, i + 2); x++) out[y * size + x] = 1;
    }
  return out;
}

describe('a CSG solid under an Alternative', () => {
  test("blends the solid's front layer (slot included) over the opaque scene with the alternative's alpha, as the blend of the frames with the solid opaque and without it", () => {
    const alpha = 0.4;
    const design = () => new Alternative({ name: 'design', id: 'design', alpha });
    const got = render([...opaqueScene(), new Group([design(), slottedBox()])]);
    const opaque = render([...opaqueScene(), slottedBox()]);
    const without = render(opaqueScene());
    const want = blend(opaque, without, alpha);
    // The primitives under the Alternative: what a solid-blind front layer shows.
    const blindFrame = render([...opaqueScene(), new Group([design(), ...primitives()])]);
    save('got', got);
    save('reference', want);
    save('primitives', blindFrame);
    const band = outlineBand(opaque, without);
    let solid = 0,
      off = 0,
      worst = 0,
      blind = 0;
    for (let p = 0; p < size * size; p++) {
      if (band[p]) continue;
      const inSolid = [0, 1, 2].some((c) => Math.abs(opaque[4 * p + c]! - without[4 * p + c]!) > 8);
      let d = 0,
        b = 0;
      for (let c = 0; c < 3; c++) {
        d = Math.max(d, Math.abs(got[4 * p + c]! - want[4 * p + c]!));
        b = Math.max(b, Math.abs(blindFrame[4 * p + c]! - want[4 * p + c]!));
      }
      if (inSolid) solid++;
      worst = Math.max(worst, d);
      if (d > 4) off++;
      if (b > 4) blind++;
    }
    const tolerance = Math.ceil(solid * 0.01);
    console.log(
      `solid ${solid} px (outside the 1-px outline band); ${off} px of the frame differ from the blend by more than 4/255 (worst ${worst}, tolerance ${tolerance}); the primitives under the Alternative would differ in ${blind} px`,
    );
    assert.ok(solid > 1500, 'the solid is in view');
    assert.ok(blind > 200, 'the reference tells the solid from its primitives');
    assert.ok(off <= tolerance, `${off} px off`);
  });

  test('an Alternative on one primitive of a solid only is refused, naming both shapes and the Alternative', () => {
    const tree = new CSGSubtraction(
      new CSGPrimitive([
        new Alternative({ name: 'half design', id: 'half' }),
        new Shape(box({ size: 1 }), { name: 'block' }),
      ]),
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
          /half design/.test(e.message)
        );
      },
    );
  });

  test('a Mirrored solid under an Alternative is refused, naming the solid, the Alternative and the Mirrored, with the reason', () => {
    const mirror = new PlanarMirror({ name: 'wall mirror' });
    assert.throws(
      () =>
        render([
          new Mirrored({ name: 'seen in the mirror', mirror }),
          new Group([new Alternative({ name: 'design', id: 'design' }), slottedBox()]),
          new Group([Transform.translate(0, 0, -1.5), mirror, new Shape(plane({ width: 3, height: 3 }))]),
        ]),
      (e: Error) => {
        console.log(`refused: ${e.message}`);
        return (
          e instanceof PassPlanningError &&
          /slotted box/.test(e.message) &&
          /design/.test(e.message) &&
          /seen in the mirror/.test(e.message)
        );
      },
    );
  });
});
