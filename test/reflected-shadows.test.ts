/**
 * Shadows inside reflections (§3.8.1: photorealistic effects combine). A planar
 * mirror of brightness 1 shows the scene as the reflected camera sees it, so the
 * reference for what a mirror shows is the same scene without the mirror drawn from
 * the camera reflected about the mirror's plane, mirrored left to right. Where the
 * reflected view shows a shadow, the mirror must show it, whichever way the light's
 * shadow is applied: looked up in the shading passes (merged, the default) or added
 * by a light pass of its own (`mergeShadowLookups: false`, or past the merge limit).
 * The reference view's shadows are checked against the ray-traced shadow mask first.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Bumpmap } from '../src/scene/surface-shading.js';
import { Texture } from '../src/scene/texture.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { differing, mirroredLeftToRight, regionOf } from './helpers/reflection-reference.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';
import { shadowMask } from './reference/shadow-mask.js';

const size = 192;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const dir = join(outputDir, 'reflected-shadows');
const background = [0.05, 0.05, 0.08, 1] as const;
const sunDirection = [0.8, -0.7, -0.6] as const;
const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2, 1.8, 6], target: [0, 1, -1] });
/** The camera reflected about the mirror plane z = −2 (its up, y, lies in the plane). */
const reflectedCamera = new PerspectiveCamera({
  fovY: 0.8,
  near: 0.1,
  far: 50,
  position: [2, 1.8, -10],
  target: [0, 1, -3],
});
/** A channel may differ by this much (of 255) before a mirror pixel counts as different. */
const CHANNEL_TOLERANCE = 8;
/** At most this fraction of the mirror's pixels may differ from the reference. */
const MAX_MISMATCH = 0.005;

/**
 * A box on a floor lit from above the camera: its shadow falls on the floor between it
 * and the mirror, which only the mirror shows. The mirror stands outside the shadow
 * roles, so the scene without it casts the same shadows.
 */
/** Tilted stripes: a bumped surface's shading depends on its tangent frame, which a reflected view mirrors. */
const stripes = (() => {
  const n = 16;
  const data = new Uint8Array(n * n * 4);
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) data.set(i % 4 < 2 ? [200, 150, 200, 255] : [70, 110, 220, 255], 4 * (j * n + i));
  return new Texture({ width: n, height: n, data }, { colorSpace: 'linear', filter: 'nearest', mipmaps: false });
})();

function scene(mirror: PlanarMirror | EnvironmentMirror | null, shadows = true, bumped = false): Scene {
  const sun = new DirectionalLight({ name: 'sun', direction: [...sunDirection], shadow: { technique: 'shadow-map' } });
  const nodes: SceneNode[] = [
    ...(mirror ? [new Mirrored({ mirror })] : []),
    new AmbientLight({ intensity: 0.2 }),
    sun,
    new Group([
      ...(shadows ? [new Shadowed({ light: sun }), new ShadowCasting({ light: sun })] : []),
      ...(bumped ? [new Bumpmap({ normalMap: stripes })] : []),
      new Group([
        Transform.translate(-0.2, 0.6, -0.6),
        Transform.rotate(0.4, [0, 1, 0]),
        new Shape(box({ size: 1 }), { name: 'box', material: { diffuse: [0.9, 0.4, 0.2] } }),
      ]),
      new Group([
        Transform.rotate(-Math.PI / 2, [1, 0, 0]),
        new Shape(plane({ width: 4, height: 3.9 }), { name: 'floor' }),
      ]),
    ]),
  ];
  if (mirror instanceof PlanarMirror) {
    nodes.push(
      new Group([
        Transform.translate(0, 1.5, -2),
        mirror,
        new Shape(plane({ width: 6, height: 3 }), {
          name: 'mirror',
          material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
        }),
      ]),
    );
  } else if (mirror) {
    nodes.push(
      new Group([
        Transform.translate(1.3, 0.5, 0.5),
        mirror,
        new Shape(sphere({ radius: 0.5, widthSegments: 48, heightSegments: 24 }), {
          name: 'chrome',
          material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
        }),
      ]),
    );
  }
  return new Scene(nodes, { background: [...background] });
}

function render(s: Scene, view: PerspectiveCamera, merge: boolean): Uint8Array {
  const renderer = new Renderer(device, { mergeShadowLookups: merge });
  renderer.render(s, view);
  const pixels = device.readPixels();
  renderer.dispose();
  return pixels;
}

const mirrored = (pixels: Uint8Array) => mirroredLeftToRight(pixels, size);
const seenRegion = (s: Scene, view: PerspectiveCamera, name: string) => regionOf(s, view, name, size);
const differ = (a: Uint8Array, b: Uint8Array, inside: Uint8Array) => differing(a, b, inside, CHANNEL_TOLERANCE);

