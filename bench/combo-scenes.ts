/**
 * The combo benchmark's scene as plain data (issue 11): grid-25's 25 spheres and tori
 * on its floor (the same meshes and lights as bench/scenes.ts), a directional and a
 * point light casting PCF shadows, a wall mirror behind the grid, one highlighted
 * (Silhouette) ball, and six glass objects in front of it drawn by sorted transparency.
 * effectgraph's scene graph is built here, three.js's twin in
 * bench/combo-three-scene.ts, from the same arrays. An effect subset switches effects
 * off without changing the triangles: no shadows (no casting, no receiving), the
 * mirror a plain chrome wall, no outline, the glass opaque.
 * The camera swings ±0.45 rad around the grid, and the centre ball bobs every frame,
 * so both renderers render their shadow maps and reflection every frame.
 */
import { mat4, vec3 } from 'gl-matrix';
import {
  AmbientLight,
  DirectionalLight,
  Group,
  Mirrored,
  PerspectiveCamera,
  PlanarMirror,
  PointLight,
  Scene,
  ShadowCasting,
  Shadowed,
  Shape,
  Silhouette,
  Transform,
  box,
  plane,
  sphere,
  type Color3,
  type Mesh,
  type Vector3,
} from '../src/index.js';
import type { PlacedLight, SceneNode } from '../src/extend.js';
import { benchScene, type BenchObject, type BenchScene } from './scenes.js';

/** Which effects a frame draws. */
export interface ComboEffects {
  readonly shadows: boolean;
  /** With shadows: which of the scene's shadowLights cast (indices into its base.lights); default all of them. */
  readonly shadowLights?: readonly number[];
  readonly mirror: boolean;
  readonly highlight: boolean;
  readonly transparency: boolean;
}

/** A named effect subset, as the report prints it. */
export interface ComboSubset {
  readonly name: string;
  readonly effects: ComboEffects;
}

const none: ComboEffects = { shadows: false, mirror: false, highlight: false, transparency: false };

/**
 * The subsets the bench times, from plain to "+ transparency" each adding one effect
 * to the one before (where the cost is), then each shadowing light alone (which
 * shadow costs it).
 */
export const comboSubsets: readonly ComboSubset[] = [
  { name: 'plain', effects: none },
  { name: 'shadows', effects: { ...none, shadows: true } },
  { name: '+ mirror', effects: { ...none, shadows: true, mirror: true } },
  { name: '+ highlight', effects: { ...none, shadows: true, mirror: true, highlight: true } },
  { name: '+ transparency', effects: { shadows: true, mirror: true, highlight: true, transparency: true } },
  { name: 'directional shadow only', effects: { ...none, shadows: true, shadowLights: [1] } },
  { name: 'point shadow only', effects: { ...none, shadows: true, shadowLights: [2] } },
];

/** The lights of `spec` that cast with `effects` (indices into its base.lights). */
export function castingLights(spec: ComboBenchScene, effects: ComboEffects): readonly number[] {
  return effects.shadows ? (effects.shadowLights ?? spec.shadowLights) : [];
}

/** A subset by name; throws listing the known names otherwise. */
export function comboSubset(name: string): ComboSubset {
  const subset = comboSubsets.find((s) => s.name === name);
  if (!subset) throw new Error(`unknown combo subset "${name}"; known: ${comboSubsets.map((s) => s.name).join(', ')}`);
  return subset;
}

/** The renderers compared: effectgraph, its three.js twin, and the twin highlighting with OutlinePass instead. */
export type ComboRenderer = 'effectgraph' | 'three' | 'three-outlinepass';

/** The renderers a subset is timed with: the OutlinePass variant only where there is a highlight. */
export function comboRenderers(subset: string): ComboRenderer[] {
  return comboSubset(subset).effects.highlight
    ? ['effectgraph', 'three', 'three-outlinepass']
    : ['effectgraph', 'three'];
}

/** A glass object: drawn with `alpha` when transparency is on, opaque otherwise. */
export interface GlassObject extends BenchObject {
  readonly alpha: number;
}

