/**
 * The culling benchmark's scene (issue 11): a grid of `side`² boxes and low-poly
 * spheres (10 000 by default) on a floor, under a directional light with a shadow map
 * (every object casts and receives) and beside a wall mirror in which every object is
 * Mirrored, walked through at eye height. Eight materials alternate, so that the
 * traversal order changes program state often and state sorting has work to do.
 */
import {
  AmbientLight,
  DirectionalLight,
  Group,
  Material,
  Mirrored,
  PerspectiveCamera,
  PlanarMirror,
  Scene,
  ShadowCasting,
  Shadowed,
  Shape,
  Transform,
  box,
  plane,
  sphere,
} from '../src/index.js';
import type { SceneNode } from '../src/extend.js';

/** The benchmark scene and its walkthrough. */
export interface CullingScene {
  readonly scene: Scene;
  readonly camera: PerspectiveCamera;
  /** Shapes in the scene (objects, floor and mirror). */
  readonly shapes: number;
  /** Places the camera at step `n` of the walkthrough (0 ≤ n < `steps`). */
  pose(n: number): void;
  readonly steps: number;
}

/** Options of the scene. */
export interface CullingSceneOptions {
  /** Objects per grid side; default 100 (10 000 objects). */
  readonly side?: number;
  /** Spacing of the grid; default 2. */
  readonly spacing?: number;
  /** Add the wall mirror; default true. */
  readonly mirror?: boolean;
  /** Add the shadow-mapped light; default true. */
  readonly shadow?: boolean;
}

/** Builds the scene. */
export function cullingScene(options: CullingSceneOptions = {}): CullingScene {
  const side = options.side ?? 100;
  const spacing = options.spacing ?? 2;
  const extent = side * spacing;
  const sun = new DirectionalLight({ name: 'sun', direction: [-0.4, -1, -0.3], intensity: 0.9 });
  sun.shadow = { technique: 'shadow-map', mapSize: 1024 };
  const wall = new PlanarMirror({ name: 'wall', brightness: 0.7 });
  const roles: SceneNode[] = [
    ...(options.shadow === false ? [] : [new ShadowCasting({ light: sun }), new Shadowed({ light: sun })]),
    ...(options.mirror === false ? [] : [new Mirrored({ mirror: wall })]),
  ];
  const materials = Array.from(
    { length: 8 },
    (_, i) =>
      new Material({
        name: `m${i}`,
        diffuse: [0.3 + 0.08 * i, 0.7 - 0.06 * i, 0.35 + ((i * 37) % 50) / 100],
        shininess: 8 + 8 * i,
      }),
  );
  const boxMesh = box({ name: 'crate' });
  const ballMesh = sphere({ radius: 0.55, widthSegments: 12, heightSegments: 8, name: 'ball' });
  const objects: SceneNode[] = [];
  for (let i = 0; i < side; i++) {
    for (let j = 0; j < side; j++) {
      const x = (i - (side - 1) / 2) * spacing,
        z = -(j * spacing) - 2;
      const k = i * side + j;
      objects.push(
        new Group([
          Transform.translate(x, 0.5, z),
          new Shape(k % 2 === 0 ? boxMesh : ballMesh, { material: materials[(k * 5) % 8]! }),
        ]),
      );
    }
  }
  const floor = new Shape(plane({ width: extent + 8, height: extent + 8, name: 'floor' }), {
    material: { name: 'floor', diffuse: [0.5, 0.5, 0.48] },
  });
  const children: SceneNode[] = [
    new AmbientLight({ intensity: 0.25 }),
    sun,
    new Group([...roles, Transform.translate(0, 0, -extent / 2 - 1), Transform.rotate(-Math.PI / 2, [1, 0, 0]), floor]),
    new Group([...roles, ...objects]),
  ];
  if (options.mirror !== false) {
    // A wall along the grid's left side, facing +x, seen while walking.
    children.push(
      new Group([
        Transform.translate(-extent / 2 - 2, 2, -extent / 2),
        Transform.rotate(Math.PI / 2, [0, 1, 0]),
        wall,
        new Shape(plane({ width: extent, height: 4, name: 'wall mirror' }), {
          name: 'wall mirror',
          material: { name: 'glass', diffuse: [0.6, 0.6, 0.65] },
        }),
      ]),
    );
  }
  const scene = new Scene(children, { background: [0.55, 0.65, 0.8, 1] });
  const camera = new PerspectiveCamera({
    name: 'walker',
    fovY: 0.9,
    near: 0.1,
    far: 60,
    position: [-extent / 2 + 3, 1.7, 2],
    target: [-extent / 2 + 1, 1.5, -10],
  });
  const steps = 10;
  return {
    scene,
    camera,
    steps,
    shapes: side * side + 1 + (options.mirror === false ? 0 : 1),
    pose(n: number) {
      // Down an aisle near the mirror, looking ahead and a little towards it.
      const x = -extent / 2 + 3,
        z = 2 - n * spacing * 1.5;
      camera.position = [x, 1.7, z];
      camera.lookAt([x - 2, 1.5, z - 12]);
    },
  };
}
