/**
 * The skinning tests' shadow scene: a bar (the arm) standing over a floor, casting the
 * shadow of a red sun onto it, seen by one camera; and a lookup of its shapes by name.
 */
import type { Camera } from '../../src/scene/camera.js';
import { plane } from '../../src/scene/generators.js';
import { Group } from '../../src/scene/group.js';
import { DirectionalLight } from '../../src/scene/light.js';
import type { Mesh } from '../../src/scene/mesh.js';
import type { Scene } from '../../src/scene/scene.js';
import { Shape } from '../../src/scene/shape.js';
import { Transform } from '../../src/scene/transform.js';
import type { ShadowSceneSpec } from './shadow-masks.js';

/** A floor and the arm `mesh`, 0.5 above it, casting a shadow of the sun onto it. */
export function armOverFloor(name: string, mesh: Mesh, camera: Camera): ShadowSceneSpec {
  return {
    name,
    lights: [
      {
        key: 'sun',
        channel: 0,
        make: (shadow) =>
          new DirectionalLight({ name: 'sun', direction: [0.8, -0.45, -0.4], color: [1, 0, 0], shadow }),
      },
    ],
    shapes: [
      {
        name: 'floor',
        mesh: plane({ width: 12, height: 12 }),
        place: [Transform.rotate(-Math.PI / 2, [1, 0, 0])],
        receives: ['sun'],
      },
      { name: 'arm', mesh, place: [Transform.translate(0, 0.5, 0)], casts: ['sun'] },
    ],
    camera,
  };
}

/** The first shape named `name` below `root` (depth first); throws where there is none. */
export function findShape(root: Scene, name: string): Shape {
  const pending: unknown[] = [...root.children];
  while (pending.length > 0) {
    const node = pending.pop();
    if (node instanceof Shape && node.name === name) return node;
    if (node instanceof Group) pending.push(...node.children);
  }
  throw new Error(`no shape "${name}"`);
}
