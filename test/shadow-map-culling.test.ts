/**
 * Shadow maps draw a closed caster's front faces only, which holds for a light outside
 * it. A spot or point light inside a closed caster (a lamp housing) sees only back
 * faces: there both faces must be drawn, or the housing casts nothing. The reference is
 * the same frame with the light left out: every ray from a light inside a closed box
 * meets the box, and the box's outside faces face away from it, so the light adds
 * nothing anywhere. The light moved out of the box must light the floor (the check can
 * see a missing shadow).
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { type PlacedLight, PointLight, SpotLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../src/scene/shadow.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const size = 64;
const { device, renderer } = headlessRenderer(size);
const camera = new PerspectiveCamera({ position: [3, 3, 5], target: [0, -1, 0], fovY: 0.9, near: 0.1, far: 50 });

function frame(light: PlacedLight | undefined): Uint8Array {
  const housing = new Shape(box({ size: 0.6 }), { name: 'housing', material: { diffuse: [0.2, 0.2, 0.8] } });
  const floor = new Shape(box({ width: 10, height: 0.1, depth: 10 }), {
    name: 'floor',
    material: { diffuse: [0.9, 0.9, 0.9] },
  });
  const scene = new Scene(
    light
      ? [
          light,
          new Shadowed({ light }),
          new Group([Transform.translate(0, -1, 0), floor]),
          new Group([new ShadowCasting({ light }), Transform.translate(0, 1, 0), housing]),
        ]
      : [new Group([Transform.translate(0, -1, 0), floor]), new Group([Transform.translate(0, 1, 0), housing])],
    { background: [0, 0, 0, 1] },
  );
  renderer.render(scene, camera);
  return device.readPixels();
}

function worst(a: Uint8Array, b: Uint8Array): { worst: number; differing: number } {
  let w = 0;
  let differing = 0;
  for (let i = 0; i < a.length; i += 4) {
    const d = Math.max(...[0, 1, 2].map((c) => Math.abs(a[i + c]! - b[i + c]!)));
    if (d > 1) differing++;
    w = Math.max(w, d);
  }
  return { worst: w, differing };
}

const lights: [string, (position: [number, number, number]) => PlacedLight][] = [
  [
    'point',
    (position) => new PointLight({ position, intensity: 5, shadow: { technique: 'shadow-map', mapSize: 256 } }),
  ],
  [
    'spot',
    (position) =>
      new SpotLight({
        position,
        direction: [0, -1, 0],
        angle: 0.8,
        intensity: 5,
        shadow: { technique: 'shadow-map', mapSize: 256 },
      }),
  ],
];

for (const [kind, make] of lights) {
  test(`a ${kind} light inside a closed caster is blocked by it everywhere`, () => {
    const dark = frame(undefined);
    const inside = worst(frame(make([0, 1, 0])), dark);
    const outside = worst(frame(make([0, 2.5, 0])), dark);
    console.log(
      `# ${kind} light inside the housing: ${inside.differing} px differ from the frame without it (worst ${inside.worst}/255); outside it: ${outside.differing} px lit`,
    );
    assert.ok(outside.differing > 500, 'the light outside the housing lights the floor: the check can see light');
    assert.equal(inside.differing, 0);
  });
}
