/**
 * A shape under a Halo glows in its reflection too (§5.3, §6.3.5, Abb. 28), in every
 * kind of mirror. A planar mirror of brightness 1 shows what the reflected camera sees,
 * so the reference is the scene without the mirror, halo included, drawn from the camera
 * reflected about the mirror's plane and mirrored left to right: the mirror's pixels
 * must equal it, glow and all. A cube face has no such single reference view: there the
 * glow must add its colour to the ball's pixels around the reflected box.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Halo } from '../src/scene/halo.js';
import { Material } from '../src/scene/material.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { differing, mirroredLeftToRight, regionOf } from './helpers/reflection-reference.js';

const size = 192;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const dir = join(outputDir, 'reflected-halo');
const glow = [1, 0.85, 0.1] as const;
const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 40, position: [1.2, 2.2, 5], target: [0, 0.8, 0] });
/** The camera reflected about the mirror plane z = −1.5. */
const reflectedCamera = new PerspectiveCamera({
  fovY: 0.8,
  near: 0.1,
  far: 40,
  position: [1.2, 2.2, -8],
  target: [0, 0.8, -3],
});
/** A channel may differ by this much (of 255) before a mirror pixel counts as different. */
const CHANNEL_TOLERANCE = 8;
/** At most this fraction of the mirror's pixels may differ from the reference. */
const MAX_MISMATCH = 0.005;

const flat = (c: readonly [number, number, number]) =>
  new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [...c] });

function haloedBox(withHalo: boolean): SceneNode {
  return new Group([
    Transform.translate(-0.4, 0.7, 0.2),
    Transform.rotate(0.6, [0, 1, 0]),
    ...(withHalo ? [new Halo({ color: [...glow], width: 10, opacity: 0.8 })] : []),
    new Shape(box({ size: 0.9 }), { name: 'box', attributes: [flat([0.8, 0.3, 0.1])] }),
  ]);
}

const floor = (): SceneNode =>
  new Group([
    Transform.rotate(-Math.PI / 2, [1, 0, 0]),
    new Shape(plane({ width: 6, height: 2.9 }), { name: 'floor', attributes: [flat([0.3, 0.3, 0.35])] }),
  ]);

function render(scene: Scene, view: PerspectiveCamera): { pixels: Uint8Array; explain: string } {
  const renderer = new Renderer(device);
  renderer.render(scene, view);
  const pixels = device.readPixels();
  const explain = renderer.explain();
  renderer.dispose();
  return { pixels, explain };
}

const mirrored = (pixels: Uint8Array) => mirroredLeftToRight(pixels, size);
const seenRegion = (s: Scene, view: PerspectiveCamera, name: string) => regionOf(s, view, name, size);
const differ = (a: Uint8Array, b: Uint8Array, inside: Uint8Array) => differing(a, b, inside, CHANNEL_TOLERANCE);

