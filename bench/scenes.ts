/**
 * The benchmark scenes, described once as plain data (meshes, placements, materials,
 * lights, camera) so that effectgraph and three.js draw exactly the same triangles:
 * `effectgraphScene` builds the library's scene here, bench/three-scene.ts the peer's.
 * The sizes follow the three.js peer figures in platform.md (25 objects ≈ 50k
 * triangles, 3 lights), plus a draw-call-bound and a vertex-bound extreme.
 */
import { mat4 } from 'gl-matrix';
import {
  AmbientLight,
  DirectionalLight,
  Group,
  PerspectiveCamera,
  PointLight,
  Scene,
  Shape,
  Transform,
  box,
  plane,
  sphere,
  torus,
  type Color3,
  type Mesh,
  type Vector3,
} from '../src/index.js';
import type { SceneNode } from '../src/extend.js';

/** One object of a scene: a mesh (shared between objects where the scene shares it), where it stands and what it looks like. */
export interface BenchObject {
  readonly mesh: Mesh;
  /** Column-major model matrix. */
  readonly matrix: readonly number[];
  readonly diffuse: Color3;
  readonly specular: Color3;
  readonly shininess: number;
}

/** A light in effectgraph's units: radiance `color × intensity` (over distance² for points). */
export type BenchLight =
  | { readonly type: 'ambient'; readonly color: Color3; readonly intensity: number }
  | { readonly type: 'directional'; readonly color: Color3; readonly intensity: number; readonly direction: Vector3 }
  | { readonly type: 'point'; readonly color: Color3; readonly intensity: number; readonly position: Vector3 };

/** A benchmark scene as data. Colours are sRGB. */
export interface BenchScene {
  readonly name: string;
  readonly description: string;
  readonly objects: readonly BenchObject[];
  readonly lights: readonly BenchLight[];
  readonly camera: {
    readonly position: Vector3;
    readonly target: Vector3;
    readonly fovY: number;
    readonly near: number;
    readonly far: number;
  };
  readonly background: readonly [number, number, number];
}

/** Three lights (plus ambient) shared by every scene, as in the peer figures. */
const lights: readonly BenchLight[] = [
  { type: 'ambient', color: [0.6, 0.65, 0.8], intensity: 0.12 },
  { type: 'directional', color: [1, 0.95, 0.85], intensity: 0.8, direction: [-0.4, -1, -0.5] },
  { type: 'point', color: [0.35, 0.55, 1], intensity: 10, position: [-3, 2.5, 2] },
  { type: 'point', color: [1, 0.6, 0.3], intensity: 10, position: [3, 2, -1.5] },
];

const floorMatrix = [...mat4.fromRotation(mat4.create(), -Math.PI / 2, [1, 0, 0])];
const floor = (size: number): BenchObject => ({
  mesh: plane({ width: size, height: size, name: 'floor' }),
  matrix: floorMatrix,
  diffuse: [0.7, 0.7, 0.68],
  specular: [0.1, 0.1, 0.1],
  shininess: 16,
});

const at = (x: number, y: number, z: number, s = 1): number[] => [
  ...mat4.fromRotationTranslationScale(mat4.create(), [0, 0, 0, 1], [x, y, z], [s, s, s]),
];

/** A repeatable hue per index, so that both renderers get the same colours. */
const palette = (i: number): Color3 => {
  const h = (i * 0.618034) % 1;
  const channel = (offset: number) => 0.25 + 0.65 * Math.max(0, Math.cos(2 * Math.PI * (h - offset)));
  return [channel(0), channel(1 / 3), channel(2 / 3)];
};

