/**
 * Highlighting of CSG solids: a Silhouette or Halo above a CSG tree outlines the
 * solid's visible surface, not its primitives. The reference is the same highlight
 * around a plain mesh of the resulting solid: a box with a slot cut through it is the
 * U of three boxes. Every figure a test asserts on is printed.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { CSGPrimitive, CSGSubtraction } from '../src/scene/csg.js';
import { srgbToLinear } from '../src/scene/color.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Group } from '../src/scene/group.js';
import { Halo } from '../src/scene/halo.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Silhouette } from '../src/scene/silhouette.js';
import { TextureEdges } from '../src/scene/texture-edges.js';
import { Alternative } from '../src/scene/alternative.js';
import { Transform } from '../src/scene/transform.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';

const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const camera = new PerspectiveCamera({ near: 1, far: 20, position: [0.5, 0.8, 2.3], target: [0, 0, 0] });
/** Unlit: the solid is the same flat colour however it is drawn. */
const dark = { diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [0, 0, 0.3] } as const;
const background = [0, 0, 0, 1] as const;

/** A unit box with a 0.4-wide slot cut through it from its top down to 0.2 above its bottom, as CSG. */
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

/** The same solid as a mesh: the U of a floor and two posts. */
function uOfBoxes(): Group {
  const part = (name: string, x: number, y: number, width: number, height: number) =>
    new Group([Transform.translate(x, y, 0), new Shape(box({ width, height, depth: 1 }), { name, material: dark })]);
  return new Group([
    part('floor', 0, -0.4, 1, 0.2),
    part('left post', -0.35, 0.1, 0.3, 0.8),
    part('right post', 0.35, 0.1, 0.3, 0.8),
  ]);
}

function render(nodes: readonly SceneNode[]): Uint8Array {
  const renderer = new Renderer(device);
  renderer.render(new Scene([...nodes], { background }), camera);
  return device.readPixels();
}

const save = (name: string, p: Uint8Array) =>
  writePng(join(outputDir, `csg-highlighting-${name}.png`), { width: size, height: size, data: p });

/** Per pixel: whether it differs from `base` by more than `threshold` in a channel. */
function changed(a: Uint8Array, base: Uint8Array, threshold: number): Uint8Array {
  const out = new Uint8Array(size * size);
  for (let p = 0; p < size * size; p++)
    for (let c = 0; c < 3; c++) if (Math.abs(a[4 * p + c]! - base[4 * p + c]!) > threshold) out[p] = 1;
  return out;
}

/** Pixels of `mask` within `r` px (Chebyshev) of a pixel where `mask` changes. */
function nearBoundary(mask: Uint8Array, r: number): Uint8Array {
  const out = new Uint8Array(size * size);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      const v = mask[j * size + i];
      const edge = (i + 1 < size && mask[j * size + i + 1] !== v) || (j + 1 < size && mask[(j + 1) * size + i] !== v);
      if (!edge) continue;
      for (let y = Math.max(0, j - r); y <= Math.min(size - 1, j + 1 + r); y++)
        for (let x = Math.max(0, i - r); x <= Math.min(size - 1, i + 1 + r); x++) out[y * size + x] = 1;
    }
  return out;
}