describe('Halo in reflections', () => {
  const plain = (withHalo: boolean) => new Scene([haloedBox(withHalo), floor()], { background: [0, 0, 0, 1] });
  const reference = mirrored(render(plain(true), reflectedCamera).pixels);
  const withoutGlow = mirrored(render(plain(false), reflectedCamera).pixels);
  writePng(join(dir, 'reference.png'), { width: size, height: size, data: reference });
  // The camera's own halo is laid over the frame, the mirror included: those pixels are the direct view's, not the reflection's.
  const directGlow = (() => {
    const a = render(plain(true), camera).pixels,
      b = render(plain(false), camera).pixels;
    return new Uint8Array(size * size).map((_, p) => {
      let d = 0;
      for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a[4 * p + c]! - b[4 * p + c]!));
      return d > 0 ? 1 : 0;
    });
  })();

  for (const technique of ['stencil', 'texture'] as const) {
    test(`${technique} mirror: the reflection glows as the reflected view does`, () => {
      const mirror = new PlanarMirror({ brightness: 1, technique });
      const scene = new Scene(
        [
          new Mirrored({ mirror }),
          haloedBox(true),
          floor(),
          new Group([
            Transform.translate(0, 1.2, -1.5),
            mirror,
            new Shape(plane({ width: 5, height: 3 }), { name: 'mirror', attributes: [flat([0, 0, 0])] }),
          ]),
        ],
        { background: [0, 0, 0, 1] },
      );
      const region = seenRegion(scene, camera, 'mirror').map((v, p) => (directGlow[p] ? 0 : v));
      const { pixels, explain } = render(scene, camera);
      writePng(join(dir, `${technique}.png`), { width: size, height: size, data: pixels });
      const { pixels: mirrorPixels, off, worst } = differ(pixels, reference, region);
      const glowing = differ(reference, withoutGlow, region).off;
      console.log(
        `${technique} mirror: ${off} of ${mirrorPixels} mirror px differ from the reflected view by more than ${CHANNEL_TOLERANCE}/255 (worst ${worst}/255; tolerance ${MAX_MISMATCH * 100} %); the glow covers ${glowing} mirror px of the reference`,
      );
      assert.match(
        explain,
        technique === 'stencil' ? /halo:composite:Shape "mirror"/ : /mirror-texture:[^\n]*HaloTechnique/,
      );
      assert.ok(glowing > 300, 'the reflected glow covers too little of the mirror to prove anything');
      assert.ok(
        off <= mirrorPixels * MAX_MISMATCH,
        `${off} of ${mirrorPixels} mirror px differ from the reflected view`,
      );
    });
  }

  test('environment mirror: the reflected box glows in the ball', () => {
    const view = new PerspectiveCamera({
      fovY: 0.6,
      near: 0.1,
      far: 40,
      position: [3.2, 1.4, 3.2],
      target: [0.9, 0.8, 0.2],
    });
    const make = (withHalo: boolean, mirrored: boolean) => {
      const chrome = new EnvironmentMirror({ brightness: 1, size: 256 });
      return new Scene(
        [
          ...(mirrored ? [new Mirrored({ mirror: chrome })] : []),
          new Group([
            Transform.translate(-0.2, 0.7, 0.2),
            ...(withHalo ? [new Halo({ color: [...glow], width: 10, opacity: 0.8 })] : []),
            new Shape(box({ size: 0.9 }), { name: 'box', attributes: [flat([0.8, 0.3, 0.1])] }),
          ]),
          new Group([
            Transform.translate(1.2, 0.8, 0.2),
            chrome,
            new Shape(sphere({ radius: 0.9, widthSegments: 64, heightSegments: 32 }), {
              name: 'chrome',
              attributes: [flat([0, 0, 0])],
            }),
          ]),
        ],
        { background: [0, 0, 0, 1] },
      );
    };
    const region = seenRegion(make(true, true), view, 'chrome');
    const glowing = render(make(true, true), view);
    const plainBall = render(make(false, true), view).pixels;
    // The camera's own halo can reach over the ball: the box not Mirrored keeps it and shows no reflection.
    const directOnly = render(make(true, false), view).pixels;
    const directOnlyPlain = render(make(false, false), view).pixels;
    writePng(join(dir, 'environment.png'), { width: size, height: size, data: glowing.pixels });
    // Ball pixels the glow changes in the reflection, beyond what the direct halo changes there.
    const reflectedGlow = region.map((inside, p) => {
      if (!inside) return 0;
      let reflectedChange = 0,
        directChange = 0;
      for (let c = 0; c < 3; c++) {
        reflectedChange = Math.max(reflectedChange, Math.abs(glowing.pixels[4 * p + c]! - plainBall[4 * p + c]!));
        directChange = Math.max(directChange, Math.abs(directOnly[4 * p + c]! - directOnlyPlain[4 * p + c]!));
      }
      // Glow is yellow: red and green up, blue barely.
      const yellower = glowing.pixels[4 * p]! > plainBall[4 * p]! && glowing.pixels[4 * p + 1]! > plainBall[4 * p + 1]!;
      return reflectedChange > CHANNEL_TOLERANCE && directChange <= CHANNEL_TOLERANCE && yellower ? 1 : 0;
    });
    const count = reflectedGlow.reduce((n, v) => n + v, 0);
    console.log(
      `environment mirror: the reflected glow turns ${count} ball px yellower (by more than ${CHANNEL_TOLERANCE}/255)`,
    );
    assert.match(glowing.explain, /environment-map:[^\n]*HaloTechnique/);
    assert.ok(count > 40, `the reflected glow changes only ${count} ball px`);
  });
});