function grid25(): BenchScene {
  // 2 016 triangles each: sphere 48 × 22 segments = 2·48·21, torus 24 × 42 = 2·24·42.
  const ball = sphere({ radius: 0.4, widthSegments: 48, heightSegments: 22 });
  const ring = torus({ radius: 0.32, tube: 0.13, radialSegments: 24, tubularSegments: 42 });
  const objects: BenchObject[] = [floor(7)];
  for (let i = 0; i < 25; i++) {
    const x = (i % 5) - 2,
      z = Math.floor(i / 5) - 2;
    const isBall = i % 2 === 0;
    objects.push({
      mesh: isBall ? ball : ring,
      matrix: at(x * 1.1, isBall ? 0.4 : 0.13, z * 1.1),
      diffuse: palette(i),
      specular: [0.5, 0.5, 0.5],
      shininess: 48,
    });
  }
  return {
    name: 'grid-25',
    description: '25 spheres and tori on a floor, ≈ 50k triangles, 3 lights',
    objects,
    lights,
    camera: { position: [5.2, 4.8, 7.4], target: [0, 0.1, 0], fovY: 0.75, near: 0.1, far: 50 },
    background: [0.1, 0.1, 0.14],
  };
}

function manySmall(): BenchScene {
  const cube = box(0.3);
  const objects: BenchObject[] = [floor(12)];
  for (let i = 0; i < 1000; i++) {
    const x = (i % 40) - 19.5,
      z = Math.floor(i / 40) - 12;
    objects.push({
      mesh: cube,
      matrix: at(x * 0.27, 0.15 + (i % 7) * 0.12, z * 0.4, 0.8),
      diffuse: palette(i),
      specular: [0.3, 0.3, 0.3],
      shininess: 32,
    });
  }
  return {
    name: 'many-small',
    description: '1000 boxes (12 triangles each) on a floor: one draw call each, 3 lights',
    objects,
    lights,
    camera: { position: [0, 11, 13.5], target: [0, 0, 0.3], fovY: 0.8, near: 0.1, far: 60 },
    background: [0.1, 0.1, 0.14],
  };
}

function highPoly(): BenchScene {
  // 2·256·196 = 100 352 triangles.
  const ball = sphere({ radius: 1.2, widthSegments: 256, heightSegments: 197, name: 'high-poly sphere' });
  return {
    name: 'high-poly',
    description: 'one sphere of 100k triangles on a floor, 3 lights',
    objects: [
      floor(8),
      { mesh: ball, matrix: at(0, 1.2, 0), diffuse: [0.85, 0.85, 0.9], specular: [0.6, 0.6, 0.6], shininess: 80 },
    ],
    lights,
    camera: { position: [3, 3, 4.5], target: [0, 0.9, 0], fovY: 0.8, near: 0.1, far: 50 },
    background: [0.1, 0.1, 0.14],
  };
}

/** Every benchmark scene by name, in report order. */
export const benchScenes: ReadonlyMap<string, () => BenchScene> = new Map([
  ['grid-25', grid25],
  ['many-small', manySmall],
  ['high-poly', highPoly],
]);

/** Builds a scene by name; throws listing the known names otherwise. */
export function benchScene(name: string): BenchScene {
  const make = benchScenes.get(name);
  if (!make) throw new Error(`unknown benchmark scene "${name}"; known: ${[...benchScenes.keys()].join(', ')}`);
  return make();
}

/** Triangles a frame of `scene` draws. */
export function triangleCount(scene: BenchScene): number {
  return scene.objects.reduce((n, o) => n + o.mesh.triangleCount, 0);
}

/** The effectgraph scene graph and camera of a benchmark scene. */
export function effectgraphScene(spec: BenchScene): { scene: Scene; camera: PerspectiveCamera } {
  const children: SceneNode[] = spec.lights.map((l) => {
    switch (l.type) {
      case 'ambient':
        return new AmbientLight({ color: l.color, intensity: l.intensity });
      case 'directional':
        return new DirectionalLight({ color: l.color, intensity: l.intensity, direction: l.direction });
      default:
        return new PointLight({ color: l.color, intensity: l.intensity, position: l.position });
    }
  });
  for (const o of spec.objects) {
    children.push(
      new Group([
        new Transform(o.matrix),
        new Shape(o.mesh, { material: { diffuse: o.diffuse, specular: o.specular, shininess: o.shininess } }),
      ]),
    );
  }
  const scene = new Scene(children, { background: [...spec.background, 1] });
  const { position, target, fovY, near, far } = spec.camera;
  return { scene, camera: new PerspectiveCamera({ position, target, fovY, near, far }) };
}