describe('shadows in reflected views', () => {
  // The reference itself: the reflected camera's view of the scene without a mirror has the ray-traced shadows.
  const plain = scene(null);
  const reference = mirrored(render(plain, reflectedCamera, true));
  const bumpedReference = mirrored(render(scene(null, true, true), reflectedCamera, true));
  const shadowed = (() => {
    const tracer = new ReferenceRayTracer(plain);
    const image = tracer.render(reflectedCamera, size, size);
    const mask = shadowMask(
      tracer,
      image,
      { direction: [...sunDirection] },
      { casts: () => true, receives: () => true },
    );
    tracer.dispose();
    return mirrored(
      Uint8Array.from(mask, (v) => v * 255).reduce(
        (o, v, p) => o.fill(v, 4 * p, 4 * p + 4),
        new Uint8Array(4 * size * size),
      ),
    );
  })();

  for (const technique of ['stencil', 'texture'] as const) {
    for (const merge of [true, false]) {
      for (const bumped of [false, true]) {
        const how = merge ? 'merged into the shading (default)' : 'added by a light pass (mergeShadowLookups: false)';
        const what = bumped ? ', bump-mapped shapes' : '';
        test(`${technique} mirror, shadow ${how}${what}: the mirror shows the reflected view's shadows`, () => {
          const mirror = new PlanarMirror({ brightness: 1, technique });
          const s = scene(mirror, true, bumped);
          const region = seenRegion(s, camera, 'mirror');
          const got = render(s, camera, merge);
          const name = `${technique}-${merge ? 'merged' : 'light-pass'}${bumped ? '-bumped' : ''}`;
          const want = bumped ? bumpedReference : reference;
          writePng(join(dir, `${name}.png`), { width: size, height: size, data: got });
          writePng(join(dir, `reference${bumped ? '-bumped' : ''}.png`), { width: size, height: size, data: want });
          const { pixels, off, worst } = differ(got, want, region);
          let inShadow = 0;
          for (let p = 0; p < size * size; p++) if (region[p] && shadowed[4 * p]) inShadow++;
          console.log(
            `${name}: ${off} of ${pixels} mirror px differ from the reflected view by more than ${CHANNEL_TOLERANCE}/255 (worst ${worst}/255; tolerance ${MAX_MISMATCH * 100} %); ${inShadow} mirror px are in the ray-traced shadow`,
          );
          assert.ok(inShadow > 300, 'the mirror shows too little shadow to prove anything');
          assert.ok(off <= pixels * MAX_MISMATCH, `${off} of ${pixels} mirror px differ from the reflected view`);
        });
      }
    }
  }

  // Light from behind the mirror: the mirror, a caster, shadows the floor strip in front of it, in its own reflection too.
  for (const merge of [true, false]) {
    test(`a mirror that casts shadows (${merge ? 'merged' : 'light pass'}): its own shadow shows in its reflection`, () => {
      const build = (mirror: PlanarMirror | null) => {
        const sun = new DirectionalLight({
          name: 'sun',
          direction: [-1, -0.5, 0.3],
          shadow: { technique: 'shadow-map' },
        });
        return new Scene(
          [
            ...(mirror ? [new Mirrored({ mirror })] : []),
            new AmbientLight({ intensity: 0.2 }),
            sun,
            new Shadowed({ light: sun }),
            new ShadowCasting({ light: sun }),
            new Group([
              Transform.translate(-0.2, 0.6, 0),
              Transform.rotate(0.5, [0, 1, 0]),
              new Shape(box({ size: 1.2 }), { name: 'box', material: { diffuse: [0.9, 0.4, 0.2] } }),
            ]),
            new Group([
              Transform.rotate(-Math.PI / 2, [1, 0, 0]),
              new Shape(plane({ width: 4, height: 3.9 }), { name: 'floor' }),
            ]),
            new Group([
              Transform.translate(0, 1.5, -2),
              ...(mirror ? [mirror] : []),
              new Shape(plane({ width: 6, height: 3 }), {
                name: 'mirror',
                material: { diffuse: [0, 0, 0], specular: [0, 0, 0] },
              }),
            ]),
          ],
          { background: [...background] },
        );
      };
      const s = build(new PlanarMirror({ brightness: 1, technique: 'stencil' }));
      const region = seenRegion(s, camera, 'mirror');
      const got = render(s, camera, merge);
      // The reflected camera sees the mirror's back, which is culled: it only casts.
      const want = mirrored(render(build(null), reflectedCamera, true));
      const unshadowed = mirrored(
        render(
          new Scene(
            build(null).children.filter((c) => !(c instanceof ShadowCasting)),
            { background: [...background] },
          ),
          reflectedCamera,
          true,
        ),
      );
      writePng(join(dir, `casting-mirror-${merge ? 'merged' : 'light-pass'}.png`), {
        width: size,
        height: size,
        data: got,
      });
      const { pixels, off, worst } = differ(got, want, region);
      const shadowShown = differ(want, unshadowed, region).off;
      console.log(
        `casting mirror, ${merge ? 'merged' : 'light pass'}: ${off} of ${pixels} mirror px differ from the reflected view by more than ${CHANNEL_TOLERANCE}/255 (worst ${worst}/255; tolerance ${MAX_MISMATCH * 100} %); shadows change ${shadowShown} mirror px`,
      );
      assert.ok(shadowShown > 100, 'the reflection shows too little shadow to prove anything');
      assert.ok(off <= pixels * MAX_MISMATCH, `${off} of ${pixels} mirror px differ from the reflected view`);
    });
  }

  test('the reference view has the ray-traced shadows', () => {
    // Shadowed pixels of the floor are darker than lit ones: the GL view agrees with the mask outside a 2-px band.
    const region = new Uint8Array(size * size).fill(1);
    let agree = 0,
      total = 0;
    for (let p = 0; p < size * size; p++) {
      if (!region[p] || reference[4 * p]! + reference[4 * p + 1]! + reference[4 * p + 2]! === 0) continue;
      const grey =
        reference[4 * p] === reference[4 * p + 2] && Math.abs(reference[4 * p]! - reference[4 * p + 1]!) <= 1;
      if (!grey) continue;
      total++;
      const dark = reference[4 * p]! < 150;
      if (dark === (shadowed[4 * p] === 255)) agree++;
    }
    console.log(`reference view: ${agree} of ${total} floor px agree with the ray-traced shadow mask`);
    assert.ok(total > 1000 && agree >= total * 0.97, `${agree} of ${total} floor px agree with the shadow mask`);
  });

  test('environment mirror: a light with its own light pass shadows the cube faces as a merged one does', () => {
    const view = new PerspectiveCamera({
      fovY: 0.35,
      near: 0.1,
      far: 50,
      position: [1.6, 1.4, -4],
      target: [1.3, 0.5, 0.5],
    });
    const s = (shadows = true) => scene(new EnvironmentMirror({ brightness: 1, size: 256 }), shadows);
    const region = seenRegion(s(), view, 'chrome');
    const merged = render(s(), view, true);
    const separate = render(s(), view, false);
    const unshadowed = render(s(false), view, true);
    writePng(join(dir, 'environment-merged.png'), { width: size, height: size, data: merged });
    writePng(join(dir, 'environment-light-pass.png'), { width: size, height: size, data: separate });
    const { pixels, off, worst } = differ(separate, merged, region);
    const shadowShown = differ(merged, unshadowed, region).off;
    console.log(
      `environment mirror: ${off} of ${pixels} ball px differ between light pass and merged lookup by more than ${CHANNEL_TOLERANCE}/255 (worst ${worst}/255; tolerance ${MAX_MISMATCH * 100} %); the shadows change ${shadowShown} ball px`,
    );
    assert.ok(shadowShown > 100, 'the ball shows too little shadow to prove anything');
    assert.ok(off <= pixels * MAX_MISMATCH, `${off} of ${pixels} ball px differ`);
  });
});

