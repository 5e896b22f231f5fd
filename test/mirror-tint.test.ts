/**
 * A mirror's `color` tints its reflection: where the reflection meets nothing the
 * mirror shows its background, so a pixel is, in linear light,
 * (1 − brightness) × surface + brightness × tint × background — worked out by hand
 * for the stencil and texture planar mirrors and the environment mirror.
 */
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { OrthographicCamera } from '../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../src/scene/color.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { loadScene, saveScene } from '../src/scene/scene-file.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import type { Color3 } from '../src/scene/color.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 32;
const { device, renderer } = headlessRenderer(size);
const camera = new OrthographicCamera({
  left: -1,
  right: 1,
  bottom: -1,
  top: 1,
  near: 1,
  far: 20,
  position: [0, 0, 10],
  target: [0, 0, 0],
});

const tint: Color3 = [1, 0.5, 0.25];
const brightness = 0.6;
const surface = 0.5; // sRGB grey of the emissive-only surface
const background: [number, number, number, number] = [0.2, 0.8, 0.4, 1];
// An emissive-only surface and no light: the surface term is exactly its emissive colour.
const material = {
  diffuse: [0, 0, 0] as Color3,
  specular: [0, 0, 0] as Color3,
  emissive: [surface, surface, surface] as Color3,
};
// Something Mirrored, so the reflection is drawn, but off to the side where no reflected ray meets it.
const aside = new Group([Transform.translate(30, 0, 5), new Shape(box())]);

/** The centre pixel in sRGB bytes, and the expected one from the formula. */
function centre(scene: Scene): { got: number[]; want: number[] } {
  renderer.render(scene, camera);
  const pixels = device.readPixels();
  const i = ((size / 2) * size + size / 2) * 4;
  const want = [0, 1, 2].map((c) => {
    const linear =
      (1 - brightness) * srgbToLinear(surface) + brightness * srgbToLinear(tint[c]!) * srgbToLinear(background[c]!);
    return Math.round(255 * linearToSrgb(linear));
  });
  return { got: [pixels[i]!, pixels[i + 1]!, pixels[i + 2]!], want };
}

function expectTinted(name: string, scene: Scene): void {
  const { got, want } = centre(scene);
  const error = Math.max(...got.map((g, c) => Math.abs(g - want[c]!)));
  console.log(`${name}: centre (${got}), want (${want}), max error ${error}/255`);
  assert.ok(error <= 1, `${name}: error ${error}/255 exceeds 1\n${renderer.explain()}`);
}

describe('mirror color tints the reflection', () => {
  for (const technique of ['stencil', 'texture'] as const) {
    test(`a ${technique} planar mirror: (1 − b) × surface + b × tint × background`, () => {
      const mirror = new PlanarMirror({ brightness, color: tint, background, technique });
      const scene = new Scene(
        [new Mirrored({ mirror }), aside, mirror, new Shape(plane({ width: 4, height: 4 }), { material })],
        {
          background: [0, 0, 0, 1],
        },
      );
      expectTinted(`${technique} mirror`, scene);
    });
  }

  test('an environment mirror: (1 − b) × surface + b × tint × the scene background its cube shows', () => {
    const mirror = new EnvironmentMirror({ brightness, color: tint, size: 32 });
    const scene = new Scene([new Mirrored({ mirror }), aside, mirror, new Shape(sphere({ radius: 3 }), { material })], {
      background,
    });
    expectTinted('environment mirror', scene);
  });

  test('white (the default) leaves the reflection untinted; color is validated and kept in scene files', () => {
    assert.deepEqual(new PlanarMirror().color, [1, 1, 1]);
    assert.throws(
      () => new EnvironmentMirror({ name: 'chrome', color: [2, 0, 0] }),
      (e: unknown) => e instanceof InvalidValueError && /EnvironmentMirror "chrome"\.color/.test(e.message),
    );
    const { scene } = loadScene({ children: [{ type: 'planar-mirror', color: [1, 0.5, 0.25] }] });
    assert.deepEqual((scene.children[0] as PlanarMirror).color, [1, 0.5, 0.25]);
    const saved = saveScene(scene) as { children: Array<{ color?: number[] }> };
    assert.deepEqual(saved.children[0]!.color, [1, 0.5, 0.25]);
    assert.throws(
      () => loadScene({ children: [{ type: 'environment-mirror', color: 'red' }] }),
      /scene\.children\[0\]\.color/,
    );
  });
});
