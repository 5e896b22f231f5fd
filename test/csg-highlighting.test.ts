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
import { EdgeEnhancement } from '../src/scene/npr-shading.js';
import { TextureEdges } from '../src/scene/texture-edges.js';
import { Transform } from '../src/scene/transform.js';
import { PassPlanningError } from '../src/techniques/core/pass-planner.js';
import { Renderer } from '../src/renderer.js';
import { faceAxes, faceTexel } from './helpers/combination-checks.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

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

  test("EdgeEnhancement above a CSG tree draws the solid's lines (slot included), as the same EdgeEnhancement on its mesh, within 1 px", () => {
    const lines = () => new EdgeEnhancement({ name: 'lines', color: [1, 0.8, 0], width: 2 });
    const got = render([lines(), slottedBox()]);
    const want = render([lines(), uOfBoxes()]);
    const primitives = render([
      lines(),
      new Shape(box({ size: 1 }), { material: dark }),
      new Group([
        Transform.translate(0, 0.2, 0),
        new Shape(box({ width: 0.4, height: 1, depth: 1.6 }), { material: dark }),
      ]),
    ]);
    save('edge-enhancement', got);
    save('edge-enhancement-reference', want);
    const all = new Uint8Array(size * size).fill(1);
    const yellow = (pixels: Uint8Array) =>
      Uint8Array.from(all, (_, p) =>
        pixels[4 * p]! > 150 && pixels[4 * p + 1]! > 100 && pixels[4 * p + 2]! < 80 ? 1 : 0,
      );
    const gotLines = yellow(got),
      wantLines = yellow(want),
      primitiveLines = yellow(primitives);
    const gotNear = dilated(gotLines, 1),
      wantNear = dilated(wantLines, 1),
      primitiveNear = dilated(primitiveLines, 1);
    let drawn = 0,
      off = 0,
      blind = 0;
    for (let p = 0; p < size * size; p++) {
      drawn += wantLines[p]!;
      if ((wantLines[p] && !gotNear[p]) || (gotLines[p] && !wantNear[p])) off++;
      if ((wantLines[p] && !primitiveNear[p]) || (primitiveLines[p] && !wantNear[p])) blind++;
    }
    const tolerance = Math.ceil(drawn * 0.02);
    console.log(
      `edge enhancement: the mesh's lines ${drawn} px; ${off} line px of either have none of the other within 1 px (tolerance ${tolerance}); the primitives' lines would have ${blind}`,
    );
    assert.ok(drawn > 300, 'the lines are drawn');
    assert.ok(blind > 50, 'the reference tells the solid from its primitives');
    assert.ok(off <= tolerance, `${off} px off`);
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

    // From the side, so the reflection shows beside the solid, not behind it.
    const sideCamera = new PerspectiveCamera({ near: 0.5, far: 30, position: [1.8, 0.9, 2.5], target: [0, 0.3, -1.5] });
    /** The camera reflected about the wall's plane z = -1.5 (normal +z): the mirror's virtual camera. */
    const reflectedCamera = new PerspectiveCamera({
      near: 0.5,
      far: 30,
      position: [1.8, 0.9, -3 - 2.5],
      target: [0, 0.3, -3 + 1.5],
    });
    const flipped = (pixels: Uint8Array) => {
      const out = new Uint8Array(pixels.length);
      for (let y = 0; y < size; y++)
        for (let x = 0; x < size; x++)
          out.set(pixels.subarray(4 * (y * size + size - 1 - x), 4 * (y * size + size - x)), 4 * (y * size + x));
      return out;
    };
    const highlightedSolid = () => [
      new Group([new Silhouette({ name: 'outline', color: [1, 0.8, 0], width: 3 }), slottedBox()]),
    ];
    const renderFrom = (scene: Scene, view: PerspectiveCamera) => {
      const renderer = new Renderer(device);
      try {
        renderer.render(scene, view);
        return { pixels: device.readPixels(), explain: renderer.explain() };
      } finally {
        renderer.dispose();
      }
    };
    /** Where the camera sees the wall's mirror: the wall's pixels of a frame of it alone, less the direct solid and its outline. */
    const mirrorRegion = (direct: Uint8Array) => {
      const wallOnly = renderFrom(
        new Scene(
          [
            new Group([
              Transform.translate(0, 0.5, -1.5),
              new Shape(plane({ width: 4, height: 3 }), { material: { diffuse: [0, 0, 0], emissive: [1, 1, 1] } }),
            ]),
          ],
          { background },
        ),
        sideCamera,
      ).pixels;
      const wall = changed(
        wallOnly,
        new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0)),
        8,
      );
      const inFront = nearBoundary(direct, 1);
      return Uint8Array.from(wall, (v, p) => (v && !direct[p] && !inFront[p] ? 1 : 0));
    };
    const signalPixels = (pixels: Uint8Array, region: Uint8Array) =>
      Uint8Array.from(region, (v, p) =>
        v && pixels[4 * p]! > 200 && pixels[4 * p + 1]! > 150 && pixels[4 * p + 2]! < 80 ? 1 : 0,
      );

    for (const kind of [
      { name: 'a stencil mirror', mirror: () => new PlanarMirror({ technique: 'stencil', brightness: 1 }), extra: 0 },
      { name: 'a texture mirror', mirror: () => new PlanarMirror({ technique: 'texture', brightness: 1 }), extra: 0 },
      // 256 auto mirrors need 9 stencil bits: the target has 8, so every one is drawn as a texture.
      {
        name: 'a planar mirror drawn as a texture for want of stencil bits',
        mirror: () => new PlanarMirror({ brightness: 1 }),
        extra: 255,
      },
    ]) {
      test(`in ${kind.name} the reflection of a highlighted solid is outlined as the solid highlighted and mirrored by hand`, () => {
        const mirror = kind.mirror();
        // Mirrors out of every view: their reflection passes are skipped, but they count for the stencil.
        const others = Array.from({ length: kind.extra }, (_, k) => {
          const m = new PlanarMirror({ brightness: 1 });
          return new Group([
            new Mirrored({ mirror: m }),
            Transform.translate(40 + k, 0, 40),
            m,
            new Shape(plane({ width: 0.1, height: 0.1 }), { material: { diffuse: [0, 0, 0] } }),
          ]);
        });
        const got = renderFrom(
          new Scene([new Mirrored({ mirror }), ...highlightedSolid(), wall(mirror), ...others], { background }),
          sideCamera,
        );
        if (kind.extra > 0) assert.match(got.explain, /auto: the target has 8 stencil bits/);
        const directFrame = renderFrom(new Scene(highlightedSolid(), { background }), sideCamera).pixels;
        const direct = changed(
          directFrame,
          new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0)),
          8,
        );
        const region = mirrorRegion(direct);
        const want = flipped(renderFrom(new Scene(highlightedSolid(), { background }), reflectedCamera).pixels);
        const unoutlined = flipped(renderFrom(new Scene([slottedBox()], { background }), reflectedCamera).pixels);
        save(kind.name.replace(/ /g, '-'), got.pixels);
        save('texture-mirror-reference', want);
        const gotSignal = signalPixels(got.pixels, region);
        const wantSignal = signalPixels(want, region);
        const plainSignal = signalPixels(unoutlined, region);
        // The reflection is resampled from its texture: edges of the outline may move by a pixel.
        const gotNear = dilated(gotSignal, 1),
          wantNear = dilated(wantSignal, 1);
        let mirrorPx = 0,
          outline = 0,
          off = 0,
          blind = 0;
        for (let p = 0; p < size * size; p++) {
          if (!region[p]) continue;
          mirrorPx++;
          outline += wantSignal[p]!;
          if ((wantSignal[p] && !gotNear[p]) || (gotSignal[p] && !wantNear[p])) off++;
          if (wantSignal[p] && !plainSignal[p]) blind++;
        }
        const tolerance = Math.ceil(outline * 0.02);
        console.log(
          `${kind.name}: ${mirrorPx} mirror px, the reflected outline ${outline} px; ${off} outline px of either have none of the other within 1 px (tolerance ${tolerance}); a reflection without the outline would be off by ${blind} px`,
        );
        assert.ok(outline > 100, 'the outline is reflected in view');
        assert.ok(blind > 50, 'the reference tells an outlined reflection from a plain one');
        assert.ok(off <= tolerance, `${off} px off`);
      });
    }

    test('in a texture mirror the reflection of a haloed solid glows as the solid haloed and mirrored by hand', () => {
      const haloed = () => [
        new Group([new Halo({ name: 'glow', color: [1, 0.2, 0.9], width: 6, opacity: 0.8 }), slottedBox()]),
      ];
      const mirror = new PlanarMirror({ technique: 'texture', brightness: 1 });
      const got = renderFrom(
        new Scene([new Mirrored({ mirror }), ...haloed(), wall(mirror)], { background }),
        sideCamera,
      ).pixels;
      const directFrame = renderFrom(new Scene(haloed(), { background }), sideCamera).pixels;
      const direct = changed(
        directFrame,
        new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0)),
        8,
      );
      const region = mirrorRegion(direct);
      const want = flipped(renderFrom(new Scene(haloed(), { background }), reflectedCamera).pixels);
      const plain = flipped(renderFrom(new Scene([slottedBox()], { background }), reflectedCamera).pixels);
      save('texture-mirror-halo', got);
      // The solid's own pixels (dark blue) and a pixel around them are left out: the glow lies outside.
      const solidThere = dilated(
        changed(
          plain,
          new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0)),
          8,
        ),
        1,
      );
      let glowing = 0,
        off = 0,
        blind = 0,
        worst = 0;
      for (let p = 0; p < size * size; p++) {
        if (!region[p] || solidThere[p]) continue;
        if (want[4 * p]! <= 8 && got[4 * p]! <= 8) continue;
        glowing++;
        const d = Math.abs(got[4 * p]! - want[4 * p]!);
        worst = Math.max(worst, d);
        if (d > 24) off++;
        if (Math.abs(plain[4 * p]! - want[4 * p]!) > 24) blind++;
      }
      const tolerance = Math.ceil(glowing * 0.03);
      console.log(
        `texture mirror, Halo: ${glowing} glowing px in the reflection; ${off} differ from the hand-mirrored glow by more than 24/255 in red (worst ${worst}, tolerance ${tolerance}); without the glow ${blind} would`,
      );
      assert.ok(glowing > 150, 'the glow is reflected in view');
      assert.ok(blind > 100, 'the reference tells a glowing reflection from a plain one');
      assert.ok(off <= tolerance, `${off} px off`);
    });

    test('in an environment mirror the reflection of a highlighted solid is outlined as a lookup of its reflected rays in six views of the solid highlighted by hand', () => {
      // Behind the solid, seen past it: the solid faces the ball, and its reflection faces the camera.
      const centre = [0, 0.2, -2.2] as const;
      const ball = (mirror?: EnvironmentMirror) =>
        new Group([
          Transform.translate(...centre),
          ...(mirror ? [mirror] : []),
          new Shape(sphere({ radius: 0.9, widthSegments: 96, heightSegments: 48 }), {
            name: 'ball',
            material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
          }),
        ]);
      const closeUp = new PerspectiveCamera({
        fovY: 0.75,
        near: 0.1,
        far: 30,
        position: [2.4, 0.6, -0.6],
        target: [...centre],
      });
      const chrome = new EnvironmentMirror({ name: 'chrome', size, brightness: 1 });
      const chromeBall = ball(chrome);
      const got = renderFrom(
        new Scene([new Mirrored({ mirror: chrome }), ...highlightedSolid(), chromeBall], { background }),
        closeUp,
      ).pixels;
      save('environment-mirror', got);
      // Six 90° views from the ball's centre of the solid highlighted without the ball.
      const faces = (nodes: () => SceneNode[]) =>
        faceAxes.map(
          ({ forward, up }) =>
            renderFrom(
              new Scene(nodes(), { background }),
              new PerspectiveCamera({
                fovY: Math.PI / 2,
                near: 0.05,
                far: 30,
                position: [...centre],
                target: [centre[0] + forward[0], centre[1] + forward[1], centre[2] + forward[2]],
                up: [...up],
              }),
            ).pixels,
        );
      const dot = (a: readonly number[], b: readonly number[]) => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
      /** The nearest texel along direction `d`. */
      const lookup = (images: readonly Uint8Array[], d: readonly number[]) => {
        const { face, index } = faceTexel(d, size);
        return images[face]!.subarray(4 * index, 4 * index + 4);
      };
      const outlined = faces(highlightedSolid);
      const plain = faces(() => [slottedBox()]);
      const tracer = new ReferenceRayTracer(new Scene([ball()]));
      const seen = tracer.render(closeUp, size, size);
      tracer.dispose();
      const directFrame = renderFrom(new Scene(highlightedSolid(), { background }), closeUp).pixels;
      const direct = dilated(
        changed(
          directFrame,
          new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0)),
          8,
        ),
        1,
      );
      const isBall = Uint8Array.from(seen.hits, (h) => (h ? 1 : 0));
      const region = Uint8Array.from(isBall, (v, p) => (v && !direct[p] && !nearBoundary(isBall, 1)[p] ? 1 : 0));
      const want = new Uint8Array(size * size * 4),
        unoutlined = new Uint8Array(size * size * 4);
      for (let p = 0; p < size * size; p++) {
        const hit = seen.hits[p];
        if (!region[p] || !hit) continue;
        const d = seen.rays.pixel(p % size, Math.floor(p / size)).direction;
        const k = 2 * dot(d, hit.normal);
        const r = [d[0] - k * hit.normal[0], d[1] - k * hit.normal[1], d[2] - k * hit.normal[2]];
        want.set(lookup(outlined, r), 4 * p);
        unoutlined.set(lookup(plain, r), 4 * p);
      }
      save('environment-mirror-reference', want);
      const gotSignal = signalPixels(got, region),
        wantSignal = signalPixels(want, region),
        plainSignal = signalPixels(unoutlined, region);
      // The cube is sampled filtered, the reference at the nearest texel: the outline may move by a pixel.
      const gotNear = dilated(gotSignal, 1),
        wantNear = dilated(wantSignal, 1);
      let ballPx = 0,
        outline = 0,
        off = 0,
        blind = 0;
      for (let p = 0; p < size * size; p++) {
        if (!region[p]) continue;
        ballPx++;
        outline += wantSignal[p]!;
        if ((wantSignal[p] && !gotNear[p]) || (gotSignal[p] && !wantNear[p])) off++;
        if (wantSignal[p] && !plainSignal[p]) blind++;
      }
      const tolerance = Math.ceil(outline * 0.05);
      console.log(
        `environment mirror: ${ballPx} ball px, the reflected outline ${outline} px; ${off} outline px of either have none of the other within 1 px (tolerance ${tolerance}); a reflection without the outline would be off by ${blind} px`,
      );
      assert.ok(outline > 40, 'the outline is reflected in view');
      assert.ok(blind > 30, 'the reference tells an outlined reflection from a plain one');
      assert.ok(off <= tolerance, `${off} px off`);
    });

    const lineKinds = [
      {
        kind: 'EdgeEnhancement',
        title: "an edge-enhanced solid shows the solid's lines",
        make: () => new EdgeEnhancement({ name: 'lines', color: [1, 0.8, 0], width: 2 }),
      },
      {
        kind: 'TextureEdges',
        title: "a solid under TextureEdges shows the solid's strokes",
        make: () => new TextureEdges({ name: 'strokes', stroke: 'solid', color: [1, 0.8, 0], width: 2 }),
      },
    ];
    for (const { kind, title, make } of lineKinds)
      for (const technique of ['stencil', 'texture'] as const)
        test(`in a ${technique} mirror the reflection of ${title}, as the solid drawn and mirrored by hand`, () => {
          const lined = () => [new Group([make(), slottedBox()])];
          const mirror = new PlanarMirror({ technique, brightness: 1 });
          const got = renderFrom(
            new Scene([new Mirrored({ mirror }), ...lined(), wall(mirror)], { background }),
            sideCamera,
          ).pixels;
          const directFrame = renderFrom(new Scene(lined(), { background }), sideCamera).pixels;
          const direct = changed(
            directFrame,
            new Uint8Array(size * size * 4).map((_, k) => (k % 4 === 3 ? 255 : 0)),
            8,
          );
          const region = mirrorRegion(direct);
          const want = flipped(renderFrom(new Scene(lined(), { background }), reflectedCamera).pixels);
          const plain = flipped(renderFrom(new Scene([slottedBox()], { background }), reflectedCamera).pixels);
          save(`${technique}-mirror-${kind}`, got);
          save(`${technique}-mirror-${kind}-reference`, want);
          const gotLines = signalPixels(got, region),
            wantLines = signalPixels(want, region),
            plainLines = signalPixels(plain, region);
          const gotNear = dilated(gotLines, 1),
            wantNear = dilated(wantLines, 1);
          let drawn = 0,
            off = 0,
            blind = 0;
          for (let p = 0; p < size * size; p++) {
            if (!region[p]) continue;
            drawn += wantLines[p]!;
            if ((wantLines[p] && !gotNear[p]) || (gotLines[p] && !wantNear[p])) off++;
            if (wantLines[p] && !plainLines[p]) blind++;
          }
          const tolerance = Math.ceil(drawn * 0.02);
          console.log(
            `${technique} mirror, ${kind}: the reflected lines ${drawn} px; ${off} line px of either have none of the other within 1 px (tolerance ${tolerance}); a reflection without lines would be off by ${blind}`,
          );
          assert.ok(drawn > 100, 'the lines are reflected in view');
          assert.ok(blind > 50, 'the reference tells lines from none');
          assert.ok(off <= tolerance, `${off} px off`);
        });
  });
});
