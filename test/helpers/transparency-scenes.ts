/** Scenes shared by the transparency tests on both backends (unlit, so the ray-traced reference composites exactly). */
import { PerspectiveCamera } from '../../src/scene/camera.js';
import { box, plane, sphere } from '../../src/scene/generators.js';
import { Group } from '../../src/scene/group.js';
import { Scene } from '../../src/scene/scene.js';
import { Shape } from '../../src/scene/shape.js';
import { Transform } from '../../src/scene/transform.js';
import type { TransparencySettings } from '../../src/scene/transparency-settings.js';
import type { SurfaceOf } from './transparency-reference.js';

type Rgb = [number, number, number];

/** Unlit: only the emissive colour shows, so shading cannot differ from the reference. */
export const unlit = (emissive: Rgb, alpha = 1, doubleSided = true) => ({
  diffuse: [0, 0, 0] as Rgb,
  specular: [0, 0, 0] as Rgb,
  emissive,
  alpha,
  doubleSided,
});

/** Each shape as its material says: emissive colour and alpha. */
export const materialSurface: SurfaceOf = (shape) => ({
  color: shape.material!.emissive,
  alpha: shape.material!.alpha,
});

/**
 * A transparent sphere, a box through it and a plane through both, in front of an
 * opaque wall: depth complexity 5, and no order of whole shapes is right.
 */
export function interpenetratingScene(transparency: Partial<TransparencySettings>): Scene {
  return new Scene(
    [
      new Group([
        Transform.translate(0, 0, -1.5),
        new Shape(plane({ width: 6, height: 6 }), { material: unlit([0.55, 0.5, 0.45], 1, false) }),
      ]),
      new Shape(sphere({ radius: 0.8, widthSegments: 48, heightSegments: 24 }), {
        material: unlit([0.9, 0.15, 0.1], 0.4),
      }),
      new Group([
        Transform.rotate(0.6, [0.3, 1, 0.2]),
        new Shape(box({ size: 1.1 }), { material: unlit([0.1, 0.8, 0.2], 0.45) }),
      ]),
      new Group([
        Transform.rotate(-0.9, [1, 0.2, 0]),
        new Shape(plane({ width: 2.2, height: 2.2 }), { material: unlit([0.15, 0.3, 0.95], 0.35) }),
      ]),
    ],
    { transparency },
  );
}

/** The camera of {@link interpenetratingScene}. */
export const interpenetratingCamera = new PerspectiveCamera({
  fovY: 0.8,
  near: 0.5,
  far: 20,
  position: [0.4, 0.6, 4],
  target: [0, 0, 0],
});