describe('CSG solids highlighted', () => {
  const plainCSG = render([slottedBox()]);
  const plainMesh = render([uOfBoxes()]);
  // The solid's own pixels: where it is drawn at all, against the background.
  const solid = changed(
    plainMesh,
    new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0)),
    8,
  );

  test('without a highlight the slotted box and the U of boxes cover the same pixels (the reference is fair)', () => {
    const csgSolid = changed(
      plainCSG,
      new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0)),
      8,
    );
    const band = nearBoundary(solid, 0);
    let off = 0,
      count = 0;
    for (let p = 0; p < size * size; p++) {
      count += solid[p]!;
      if (!band[p] && solid[p] !== csgSolid[p]) off++;
    }
    console.log(`solid: ${count} px; CSG vs mesh coverage off ${off} px away from the outline (tolerance 0)`);
    assert.ok(count > 1500, 'the solid is in view');
    assert.equal(off, 0);
  });

  test('a Silhouette above a CSG tree outlines the solid (slot included), as the same Silhouette around its mesh, within 1 px', () => {
    const silhouette = () => new Silhouette({ color: [0.1, 1, 0.2], width: 3 });
    const got = render([silhouette(), slottedBox()]);
    const want = render([silhouette(), uOfBoxes()]);
    // The primitives outlined as plain shapes: what a solid-blind outline draws.
    const primitives = render([
      silhouette(),
      new Shape(box({ size: 1 }), { material: dark }),
      new Group([
        Transform.translate(0, 0.2, 0),
        new Shape(box({ width: 0.4, height: 1, depth: 1.6 }), { material: dark }),
      ]),
    ]);
    save('silhouette', got);
    save('silhouette-reference', want);
    const gotBand = changed(got, plainCSG, 24);
    const wantBand = changed(want, plainMesh, 24);
    const primitiveBand = changed(primitives, plainMesh, 24);
    // Within 1 px: the mesh's band is widened along smoothed normals, the solid's by a disk search.
    const loose = nearBoundary(wantBand, 1);
    let band = 0,
      off = 0,
      blind = 0;
    for (let p = 0; p < size * size; p++) {
      band += wantBand[p]!;
      if (loose[p]) continue;
      if (gotBand[p] !== wantBand[p]) off++;
      if (primitiveBand[p] !== wantBand[p]) blind++;
    }
    console.log(
      `silhouette band ${band} px; solid outline off the mesh's by ${off} px beyond 1 px of its edges (tolerance ${Math.ceil(band * 0.01)}); the primitives' outline would be off by ${blind} px`,
    );
    assert.ok(band > 300, 'the outline is drawn');
    assert.ok(blind > 50, 'the reference tells the solid from its primitives');
    assert.ok(off <= Math.ceil(band * 0.01));
  });

  test("a Halo above a CSG tree glows as (1 - d/w)^2 with the distance d from the solid, as computed from the mesh's pixels: alpha within 0.06 outside 1 px of the outline", () => {
    const width = 8,
      opacity = 0.8,
      colour = [1, 0.2, 0.9] as const;
    const halo = () => new Halo({ color: [...colour], width, opacity });
    const got = render([halo(), slottedBox()]);
    const mesh = render([halo(), uOfBoxes()]);
    save('halo', got);
    save('halo-mesh', mesh);
    const covered: [number, number][] = [];
    for (let p = 0; p < size * size; p++) if (solid[p]) covered.push([p % size, Math.floor(p / size)]);
    const skip = nearBoundary(solid, 1);
    let glowing = 0,
      off = 0,
      worst = 0,
      sum = 0,
      meshOff = 0;
    for (let p = 0; p < size * size; p++) {
      if (skip[p] || solid[p]) continue;
      const i = p % size,
        j = Math.floor(p / size);
      let d = Infinity;
      for (const [x, y] of covered) d = Math.min(d, Math.hypot(x - i, y - j));
      // Pixel centres of the solid lie half a pixel inside its outline; over a black background.
      const t = Math.max(d - 0.5, 0) / width;
      const alpha = t < 1 ? opacity * (1 - t) ** 2 : 0;
      if (alpha === 0 && got[4 * p]! === 0 && mesh[4 * p]! === 0) continue;
      glowing++;
      // The red channel of the colour is 1: in linear light it is the glow's alpha.
      const e = Math.abs(srgbToLinear(got[4 * p]! / 255) - alpha);
      worst = Math.max(worst, e);
      sum += e;
      if (e > 0.06) off++;
      if (Math.abs(srgbToLinear(mesh[4 * p]! / 255) - alpha) > 0.06) meshOff++;
    }
    console.log(
      `halo: ${glowing} glowing px compared; alpha error mean ${(sum / glowing).toFixed(4)}, worst ${worst.toFixed(4)}, ${off} px above 0.06 (tolerance ${Math.ceil(glowing * 0.01)}); the same Halo around the mesh: ${meshOff} px above 0.06 (its edge quads reach along the edges past the corners)`,
    );
    assert.ok(glowing > 800, 'the glow is drawn');
    assert.ok(sum / glowing < 0.02, 'the fall-off follows the distance from the solid');
    assert.ok(off <= Math.ceil(glowing * 0.01));
  });

  test('a Silhouette on one primitive of a solid only is refused, naming both shapes and the Silhouette', () => {
    const tree = new CSGSubtraction(
      new CSGPrimitive([new Silhouette({ name: 'half outline' }), new Shape(box({ size: 1 }), { name: 'block' })]),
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
          /half outline/.test(e.message)
        );
      },
    );
  });

  test('TextureEdges and Alternative on a CSG solid are refused, naming the solid and the attribute, with the reason', () => {
    for (const attribute of [
      new TextureEdges({ name: 'strokes', stroke: 'ink' }),
      new Alternative({ name: 'design', id: 'design' }),
    ]) {
      assert.throws(
        () => render([attribute, slottedBox()]),
        (e: Error) => {
          console.log(`refused: ${e.message}`);
          return (
            e instanceof PassPlanningError && /slotted box/.test(e.message) && e.message.includes(attribute.label())
          );
        },
      );
    }
  });

  describe('a highlighted solid in mirrors', () => {
    const mirrorCamera = new PerspectiveCamera({
      near: 0.5,
      far: 30,
      position: [0.6, 0.9, 3.2],
      target: [0, 0.3, -0.5],
    });
    const wall = (mirror: PlanarMirror) =>
      new Group([
        Transform.translate(0, 0.5, -1.5),
        mirror,
        new Shape(plane({ width: 4, height: 3 }), { name: 'wall mirror', material: { diffuse: [0, 0, 0] } }),
      ]);
    const sceneWith = (mirror: PlanarMirror, mirrored: boolean, outlined: boolean) =>
      new Scene(
        [
          ...(mirrored ? [new Mirrored({ mirror })] : []),
          new Group([
            ...(outlined ? [new Silhouette({ name: 'outline', color: [1, 0.8, 0], width: 3 })] : []),
            slottedBox(),
          ]),
          wall(mirror),
        ],
        { background },
      );

    test('in a stencil mirror the reflection is outlined too', () => {
      const frame = (mirrored: boolean, outlined: boolean) => {
        const renderer = new Renderer(device);
        renderer.render(
          sceneWith(new PlanarMirror({ technique: 'stencil', brightness: 1 }), mirrored, outlined),
          mirrorCamera,
        );
        const pixels = device.readPixels();
        renderer.dispose();
        return pixels;
      };
      const direct = changed(frame(false, true), frame(false, false), 24);
      const withReflection = changed(frame(true, true), frame(true, false), 24);
      let reflected = 0;
      for (let p = 0; p < size * size; p++) if (withReflection[p] && !direct[p]) reflected++;
      console.log(
        `stencil mirror: the outline adds ${reflected} px to the reflection (beyond the camera view's own outline)`,
      );
      assert.ok(reflected >= 40, `the reflected solid gains only ${reflected} outline px`);
    });

    for (const kind of ['texture mirror', 'environment mirror'] as const) {
      test(`in ${kind === 'texture mirror' ? 'a' : 'an'} ${kind} it is refused, naming the Silhouette and the mirror (the outline would be missing there)`, () => {
        const scene =
          kind === 'texture mirror'
            ? sceneWith(new PlanarMirror({ name: 'glass wall', technique: 'texture' }), true, true)
            : (() => {
                const chrome = new EnvironmentMirror({ name: 'chrome', size: 64 });
                return new Scene(
                  [
                    new Mirrored({ mirror: chrome }),
                    new Group([new Silhouette({ name: 'outline' }), slottedBox()]),
                    new Group([
                      Transform.translate(1.5, 0, 0),
                      chrome,
                      new Shape(sphere({ radius: 0.5 }), { name: 'ball' }),
                    ]),
                  ],
                  { background },
                );
              })();
        const renderer = new Renderer(device);
        try {
          assert.throws(
            () => renderer.render(scene, mirrorCamera),
            (error: unknown) => {
              assert.ok(error instanceof PassPlanningError);
              console.log(`refused: ${error.message}`);
              assert.match(
                error.message,
                /Silhouette "outline" and (PlanarMirror "glass wall"|EnvironmentMirror "chrome") cannot share the CSG solid/,
              );
              return true;
            },
          );
        } finally {
          renderer.dispose();
        }
      });
    }
  });
});
