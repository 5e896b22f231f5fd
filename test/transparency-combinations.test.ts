/**
 * Transparency with reflections and shadows (§3.8.1: photorealistic effects combine).
 *
 * Reflections:
 * The reference for a planar mirror is the *virtual scene*: no mirror, but every
 * Mirrored shape added once more reflected about the mirror's plane, seen through the
 * mirror's outline. A mirror of brightness 1 must show exactly that picture, sorted
 * transparency included — the classic construction of a planar reflection, computed
 * here by the renderer's plain path, not by a mirror technique.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere, torus } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Material } from '../src/scene/material.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import type { SceneNode } from '../src/scene/node.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { OrthographicCamera } from '../src/scene/camera.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { Renderer } from '../src/renderer.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { ReferenceRayTracer } from './reference/ray-tracer.js';

const size = 192;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
const background = [0.05, 0.05, 0.08, 1] as const;
const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2, 1.8, 6], target: [0, 1, -1] });
const dir = join(outputDir, 'transparency-combinations');

const flat = (emissive: [number, number, number], alpha = 1) =>
  new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive, alpha });

/** Opaque and transparent shapes in front of the mirror plane z = -2. */
function objects(): SceneNode[] {
  return [
    new Group([
      Transform.translate(-0.6, 0.6, 0),
      new Shape(box({ size: 1.2 }), { name: 'box', attributes: [flat([0.8, 0.3, 0.1])] }),
    ]),
    new Group([
      Transform.translate(0.5, 1, 0.8),
      new Shape(sphere({ radius: 0.7, widthSegments: 48, heightSegments: 24 }), {
        name: 'glass ball',
        attributes: [flat([0.1, 0.5, 0.9], 0.5)],
      }),
    ]),
    new Group([
      Transform.translate(-0.2, 1.6, 1.2),
      new Shape(torus({ radius: 0.45, tube: 0.12 }), { name: 'glass ring', attributes: [flat([0.2, 0.9, 0.3], 0.4)] }),
    ]),
  ];
}

/** Mirrors z about the plane z = -2. */
const reflectAboutMirror = new Transform([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, -4, 1]);

function mirrorRegion(scene: Scene): Uint8Array {
  const tracer = new ReferenceRayTracer(scene);
  const mirror = tracer.triangles.instances.find((i) => i.shape.name === 'mirror')!.id;
  const image = tracer.render(camera, size, size);
  tracer.dispose();
  const region = new Uint8Array(size * size);
  image.hits.forEach((hit, p) => {
    if (hit && hit.instance === mirror) region[p] = 1;
  });
  // Leave out a 1-pixel band at the mirror's outline, where coverage is partial.
  return region.map((v, p) => {
    if (!v) return 0;
    const i = p % size,
      j = Math.floor(p / size);
    for (let dj = -1; dj <= 1; dj++)
      for (let di = -1; di <= 1; di++) {
        const q = (j + dj) * size + (i + di);
        if (i + di < 0 || i + di >= size || j + dj < 0 || j + dj >= size || !region[q]) return 0;
      }
    return 1;
  });
}

describe('sorted transparency in planar mirrors, against the virtual scene', () => {
  for (const technique of ['stencil', 'texture'] as const) {
    test(`${technique} mirror: the reflection of glass equals the glass of the virtual scene`, () => {
      const mirror = new PlanarMirror({ brightness: 1, technique });
      const scene = new Scene(
        [
          new Mirrored({ mirror }),
          ...objects(),
          new Group([
            Transform.translate(0, 1.5, -2),
            mirror,
            new Shape(plane({ width: 6, height: 3 }), { name: 'mirror', attributes: [flat([0, 0, 0])] }),
          ]),
        ],
        { background: [...background] },
      );
      const virtual = new Scene([...objects(), new Group([reflectAboutMirror, ...objects()])], {
        background: [...background],
      });
      const region = mirrorRegion(scene);
      const renderer = new Renderer(device);
      renderer.render(scene, camera);
      const got = device.readPixels();
      const explain = renderer.explain();
      renderer.render(virtual, camera);
      const want = device.readPixels();
      renderer.render(
        new Scene(
          [
            new Mirrored({ mirror }),
            ...objects().slice(0, 1),
            new Group([
              Transform.translate(0, 1.5, -2),
              mirror,
              new Shape(plane({ width: 6, height: 3 }), { name: 'mirror', attributes: [flat([0, 0, 0])] }),
            ]),
          ],
          { background: [...background] },
        ),
        camera,
      );
      const withoutGlass = device.readPixels();
      renderer.dispose();
      writePng(join(dir, `${technique}.png`), { width: size, height: size, data: got });
      writePng(join(dir, 'virtual-scene.png'), { width: size, height: size, data: want });
      let pixels = 0,
        worst = 0,
        off = 0,
        glassDiffers = 0;
      for (let p = 0; p < size * size; p++) {
        if (!region[p]) continue;
        pixels++;
        let d = 0,
          g = 0;
        for (let c = 0; c < 3; c++) {
          d = Math.max(d, Math.abs(got[4 * p + c]! - want[4 * p + c]!));
          g = Math.max(g, Math.abs(want[4 * p + c]! - withoutGlass[4 * p + c]!));
        }
        worst = Math.max(worst, d);
        if (d > 2) off++;
        if (g > 8) glassDiffers++;
      }
      console.log(
        `${technique} mirror: ${pixels} mirror px; ${off} differ from the virtual scene by more than 2/255 (worst ${worst}/255); the reflected glass covers ${glassDiffers} px`,
      );
      assert.match(explain, /joins: TransparencyTechnique|TransparencyTechnique/);
      assert.ok(glassDiffers > 400, 'the reflected glass covers too little of the mirror to prove anything');
      assert.ok(off <= pixels * 0.005, `${off} of ${pixels} mirror px differ from the virtual scene`);
    });
  }
});