test('a light whose map does not fit beside the others in a reflection is named in explain()', () => {
  // Four maps are merged; nine more have light passes: thirteen texture units, one more than a reflection's program takes.
  const lights = Array.from(
    { length: 13 },
    (_, k) =>
      new DirectionalLight({
        name: `lamp ${k + 1}`,
        direction: [0.1 * k - 0.6, -1, -0.3],
        intensity: 0.05,
        shadow: { technique: 'shadow-map', mapSize: 256 },
      }),
  );
  const mirror = new PlanarMirror({ brightness: 1, technique: 'stencil' });
  const build = (withMirror: boolean) =>
    new Scene([
      ...(withMirror ? [new Mirrored({ mirror })] : []),
      ...lights,
      new Group([
        ...lights.flatMap((light) => [new ShadowCasting({ light }), new Shadowed({ light })]),
        new Group([Transform.translate(0, 0.6, -0.6), new Shape(box({ size: 1 }), { name: 'box' })]),
        new Group([
          Transform.rotate(-Math.PI / 2, [1, 0, 0]),
          new Shape(plane({ width: 4, height: 3.9 }), { name: 'floor' }),
        ]),
      ]),
      ...(withMirror
        ? [
            new Group([
              Transform.translate(0, 1.5, -2),
              mirror,
              new Shape(plane({ width: 6, height: 3 }), { name: 'mirror' }),
            ]),
          ]
        : []),
    ]);
  const explain = (withMirror: boolean) => {
    const renderer = new Renderer(device);
    renderer.render(build(withMirror), camera);
    const text = renderer.explain();
    renderer.dispose();
    return text;
  };
  const note =
    /note: DirectionalLight "lamp 13" lights reflections and glass unshadowed: its map does not fit beside the others in one program's 12 shadow texture units/;
  const withMirror = explain(true);
  console.log(withMirror.split('\n').find((l) => l.includes('unshadowed')) ?? 'no note');
  assert.match(withMirror, note);
  assert.doesNotMatch(explain(false), /lights reflections and glass unshadowed/);
});
