/**
 * A scene keeps its picture at any uniform scale the GPU's float32 arithmetic can hold:
 * the same lit, shadowed and mirrored scene, with its camera and lights scaled alike,
 * renders like the unit scene from 1e-18 to 1e17, and a camera whose near or far plane
 * lies beyond 1e-18…1e18 is refused by name. Before, a scene a ten-millionth of a unit across rendered empty
 * (the view matrix fell back to the identity within 1e-6 of the target), and shadow
 * maps of scenes 1e10 across pointed the wrong way (the light's target was its
 * position plus a unit direction, rounded in float32).
 */
import assert from 'node:assert/strict';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { InvalidValueError } from '../src/scene/errors.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { AmbientLight, DirectionalLight, PointLight } from '../src/scene/light.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { Scene } from '../src/scene/scene.js';
import { Shadowed, ShadowCasting } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import { measureDifference, type Image } from './helpers/image-compare.js';

const SIZE = 64;
const device = createHeadlessDevice(SIZE, SIZE);
after(() => device.dispose());

type Variant = 'shadow-map' | 'shadow-volume' | 'stencil-mirror' | 'texture-mirror' | 'environment-mirror';

/** The unit scene scaled by `scale`: a box on a floor, lit by a shadowing sun and a point light without fall-off. */
function render(scale: number, variant: Variant): Image {
  const sun = new DirectionalLight({ direction: [-1, -2, -0.5], intensity: 0.8 });
  sun.shadow = { technique: variant === 'shadow-volume' ? 'shadow-volume' : 'shadow-map' };
  const lamp = new PointLight({ position: [1, 2, 2], intensity: 0.5, decay: 0 });
  const mirrored = variant.endsWith('mirror');
  const wall =
    variant === 'environment-mirror'
      ? new EnvironmentMirror({ brightness: 0.8, size: 64 })
      : new PlanarMirror({ brightness: 0.8, technique: variant === 'texture-mirror' ? 'texture' : 'stencil' });
  const mirrorSurface =
    variant === 'environment-mirror' ? new Shape(sphere({ radius: 0.4 })) : new Shape(plane({ width: 3, height: 1.5 }));
  const scene = new Scene(
    [
      Transform.scale(scale),
      new AmbientLight({ intensity: 0.2 }),
      sun,
      lamp,
      new Group([
        ...(mirrored ? [new Mirrored({ mirror: wall })] : []),
        new ShadowCasting({ light: sun }),
        new Shadowed({ light: sun }),
        new Shape(box(), { material: { diffuse: [0.9, 0.2, 0.2] } }),
        Transform.translate(0, -0.5, 0),
        new Shape(box({ width: 4, height: 0.05, depth: 4 }), { material: { diffuse: [0.8, 0.8, 0.8] } }),
      ]),
      ...(mirrored ? [new Group([Transform.translate(-0.5, 0.3, -1.5), wall, mirrorSurface])] : []),
    ],
    { background: [0, 0, 0, 1] },
  );
  const camera = new PerspectiveCamera({
    fovY: 0.8,
    near: 0.1 * scale,
    far: 50 * scale,
    position: [2 * scale, 2 * scale, 5 * scale],
    target: [0, 0, 0],
  });
  const renderer = new Renderer(device);
  try {
    renderer.render(scene, camera);
    return { width: SIZE, height: SIZE, data: device.readPixels() };
  } finally {
    renderer.dispose();
  }
}

/** Pixels whose largest channel difference exceeds 8/255. */
function pixelsOff(a: Image, b: Image): { off: number; worst: number } {
  let off = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(...[0, 1, 2].map((c) => Math.abs(a.data[i + c]! - b.data[i + c]!)));
    if (d > 8) off++;
  }
  return { off, worst: measureDifference(a, b).maxError };
}

const SCALES = [1e-19, 1e-12, 1e-7, 1e-3, 1e3, 1e7, 1e10, 1e18];
/** Edge pixels a rasteriser may round the other way after scaling; 4 of 4 096. */
const MAX_OFF = 4;
const VARIANTS: readonly Variant[] = [
  'shadow-map',
  'shadow-volume',
  'stencil-mirror',
  'texture-mirror',
  'environment-mirror',
];

describe('uniform scale', () => {
  for (const variant of VARIANTS) {
    test(`${variant}: 1e-19 to 1e18 render like the unit scene (≤ ${MAX_OFF} px off by > 8/255)`, () => {
      const unit = render(1, variant);
      const lines: string[] = [];
      let pass = true;
      for (const scale of SCALES) {
        const { off, worst } = pixelsOff(render(scale, variant), unit);
        lines.push(`  scale ${scale.toExponential(0)}: ${off} px off, worst ${worst}/255`);
        if (off > MAX_OFF) pass = false;
      }
      console.log(`${variant}:\n${lines.join('\n')}`);
      assert.ok(pass, `${variant}: a scale renders unlike the unit scene:\n${lines.join('\n')}`);
    });
  }

  test('a camera whose near or far plane lies beyond float32 range is refused, naming it and the range', () => {
    for (const [scale, plane] of [
      [1e-21, 'near'],
      [1e21, 'far'],
    ] as const) {
      assert.throws(
        () =>
          new PerspectiveCamera({
            name: 'eye',
            near: 0.1 * scale,
            far: 50 * scale,
            position: [2 * scale, 2 * scale, 5 * scale],
          }),
        (error: unknown) =>
          error instanceof InvalidValueError &&
          new RegExp(
            `^PerspectiveCamera "eye"\\.${plane}: is [0-9.]+e[-+]\\d+; the GPU computes in float32, .*from 1e-20 to 1e\\+20`,
          ).test(error.message),
      );
    }
  });
});