describe('sorted transparency in environment mirrors', () => {
  test('a glass shape Mirrored in a chrome ball shows in its cube; one not Mirrored does not', () => {
    const render = (mirroredGlass: boolean) => {
      const chrome = new EnvironmentMirror({ brightness: 1, size: 128 });
      const [opaque, ...glass] = objects();
      const scene = new Scene(
        [
          ...(mirroredGlass ? [] : glass),
          new Mirrored({ mirror: chrome }),
          opaque!,
          ...(mirroredGlass ? glass : []),
          new Group([
            Transform.translate(1.6, 0.8, 2.2),
            chrome,
            new Shape(sphere({ radius: 0.5, widthSegments: 48, heightSegments: 24 }), {
              name: 'chrome',
              attributes: [flat([0, 0, 0])],
            }),
          ]),
        ],
        { background: [...background] },
      );
      const renderer = new Renderer(device);
      const view = new PerspectiveCamera({
        fovY: 0.3,
        near: 0.1,
        far: 50,
        position: [3.2, 1.4, 6.5],
        target: [1.6, 0.8, 2.2],
      });
      renderer.render(scene, view);
      const pixels = device.readPixels();
      const explain = renderer.explain();
      renderer.dispose();
      return { pixels, explain };
    };
    const withGlass = render(true),
      without = render(false);
    writePng(join(dir, 'chrome-with-glass.png'), { width: size, height: size, data: withGlass.pixels });
    let changed = 0;
    for (let p = 0; p < size * size; p++) {
      let d = 0;
      for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(withGlass.pixels[4 * p + c]! - without.pixels[4 * p + c]!));
      if (d > 8) changed++;
    }
    console.log(`chrome ball: ${changed} px change when the glass is Mirrored in it`);
    assert.match(withGlass.explain, /environment-map:.*joins: TransparencyTechnique|TransparencyTechnique/);
    assert.ok(changed > 300, 'the glass does not show in the chrome ball');
  });
});

describe('glass receives shadows', () => {
  // A glass floor (alpha 0.5) seen from above over a black background, a slab at height
  // 0.5–0.6 over x ∈ [-0.9, -0.4], |y| ≤ 0.4 lit along (1, 0, -1): its shadow covers
  // x ∈ [-0.4, 0.2], |y| ≤ 0.4 of the floor. Expected colours by hand, premultiplied over black.
  const n = 32;
  const small = createHeadlessDevice(n, n);
  after(() => small.dispose());
  const top = new OrthographicCamera({
    left: -1,
    right: 1,
    bottom: -1,
    top: 1,
    near: 1,
    far: 20,
    position: [0, 0, 10],
    target: [0, 0, 0],
  });
  const worldOf = (k: number) => -1 + (k + 0.5) * (2 / n);
  const px = 2 / n;
  const inShadow = (x: number, y: number, m: number) => x > -0.4 + m && x < 0.2 - m && Math.abs(y) < 0.4 - m;
  const onSlab = (x: number, y: number, m: number) => x > -0.9 - m && x < -0.4 + m && Math.abs(y) < 0.4 + m;
  for (const technique of ['shadow-map', 'soft-shadow-map'] as const) {
    test(`${technique} merged into the transparency pass: the glass is darker exactly in the shadow`, () => {
      const light = new DirectionalLight({
        direction: [1, 0, -1],
        shadow: { technique, mapSize: 1024, lightSize: 0.001 },
      });
      const scene = new Scene(
        [
          new AmbientLight({ intensity: 0.2 }),
          light,
          new Group([
            Transform.translate(-0.65, 0, 0.55),
            new ShadowCasting({ light }),
            new Shape(box({ width: 0.5, height: 0.8, depth: 0.1 }), { attributes: [flat([0, 0, 0])] }),
          ]),
          new Group([
            new Shadowed({ light }),
            new Shape(plane({ width: 2, height: 2 }), {
              attributes: [new Material({ diffuse: [0.8, 0.8, 0.8], specular: [0, 0, 0], alpha: 0.5 })],
            }),
          ]),
        ],
        { background: [0, 0, 0, 1] },
      );
      const renderer = new Renderer(small);
      renderer.render(scene, top);
      const pixels = small.readPixels();
      const explain = renderer.explain();
      renderer.dispose();
      writePng(join(dir, `glass-shadow-${technique}.png`), { width: n, height: n, data: pixels });
      const kd = srgbToLinear(0.8);
      const encode = (v: number) => Math.round(255 * linearToSrgb(v));
      const lit = encode(0.5 * kd * (0.2 + Math.SQRT1_2)),
        dark = encode(0.5 * kd * 0.2);
      let worst = 0,
        count = 0;
      for (let j = 0; j < n; j++)
        for (let i = 0; i < n; i++) {
          const x = worldOf(i),
            y = worldOf(j);
          if (onSlab(x, y, 2 * px)) continue;
          const shadowed = inShadow(x, y, 2 * px),
            free = !inShadow(x, y, -2 * px);
          if (!shadowed && !free) continue;
          count++;
          worst = Math.max(worst, Math.abs(pixels[(j * n + i) * 4]! - (shadowed ? dark : lit)));
        }
      console.log(
        `${technique}: glass floor, ${count} px compared (lit ${lit}, shadowed ${dark}): max error ${worst}/255`,
      );
      assert.match(explain, /transparency \[full-shading\]/);
      assert.ok(worst <= 2, `max error ${worst}/255`);
    });
  }
});
