/**
 * The shadow benchmark's scenes as plain data: the 25 spheres and tori of grid-25 on
 * its floor (the same meshes), lit by ambient light and one shadowing light — a
 * directional light, or a spot light — so that effectgraph (here) and three.js
 * (bench/shadow-three-scene.ts) draw the same triangles in the same light. Every
 * object casts and receives; the floor receives only. In "dynamic" frames one
 * caster bobs up and down, so a shadow map that is reused while nothing changes
 * must be rendered again every frame.
 */
import { mat4 } from 'gl-matrix';
import {
  AmbientLight,
  DirectionalLight,
  Group,
  PerspectiveCamera,
  Scene,
  ShadowCasting,
  Shadowed,
  Shape,
  SpotLight,
  Transform,
  type Color3,
  type ShadowSettings,
  type Vector3,
} from '../src/index.js';
import type { PlacedLight, SceneNode } from '../src/extend.js';
import { benchScene, type BenchObject, type BenchScene } from './scenes.js';

/** The light whose shadow is measured, in effectgraph's units (radiance `color × intensity`, over distance² for the spot). */
export type ShadowBenchLight =
  | { readonly type: 'directional'; readonly color: Color3; readonly intensity: number; readonly direction: Vector3 }
  | {
      readonly type: 'spot';
      readonly color: Color3;
      readonly intensity: number;
      readonly position: Vector3;
      readonly direction: Vector3;
      readonly angle: number;
      readonly penumbra: number;
    };

/** A shadow benchmark scene. */
export interface ShadowBenchScene {
  readonly name: string;
  readonly description: string;
  /** objects[0] is the floor (receives only); the others cast and receive. */
  readonly objects: readonly BenchObject[];
  readonly ambient: { readonly color: Color3; readonly intensity: number };
  readonly light: ShadowBenchLight;
  /** The same light for the shadow mask: white, and not brighter than 1 (linear) on any receiver. */
  readonly maskLight: ShadowBenchLight;
  readonly camera: BenchScene['camera'];
  readonly background: readonly [number, number, number];
  /** Index into `objects` of the caster that moves in dynamic frames. */
  readonly mover: number;
}

/** The mover's matrix in frame `n` (n = 0 is its resting place, the one the error is measured in). */
export function moverMatrix(spec: ShadowBenchScene, n: number): number[] {
  const m = mat4.clone(spec.objects[spec.mover]!.matrix as unknown as mat4);
  // Up to 0.3 above its place and back, a full period every 12 frames: every frame differs.
  m[13]! += 0.15 * (1 - Math.cos((2 * Math.PI * n) / 12));
  return [...m];
}

function shadowScene(light: 'directional' | 'spot'): ShadowBenchScene {
  const grid = benchScene('grid-25');
  // From the left and low (30° elevation): long shadows fall on the floor and on neighbours, on the side the camera sees.
  const direction: Vector3 = [0.9, -0.6, -0.5];
  const common = {
    objects: grid.objects,
    ambient: { color: [0.6, 0.65, 0.8] as Color3, intensity: 0.15 },
    camera: grid.camera,
    background: grid.background,
    // The centre ball (i = 12 of grid-25, at the origin): inside the casters' footprint, so the fitted frustum hardly moves.
    mover: 13,
  };
  if (light === 'directional') {
    return {
      ...common,
      name: 'grid-25 directional',
      description:
        'grid-25 (25 spheres and tori, ≈ 50k triangles) on its floor, ambient + one directional light casting',
      light: { type: 'directional', color: [1, 0.95, 0.85], intensity: 1, direction },
      maskLight: { type: 'directional', color: [1, 1, 1], intensity: 1, direction },
    };
  }
  const position: Vector3 = [-4.2, 4.2, 2.6];
  const spot = {
    position,
    direction: [-position[0], -position[1], -position[2]] as Vector3,
    angle: 0.62,
    penumbra: 0.1,
  };
  return {
    ...common,
    name: 'grid-25 spot',
    description: 'the same objects, ambient + one spot light casting (perspective shadow map)',
    // ≈ 1 at the nearest receivers (about 5.5 from the light), like the directional light.
    light: { type: 'spot', color: [1, 0.95, 0.85], intensity: 40, ...spot },
    maskLight: { type: 'spot', color: [1, 1, 1], intensity: 25, ...spot },
  };
}

/** Every shadow benchmark scene by name, in report order. */
export const shadowBenchScenes: ReadonlyMap<string, () => ShadowBenchScene> = new Map([
  ['directional', () => shadowScene('directional')],
  ['spot', () => shadowScene('spot')],
]);

/** Builds a shadow scene by name. */
export function shadowBenchScene(name: string): ShadowBenchScene {
  const make = shadowBenchScenes.get(name);
  if (!make) throw new Error(`unknown shadow scene "${name}"; known: ${[...shadowBenchScenes.keys()].join(', ')}`);
  return make();
}

/** How an effectgraph twin of a shadow scene is built. */
export interface ShadowSceneOptions {
  /** The light's shadow settings (technique, map size, taps…). */
  readonly shadow: Partial<ShadowSettings>;
  /** With `Shadowed(light)` on the receivers; without, the light is unshadowed everywhere (the mask's denominator). */
  readonly shadowed: boolean;
  /** Mask rendering: no ambient light, white light, white diffuse and no specular on every object, black background. */
  readonly mask: boolean;
}

/** An effectgraph scene of `spec`, with the moving caster's Transform to move it. */
export interface EffectgraphShadowScene {
  readonly scene: Scene;
  readonly camera: PerspectiveCamera;
  readonly light: PlacedLight;
  readonly mover: Transform;
}

/** The effectgraph scene graph of a shadow benchmark scene. */
export function effectgraphShadowScene(spec: ShadowBenchScene, options: ShadowSceneOptions): EffectgraphShadowScene {
  const l = options.mask ? spec.maskLight : spec.light;
  const light: PlacedLight =
    l.type === 'directional'
      ? new DirectionalLight({ color: l.color, intensity: l.intensity, direction: l.direction, shadow: options.shadow })
      : new SpotLight({
          color: l.color,
          intensity: l.intensity,
          position: l.position,
          direction: l.direction,
          angle: l.angle,
          penumbra: l.penumbra,
          shadow: options.shadow,
        });
  const children: SceneNode[] = [light];
  if (!options.mask) children.push(new AmbientLight({ color: spec.ambient.color, intensity: spec.ambient.intensity }));
  let mover: Transform | undefined;
  spec.objects.forEach((o, i) => {
    const transform = new Transform(o.matrix);
    if (i === spec.mover) mover = transform;
    const material = options.mask
      ? { diffuse: [1, 1, 1] as Color3, specular: [0, 0, 0] as Color3, shininess: 1 }
      : { diffuse: o.diffuse, specular: o.specular, shininess: o.shininess };
    children.push(
      new Group([
        transform,
        ...(i > 0 ? [new ShadowCasting({ light })] : []),
        ...(options.shadowed ? [new Shadowed({ light })] : []),
        new Shape(o.mesh, { material }),
      ]),
    );
  });
  const background = options.mask ? [0, 0, 0, 1] : [...spec.background, 1];
  const scene = new Scene(children, { background: background as [number, number, number, number] });
  const { position, target, fovY, near, far } = spec.camera;
  return { scene, camera: new PerspectiveCamera({ position, target, fovY, near, far }), light, mover: mover! };
}