/** The combo scene. Colours are sRGB; lights in effectgraph's units (bench/scenes.ts). */
export interface ComboBenchScene {
  readonly description: string;
  /** grid-25: objects[0] is the floor, then the 25 casters; its ambient, directional and two point lights. */
  readonly base: BenchScene;
  readonly glass: readonly GlassObject[];
  /** The wall mirror: a plane facing +z, where it stands, its own material. */
  readonly mirror: BenchObject;
  /** Index into `base.lights` of the lights that cast shadows (the directional and the first point light). */
  readonly shadowLights: readonly number[];
  /** Shadow map size per light, texels per side (per cube face for the point light); the same in both renderers. */
  readonly mapSizes: readonly number[];
  /** Index into `base.objects` of the highlighted object. */
  readonly highlighted: number;
  /** sRGB outline colour and width in pixels. */
  readonly outline: { readonly color: Color3; readonly width: number };
  /** Index into `base.objects` of the object that moves every frame. */
  readonly mover: number;
  /** Share of the reflection in the mirror's colour. */
  readonly mirrorBrightness: number;
}

const at = (x: number, y: number, z: number, s = 1): number[] => [
  ...mat4.fromRotationTranslationScale(mat4.create(), [0, 0, 0, 1], [x, y, z], [s, s, s]),
];

/** The combo scene. */
export function comboBenchScene(): ComboBenchScene {
  const grid = benchScene('grid-25');
  // As the mirror bench's camera: the grid in front, the wall behind it in view.
  const base: BenchScene = { ...grid, camera: { ...grid.camera, position: [3.2, 3.9, 7.8], target: [0, 0.9, -0.9] } };
  // 992 triangles per ball (32 × 16 segments), 12 per box.
  const ball = sphere({ radius: 0.34, widthSegments: 32, heightSegments: 16, name: 'glass ball' });
  const cube = box(0.5);
  const tints: Color3[] = [
    [0.55, 0.8, 1],
    [1, 0.7, 0.6],
    [0.7, 1, 0.7],
  ];
  const glass: GlassObject[] = [];
  for (let i = 0; i < 6; i++) {
    glass.push({
      mesh: i % 2 === 0 ? ball : cube,
      matrix: at(-2.6 + i * 1.04, 0.36, 3.05),
      diffuse: tints[i % 3]!,
      specular: [0.6, 0.6, 0.6],
      shininess: 64,
      alpha: 0.4,
    });
  }
  return {
    description:
      'grid-25 (25 spheres and tori, ≈ 50k triangles) on its floor, ambient + a directional and a point light casting PCF shadows ' +
      '+ one unshadowed point light, a 7 × 2.6 wall mirror behind the grid, one highlighted ball, 6 glass objects in front (α 0.4)',
    base,
    glass,
    mirror: {
      mesh: plane({ width: 7, height: 2.6, name: 'wall mirror' }),
      matrix: at(0, 1.3, -3.2),
      diffuse: [0.8, 0.8, 0.82],
      specular: [0.9, 0.9, 0.9],
      shininess: 96,
    },
    shadowLights: [1, 2],
    mapSizes: [1024, 512],
    // The ball at x = -1.1 in the grid's fourth row: in front, and seen in the mirror.
    highlighted: 17,
    outline: { color: [1, 0.55, 0], width: 3 },
    mover: 13,
    mirrorBrightness: 0.85,
  };
}

/** The mover's matrix in frame `n` (n = 0 is its resting place): up to 0.3 above it and back every 12 frames. */
export function comboMoverMatrix(spec: ComboBenchScene, n: number): number[] {
  const m = mat4.clone(spec.base.objects[spec.mover]!.matrix as unknown as mat4);
  m[13]! += 0.15 * (1 - Math.cos((2 * Math.PI * n) / 12));
  return [...m];
}

/** The camera position in frame `n`: swung ±0.45 rad about the vertical through the target, a period of 40 frames; n = 0 is the base view. */
export function comboCameraPosition(spec: ComboBenchScene, n: number): Vector3 {
  const { position, target } = spec.base.camera;
  const angle = 0.45 * Math.sin((2 * Math.PI * n) / 40);
  const p = vec3.rotateY(vec3.create(), position as unknown as vec3, target as unknown as vec3, angle);
  return [p[0]!, p[1]!, p[2]!];
}

