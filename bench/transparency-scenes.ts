/**
 * The transparency benchmark scene (§3.3): a 3×3 grid of interpenetrating transparent
 * clusters — a sphere, a box through it and a plane through both, all double-sided —
 * in front of an opaque wall. Depth complexity 5 inside each cluster, and no order of
 * whole shapes is right, so sorted transparency has a measurable error and depth
 * peeling converges once it peels five layers. Unlit (emissive colour, black diffuse)
 * so the ray-traced reference composites exactly what the renderer shades.
 */
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import type { TransparencySettings } from '../src/scene/transparency-settings.js';

type Rgb = [number, number, number];
const unlit = (emissive: Rgb, alpha: number, doubleSided = true) => ({
  diffuse: [0, 0, 0] as Rgb,
  specular: [0, 0, 0] as Rgb,
  emissive,
  alpha,
  doubleSided,
});

/** The benchmark scene with the given transparency settings. */
export function transparencyBenchScene(transparency: Partial<TransparencySettings>): Scene {
  const clusters: Group[] = [];
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) {
      const hue = (i * 3 + j) / 9;
      clusters.push(
        new Group([
          Transform.translate((i - 1) * 1.15, (j - 1) * 1.15, 0),
          Transform.scale(0.45),
          new Shape(sphere({ radius: 0.8, widthSegments: 48, heightSegments: 24 }), {
            material: unlit([0.9, 0.15 + 0.6 * hue, 0.1], 0.4),
          }),
          new Group([
            Transform.rotate(0.6 + hue, [0.3, 1, 0.2]),
            new Shape(box({ size: 1.1 }), { material: unlit([0.1, 0.8, 0.2 + 0.6 * hue], 0.45) }),
          ]),
          new Group([
            Transform.rotate(-0.9, [1, 0.2 * i, 0.1 * j]),
            new Shape(plane({ width: 2.2, height: 2.2 }), { material: unlit([0.15, 0.3, 0.95], 0.35) }),
          ]),
        ]),
      );
    }
  }
  return new Scene(
    [
      new Group([
        Transform.translate(0, 0, -1.2),
        new Shape(plane({ width: 8, height: 8 }), { material: unlit([0.55, 0.5, 0.45], 1, false) }),
      ]),
      ...clusters,
    ],
    { transparency },
  );
}

/** The benchmark's camera. */
export const transparencyBenchCamera = new PerspectiveCamera({
  fovY: 0.9,
  near: 0.5,
  far: 20,
  position: [0.3, 0.4, 5],
  target: [0, 0, 0],
});

/** The settings measured, cheapest first within each technique. */
export const transparencySettingsMeasured: readonly {
  label: string;
  knob: string;
  settings: Partial<TransparencySettings>;
}[] = [
  { label: 'sorted', knob: 'sorted', settings: { technique: 'sorted' } },
  ...[1, 2, 3, 4, 5, 6, 7, 8].map((layers) => ({
    label: `${layers}`,
    knob: 'depth-peeling layers',
    settings: { technique: 'depth-peeling' as const, layers },
  })),
  {
    label: 'adaptive',
    knob: 'depth-peeling adaptive',
    settings: { technique: 'depth-peeling' as const, layers: 'adaptive' as const, maxLayers: 8 },
  },
];
