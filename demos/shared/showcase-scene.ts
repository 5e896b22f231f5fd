/** The floor, lights and shapes the effect demos share; each demo adds its attributes. */
import {
  AmbientLight,
  DirectionalLight,
  Group,
  PointLight,
  Shape,
  Transform,
  box,
  cylinder,
  plane,
  sphere,
  torus,
  type MaterialOptions,
  type Mesh,
} from '../../src/index.js';
import type { SceneNode } from '../../src/extend.js';

/** The lights and the floor. */
export function stage(): SceneNode[] {
  return [
    new AmbientLight({ name: 'fill', color: [0.55, 0.6, 0.75], intensity: 0.15 }),
    new DirectionalLight({ name: 'sun', color: [1, 0.93, 0.8], intensity: 0.9, direction: [-0.4, -1, -0.5] }),
    new PointLight({ name: 'lamp', color: [0.4, 0.6, 1], intensity: 4, position: [-3, 2.5, 2], range: 14 }),
    new Group([
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 12, height: 12 }), {
        name: 'floor',
        material: { diffuse: [0.72, 0.72, 0.7], specular: [0.08, 0.08, 0.08] },
      }),
    ]),
  ];
}

/**
 * A shape standing on the floor at (x, z), raised by `lift`; `extra` nodes (attributes,
 * or a transform that turns it in place) apply to it alone, after the placement.
 */
export function standing(
  mesh: Mesh,
  x: number,
  z: number,
  lift: number,
  material: MaterialOptions,
  ...extra: SceneNode[]
): Group {
  return new Group([Transform.translate(x, lift, z), ...extra, new Shape(mesh, { material })]);
}

/** The showcase's meshes. */
export const meshes = {
  box: box({ size: 1.2 }),
  sphere: sphere({ radius: 0.75, widthSegments: 48, heightSegments: 24 }),
  torus: torus({ radius: 0.6, tube: 0.22, radialSegments: 24, tubularSegments: 64 }),
  cylinder: cylinder({ radius: 0.5, height: 1.6, radialSegments: 40 }),
};
