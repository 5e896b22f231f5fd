/**
 * The scenes of test/csg-mirror.test.ts, shared with its Chromium twin: a carved glass
 * block before a wall mirror (its pieces symmetric about their own z = 0 plane, so their
 * reflection about the mirror plane z = −2 is the same piece moved to z′ = −4 − z), and a
 * chrome ball with a corner cut out among coloured surroundings.
 */
import { PerspectiveCamera } from '../../src/scene/camera.js';
import { CSGPrimitive, CSGSubtraction } from '../../src/scene/csg.js';
import { box, plane, sphere } from '../../src/scene/generators.js';
import { Group } from '../../src/scene/group.js';
import { Material } from '../../src/scene/material.js';
import type { EnvironmentMirror, PlanarMirror } from '../../src/scene/mirror.js';
import type { SceneNode } from '../../src/scene/node.js';
import type { SceneOptions } from '../../src/scene/scene.js';
import { Shape } from '../../src/scene/shape.js';
import { Transform } from '../../src/scene/transform.js';

type Vec3 = [number, number, number];

export const background = [0.05, 0.05, 0.08, 1] as const;
export const camera = new PerspectiveCamera({
  fovY: 0.7,
  near: 0.1,
  far: 50,
  position: [0.5, 1.4, 3],
  target: [0.2, 1.2, -2],
});
/** Eight fixed layers: the virtual scene peels the piece and its reflection together (up to four crossings each). */
export const options: SceneOptions = {
  background: [...background],
  transparency: { technique: 'depth-peeling', layers: 8 },
};
export const flat = (emissive: Vec3, alpha = 1) =>
  new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive, alpha });

/** A glass block with a ball carved out of its corner (one partial product), centred at z. */
export function carvedGlass(z: number): SceneNode {
  return new Group([
    Transform.translate(2.4, 1.2, z),
    Transform.rotate(0.5, [0, 0, 1]),
    new CSGSubtraction(
      new CSGPrimitive([
        new Shape(box({ width: 2, height: 1.4, depth: 0.8 }), {
          name: 'glass block',
          attributes: [flat([0.15, 0.35, 0.95], 0.45)],
        }),
      ]),
      new CSGPrimitive([
        Transform.translate(0.7, 0.5, 0),
        new Shape(sphere({ radius: 0.75, widthSegments: 40, heightSegments: 20 }), {
          name: 'carving',
          attributes: [flat([0.95, 0.3, 0.1], 0.55)],
        }),
      ]),
      { name: 'carved glass' },
    ),
  ]);
}

/** An opaque box beside the glass, centred at z. */
export const opaqueBox = (z: number): SceneNode =>
  new Group([
    Transform.translate(2.2, 0.6, z),
    new Shape(box({ size: 0.6 }), { name: 'box', attributes: [flat([0.8, 0.6, 0.1])] }),
  ]);

/** The pieces in front of the mirror plane z = −2, or their reflections behind it. */
export const pieces = (reflected: boolean): SceneNode[] =>
  reflected ? [carvedGlass(-5.4), opaqueBox(-2.5)] : [carvedGlass(1.4), opaqueBox(-1.5)];

export const wallMirror = (mirror: PlanarMirror): SceneNode =>
  new Group([
    Transform.translate(0, 1.5, -2),
    mirror,
    new Shape(plane({ width: 6, height: 3 }), { name: 'mirror', attributes: [flat([0, 0, 0])] }),
  ]);

/** The cut ball's centre, and its cube's. */
export const cutBallCentre: Vec3 = [0, 1, 0];
const chrome = flat([0, 0, 0]);
/** A ball minus a box at its corner (one partial product), under `mirror` if given. */
export const cutBall = (mirror?: EnvironmentMirror): SceneNode =>
  new Group([
    Transform.translate(...cutBallCentre),
    ...(mirror ? [mirror] : []),
    new CSGSubtraction(
      new CSGPrimitive([
        new Shape(sphere({ radius: 0.7, widthSegments: 64, heightSegments: 32 }), {
          name: 'chrome ball',
          attributes: [chrome],
        }),
      ]),
      new CSGPrimitive([
        Transform.translate(0.4, 0.35, 0.4),
        new Shape(box({ size: 0.8 }), { name: 'cut', attributes: [chrome] }),
      ]),
      { name: 'cut ball' },
    ),
  ]);
/** What the cut ball reflects: a floor, a red box, a blue ball and a yellow wall. */
export const cutBallSurroundings = (): SceneNode[] => [
  new Group([
    Transform.translate(0, 0, 0),
    Transform.rotate(-Math.PI / 2, [1, 0, 0]),
    new Shape(plane({ width: 12, height: 12 }), { name: 'floor', attributes: [flat([0.35, 0.5, 0.3])] }),
  ]),
  new Group([
    Transform.translate(1.6, 0.6, 1.2),
    new Shape(box({ size: 1.2 }), { name: 'red box', attributes: [flat([0.9, 0.2, 0.15])] }),
  ]),
  new Group([
    Transform.translate(-1.2, 0.9, 1.6),
    new Shape(sphere({ radius: 0.8 }), { name: 'blue ball', attributes: [flat([0.2, 0.35, 0.95])] }),
  ]),
  new Group([
    Transform.translate(0.3, 1.2, 3.4),
    new Shape(box({ width: 3, height: 2.4, depth: 0.2 }), {
      name: 'yellow wall',
      attributes: [flat([0.95, 0.8, 0.2])],
    }),
  ]),
];
/** A view close to the cut ball, its cut facing it. */
export const cutBallView = new PerspectiveCamera({
  fovY: 0.45,
  near: 0.1,
  far: 50,
  position: [1.4, 1.9, 2.9],
  target: cutBallCentre,
});
