/**
 * The transparency benchmark scene (§3.3): a 3×3 grid of interpenetrating transparent
 * clusters — a sphere, a box through it and a plane through both, all double-sided —
 * in front of an opaque wall. Depth complexity 5 inside each cluster, and no order of
 * whole shapes is right, so sorted transparency has a measurable error and depth
 * peeling converges once it peels five layers. Unlit (emissive colour, black diffuse)
 * so the ray-traced reference composites exactly what the renderer shades.
 */
import { mat4 } from 'gl-matrix';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, plane, sphere } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import type { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import type { TransparencySettings } from '../src/scene/transparency-settings.js';

type Rgb = [number, number, number];

/** One shape of the benchmark scene as plain data, so that its three.js twin draws the same. */
export interface TransparencyBenchObject {
  readonly mesh: Mesh;
  /** Object → world. */
  readonly matrix: mat4;
  /** Emissive colour, sRGB values as Material takes them: the shapes are unlit. */
  readonly emissive: Rgb;
  readonly alpha: number;
  readonly doubleSided: boolean;
}

/** The shapes, in scene order: the opaque wall, then per cluster its sphere, box and plane. */
export function transparencyBenchObjects(): TransparencyBenchObject[] {
  // float64, as Transform's own factories compose.
  const m = () => mat4.identity(new Float64Array(16) as unknown as mat4);
  const objects: TransparencyBenchObject[] = [
    {
      mesh: plane({ width: 8, height: 8 }),
      matrix: mat4.fromTranslation(m(), [0, 0, -1.2]),
      emissive: [0.55, 0.5, 0.45],
      alpha: 1,
      doubleSided: false,
    },
  ];
  const sphereMesh = sphere({ radius: 0.8, widthSegments: 48, heightSegments: 24 });
  const boxMesh = box({ size: 1.1 });
  const planeMesh = plane({ width: 2.2, height: 2.2 });
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) {
      const hue = (i * 3 + j) / 9;
      const cluster = mat4.scale(
        m(),
        mat4.fromTranslation(m(), [(i - 1) * 1.15, (j - 1) * 1.15, 0]),
        [0.45, 0.45, 0.45],
      );
      const rotated = (angle: number, axis: Rgb) => mat4.multiply(m(), cluster, mat4.fromRotation(m(), angle, axis));
      objects.push(
        { mesh: sphereMesh, matrix: cluster, emissive: [0.9, 0.15 + 0.6 * hue, 0.1], alpha: 0.4, doubleSided: true },
        {
          mesh: boxMesh,
          matrix: rotated(0.6 + hue, [0.3, 1, 0.2]),
          emissive: [0.1, 0.8, 0.2 + 0.6 * hue],
          alpha: 0.45,
          doubleSided: true,
        },
        {
          mesh: planeMesh,
          matrix: rotated(-0.9, [1, 0.2 * i, 0.1 * j]),
          emissive: [0.15, 0.3, 0.95],
          alpha: 0.35,
          doubleSided: true,
        },
      );
    }
  }
  return objects;
}

/** The benchmark scene with the given transparency settings. */
export function transparencyBenchScene(transparency: Partial<TransparencySettings>): Scene {
  const shapes = transparencyBenchObjects().map(
    (o) =>
      new Group([
        new Transform(o.matrix),
        new Shape(o.mesh, {
          material: {
            diffuse: [0, 0, 0],
            specular: [0, 0, 0],
            emissive: o.emissive,
            alpha: o.alpha,
            doubleSided: o.doubleSided,
          },
        }),
      ]),
  );
  return new Scene(shapes, { transparency });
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
