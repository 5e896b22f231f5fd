/**
 * The mirror benchmark's scenes as plain data: the 25 spheres and tori of grid-25 on
 * its floor (the same meshes and lights) with one mirror — a wall behind the grid
 * (a PlanarMirror on a plane(), stencil or texture technique) or a chrome ball
 * floating above the centre (an EnvironmentMirror, cube of `size`² per face) — so that
 * effectgraph (here) and three.js (bench/mirror-three-scene.ts: Reflector, CubeCamera)
 * draw the same triangles. Every object is Mirrored in the mirror. In "dynamic" frames
 * the centre ball bobs up and down (seen in both mirrors), so a cube map that is reused
 * while nothing changes must be rendered again every frame.
 */
import { mat4 } from 'gl-matrix';
import {
  EnvironmentMirror,
  Group,
  Material,
  Mirrored,
  type PerspectiveCamera,
  PlanarMirror,
  Scene,
  Shape,
  Transform,
  plane,
  sphere,
  type Color3,
  type Mesh,
} from '../src/index.js';
import type { SceneNode } from '../src/extend.js';
import { benchScene, effectgraphScene, type BenchObject, type BenchScene } from './scenes.js';

/** Which mirror a scene has. */
export type MirrorKind = 'wall' | 'sphere';

/** A mirror benchmark scene. */
export interface MirrorBenchScene {
  readonly name: MirrorKind;
  readonly description: string;
  /** grid-25's lights, camera (aimed a little higher, at the mirror) and background. */
  readonly base: BenchScene;
  /** The mirror's shape: a plane (facing +z) or a sphere, and where it stands. */
  readonly mirror: {
    readonly mesh: Mesh;
    readonly matrix: readonly number[];
    readonly centre: readonly [number, number, number];
  };
  /** Index into `base.objects` of the object that moves in dynamic frames. */
  readonly mover: number;
}

const at = (x: number, y: number, z: number): number[] => [...mat4.fromTranslation(mat4.create(), [x, y, z])];

/** A mirror benchmark scene by kind. */
export function mirrorBenchScene(kind: MirrorKind): MirrorBenchScene {
  const grid = benchScene('grid-25');
  const base: BenchScene = { ...grid, camera: { ...grid.camera, position: [3.2, 3.9, 7.8], target: [0, 0.9, -0.9] } };
  if (kind === 'wall') {
    return {
      name: kind,
      base,
      mover: 13,
      description:
        'grid-25 (25 spheres and tori, ≈ 50k triangles, 3 lights) on its floor, a 7 × 2.6 wall mirror (plane) behind it',
      mirror: {
        mesh: plane({ width: 7, height: 2.6, name: 'wall mirror' }),
        matrix: at(0, 1.3, -3.2),
        centre: [0, 1.3, -3.2],
      },
    };
  }
  return {
    name: kind,
    base,
    mover: 13,
    description: 'the same grid with a chrome ball (r = 0.7, 4k triangles) floating above its centre',
    mirror: {
      mesh: sphere({ radius: 0.7, widthSegments: 64, heightSegments: 32, name: 'chrome mirror' }),
      matrix: at(0, 1.85, 0),
      centre: [0, 1.85, 0],
    },
  };
}

/** The mover's matrix in frame `n` (n = 0 is its resting place, the one the error is measured in). */
export function moverMatrix(spec: MirrorBenchScene, n: number): number[] {
  const m = mat4.clone(spec.base.objects[spec.mover]!.matrix as unknown as mat4);
  // Up to 0.3 above its place and back, a full period every 12 frames: every frame differs.
  m[13]! += 0.15 * (1 - Math.cos((2 * Math.PI * n) / 12));
  return [...m];
}

/** The mirror technique of one setting. */
export type MirrorSetting =
  | { readonly kind: 'wall'; readonly technique: 'stencil' | 'texture' }
  | { readonly kind: 'sphere'; readonly size: number };

/** How the effectgraph twin is built: shaded (timing) or flat-coloured by instance id (error). */
export interface MirrorSceneOptions {
  readonly setting: MirrorSetting;
  /** No lights, every shape emissive in its own colour (set by the caller), brightness 1. */
  readonly ids: boolean;
}

/** An effectgraph scene, its camera, the mover's Transform and every shape's Material in order (objects, then the mirror). */
export interface EffectgraphMirrorScene {
  readonly scene: Scene;
  readonly camera: PerspectiveCamera;
  readonly mover: Transform;
  readonly materials: readonly Material[];
}

/** The effectgraph scene graph of a mirror scene with `options.setting`'s mirror. */
export function effectgraphMirrorScene(spec: MirrorBenchScene, options: MirrorSceneOptions): EffectgraphMirrorScene {
  const s = options.setting;
  const brightness = options.ids ? 1 : 0.85;
  const mirror =
    s.kind === 'wall'
      ? new PlanarMirror({ brightness, technique: s.technique })
      : new EnvironmentMirror({ brightness, size: s.size });
  const { scene: lit, camera } = effectgraphScene(spec.base);
  const lights = options.ids ? [] : lit.children.filter((c) => !(c instanceof Group));
  const materials: Material[] = [];
  const material = (o: Pick<BenchObject, 'diffuse' | 'specular' | 'shininess'>): Material => {
    const m = options.ids
      ? new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0] })
      : new Material({ diffuse: o.diffuse, specular: o.specular, shininess: o.shininess });
    materials.push(m);
    return m;
  };
  let mover: Transform | undefined;
  const objects: SceneNode[] = spec.base.objects.map((o, i) => {
    const transform = new Transform(o.matrix);
    if (i === spec.mover) mover = transform;
    return new Group([transform, new Shape(o.mesh, { attributes: [material(o)] })]);
  });
  const chrome: Color3 = [0.8, 0.8, 0.82];
  const mirrorGroup = new Group([
    new Transform(spec.mirror.matrix),
    mirror,
    new Shape(spec.mirror.mesh, {
      name: spec.mirror.mesh.name,
      attributes: [material({ diffuse: chrome, specular: [0.9, 0.9, 0.9], shininess: 96 })],
    }),
  ]);
  // The id frame's background: dark, and no palette colour.
  const background = [...(options.ids ? [0.02, 0.02, 0.02] : spec.base.background), 1] as [
    number,
    number,
    number,
    number,
  ];
  const scene = new Scene([...lights, new Mirrored({ mirror }), ...objects, mirrorGroup], { background });
  return { scene, camera, mover: mover!, materials };
}

/** The settings the bench runs, in report order. */
export const mirrorSettings: readonly MirrorSetting[] = [
  { kind: 'wall', technique: 'stencil' },
  { kind: 'wall', technique: 'texture' },
  ...[64, 128, 256, 512].map((size): MirrorSetting => ({ kind: 'sphere', size })),
];

/** How the report names a setting. */
export function settingLabel(s: MirrorSetting): string {
  return s.kind === 'wall' ? `${s.technique} mirror` : `environment mirror ${s.size}²`;
}

/** The technique class that must draw the setting, as `explain()` names it. */
export function drawnBy(s: MirrorSetting): RegExp {
  return s.kind === 'sphere'
    ? /EnvironmentMirrorTechnique/
    : s.technique === 'stencil'
      ? /StencilMirrorTechnique/
      : /TextureMirrorTechnique/;
}