/** Triangles of one camera view of the scene: grid, glass and mirror. */
export function comboTriangles(spec: ComboBenchScene): number {
  const meshes: Mesh[] = [...spec.base.objects.map((o) => o.mesh), ...spec.glass.map((g) => g.mesh), spec.mirror.mesh];
  return meshes.reduce((n, m) => n + m.triangleCount, 0);
}

/** The effectgraph scene of a subset, with the handles a frame changes. */
export interface EffectgraphComboScene {
  readonly scene: Scene;
  readonly camera: PerspectiveCamera;
  /** Places the camera and the mover as in frame `n`. */
  setFrame(n: number): void;
}

const materialOf = (o: BenchObject, alpha = 1) => ({
  diffuse: o.diffuse,
  specular: o.specular,
  shininess: o.shininess,
  alpha,
});

/**
 * The effectgraph scene graph of `spec` with `effects`: lights first, Shadowed and
 * Mirrored over everything that follows (floor, glass, grid), ShadowCasting over the
 * grid only (the floor, glass and mirror cast nothing, as in the three.js twin), the
 * mirror last. The planar mirror's technique is left to `auto`.
 */
export function effectgraphComboScene(spec: ComboBenchScene, effects: ComboEffects): EffectgraphComboScene {
  const lights: PlacedLight[] = [];
  const casting = castingLights(spec, effects);
  const children: SceneNode[] = spec.base.lights.map((l, i) => {
    const s = casting.includes(i) ? spec.shadowLights.indexOf(i) : -1;
    const shadow = s >= 0 ? { shadow: { technique: 'shadow-map' as const, mapSize: spec.mapSizes[s]! } } : {};
    let light: SceneNode;
    switch (l.type) {
      case 'ambient':
        return new AmbientLight({ color: l.color, intensity: l.intensity });
      case 'directional':
        light = new DirectionalLight({ color: l.color, intensity: l.intensity, direction: l.direction, ...shadow });
        break;
      case 'point':
        light = new PointLight({ color: l.color, intensity: l.intensity, position: l.position, ...shadow });
        break;
    }
    if (s >= 0) lights.push(light as PlacedLight);
    return light;
  });
  const mirror = new PlanarMirror({ brightness: spec.mirrorBrightness });
  children.push(...lights.map((light) => new Shadowed({ light })));
  if (effects.mirror) children.push(new Mirrored({ mirror }));
  const [floor, ...casters] = spec.base.objects;
  children.push(
    new Group([new Transform(floor!.matrix), new Shape(floor!.mesh, { name: 'floor', material: materialOf(floor!) })]),
  );
  let mover: Transform | undefined;
  const grid: SceneNode[] = lights.map((light) => new ShadowCasting({ light }));
  casters.forEach((o, k) => {
    const i = k + 1;
    const transform = new Transform(o.matrix);
    if (i === spec.mover) mover = transform;
    const highlight =
      effects.highlight && i === spec.highlighted
        ? [new Silhouette({ color: spec.outline.color, width: spec.outline.width })]
        : [];
    grid.push(new Group([transform, ...highlight, new Shape(o.mesh, { material: materialOf(o) })]));
  });
  children.push(new Group(grid));
  spec.glass.forEach((g, i) => {
    children.push(
      new Group([
        new Transform(g.matrix),
        new Shape(g.mesh, { name: `glass ${i}`, material: materialOf(g, effects.transparency ? g.alpha : 1) }),
      ]),
    );
  });
  children.push(
    new Group([
      new Transform(spec.mirror.matrix),
      ...(effects.mirror ? [mirror] : []),
      new Shape(spec.mirror.mesh, { name: spec.mirror.mesh.name, material: materialOf(spec.mirror) }),
    ]),
  );
  const scene = new Scene(children, { background: [...spec.base.background, 1] });
  const { target, fovY, near, far } = spec.base.camera;
  const camera = new PerspectiveCamera({ position: comboCameraPosition(spec, 0), target, fovY, near, far });
  return {
    scene,
    camera,
    setFrame: (n) => {
      camera.position = comboCameraPosition(spec, n);
      mover!.matrix = comboMoverMatrix(spec, n);
    },
  };
}
