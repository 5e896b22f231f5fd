/**
 * The scenes every technique is checked on against the reference (DESIGN §5): the
 * gallery's basic scene, the README scene, and one that exercises the traversal
 * rules (DAG sharing, a Switch, nested and mirroring transforms, one- and two-sided
 * faces seen from behind).
 */
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { OrthographicCamera, PerspectiveCamera, type Camera } from '../../src/scene/camera.js';
import { box, cone, cylinder, plane, sphere, torus } from '../../src/scene/generators.js';
import { Group } from '../../src/scene/group.js';
import { AmbientLight, DirectionalLight } from '../../src/scene/light.js';
import { Material } from '../../src/scene/material.js';
import { Scene } from '../../src/scene/scene.js';
import { loadScene } from '../../src/scene/scene-file.js';
import { Shape } from '../../src/scene/shape.js';
import { Switch } from '../../src/scene/switch.js';
import { Transform } from '../../src/scene/transform.js';

/** A scene with the camera it is looked at with. */
export interface StandardScene {
  readonly name: string;
  readonly scene: Scene;
  readonly camera: Camera;
}

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');

/** demos/scenes/basic.json with its camera. */
export function basicScene(): StandardScene {
  const { scene, camera } = loadScene(JSON.parse(readFileSync(join(root, 'demos', 'scenes', 'basic.json'), 'utf8')));
  if (!camera) throw new Error('demos/scenes/basic.json has no camera');
  return { name: 'basic.json', scene, camera };
}

/** The scene of the README's usage example. */
export function readmeScene(): StandardScene {
  const scene = new Scene([
    new AmbientLight({ intensity: 0.1 }),
    new DirectionalLight({ direction: [-1, -2, -1] }),
    new Shape(box(), { material: { diffuse: [0.9, 0.2, 0.2] } }),
    Transform.translate(1.5, 0, 0),
    new Shape(sphere({ radius: 0.5 }), { material: { diffuse: [0.2, 0.6, 0.9], shininess: 64 } }),
  ], { background: [0.1, 0.1, 0.12, 1] });
  const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [2, 2, 5], target: [0.7, 0, 0] });
  return { name: 'README', scene, camera };
}

/** DAG sharing, a Switch, nested transforms with a mirroring scale, and back faces. */
export function traversalScene(camera: 'perspective' | 'orthographic' = 'perspective'): StandardScene {
  const shared = new Group([
    Transform.translate(0, 0.3, 0),
    new Shape(box({ size: 0.6 }), { name: 'shared box' }),
    Transform.compose({ translation: [0.5, 0.2, 0.3], rotation: [0, 0.38, 0, 0.92] }),
    new Shape(cone({ radius: 0.3, height: 0.8 }), { name: 'shared cone' }),
  ], { name: 'shared' });
  const scene = new Scene([
    new Group([Transform.rotate(-Math.PI / 2, [1, 0, 0]), new Shape(plane({ width: 8, height: 8 }), { name: 'floor' })]),
    new Group([Transform.translate(-1.6, 0, 0), shared]),
    // A mirroring scale flips the winding: the renderer must switch its front face.
    new Group([Transform.translate(1.6, 0, 0.2), Transform.scale(-1, 1.2, 1), Transform.rotate(0.7, [0, 1, 0]), shared]),
    new Group([
      Transform.translate(0, 0.5, 1.4),
      new Switch([new Shape(sphere({ radius: 0.4 }), { name: 'inactive sphere' }), new Shape(torus({ radius: 0.4, tube: 0.15 }), { name: 'torus' })], { active: 1 }),
    ]),
    new Group([
      Transform.translate(0, 1.6, -1.2),
      Transform.scale(1.5, 0.6, 1),
      new Group([Transform.rotate(0.6, [1, 0, 0]), new Shape(cylinder({ radius: 0.4, height: 1 }), { name: 'squashed cylinder' })]),
    ]),
    // Both walls face away from the camera: the one-sided wall is culled, the two-sided one is seen.
    new Group([
      Transform.translate(-2.2, 1, -2.4),
      Transform.rotate(Math.PI, [0, 1, 0]),
      new Shape(plane({ width: 1.2, height: 1.2 }), { name: 'two-sided wall', attributes: [new Material({ doubleSided: true })] }),
      Transform.translate(-3.4, 0, 0),
      new Shape(plane({ width: 1.2, height: 1.2 }), { name: 'one-sided wall' }),
    ]),
  ]);
  const view = camera === 'perspective'
    ? new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 30, position: [2.5, 3.5, 6.5], target: [0, 0.6, 0] })
    : new OrthographicCamera({ left: -4, right: 4, bottom: -3, top: 3, near: 1, far: 30, position: [1.5, 5, 8], target: [0, 0.5, 0], adaptToAspect: true });
  return { name: `traversal (${camera})`, scene, camera: view };
}
