/**
 * Hard shadows against the ray tracer (§3.4.2, §5.5, DESIGN §5). Every scene is
 * rendered twice into a float target — as declared, and without its `Shadowed`
 * attributes — with white diffuse, no specular and no ambient, each light in its own
 * colour channel; a pixel is in shadow where the first render is below half of the
 * second. The resulting mask is compared with the ray-traced hard-shadow mask on the
 * receiver pixels the light reaches, outside a 2-px band around the reference's
 * shadow edges and the 1-px band around instance silhouettes. Acceptance (issue):
 * mismatch ≤ 0.5 % for shadow volumes and ≤ 2 % for shadow maps at 2048², for a
 * directional, a spot and a point light, and with two lights at once.
 *
 * Images: test/output/shadows/<case>-<technique>-{render,unshadowed}.png and
 * <case>-<technique>[-<light>]-{gl,reference,diff}.png.
 * In the diff: white/grey = lit/shadowed in both, red = shadow only in GL, blue = shadow
 * only in the reference, slate = receiver not compared (unlit or in a band), dark green
 * = not a receiver of that light.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box, cylinder, plane, sphere, torus } from '../src/scene/generators.js';
import { DirectionalLight, PointLight, SpotLight } from '../src/scene/light.js';
import { Mesh } from '../src/scene/mesh.js';
import type { ShadowSettings, ShadowTechniqueName } from '../src/scene/shadow-settings.js';
import { Transform } from '../src/scene/transform.js';
import { Renderer } from '../src/renderer.js';
import {
  buildShadowScene,
  compareShadowMasks,
  formatMaskComparison,
  glShadowMask,
  referenceLight,
  referenceMasks,
  renderLinear,
  shadowOutputDir,
  specRoles,
  writeLinearPng,
  writeMaskImages,
  type MaskComparison,
  type MaskThresholds,
  type ReferenceMasks,
  type ShadowLightSpec,
  type ShadowSceneSpec,
  type ShadowShapeSpec,
} from './helpers/shadow-masks.js';
import { ReferenceRayTracer, type ReferenceImage } from './reference/ray-tracer.js';
import type { ReferenceLight, ShadowRoles } from './reference/shadow-mask.js';

/** The hard-shadow techniques under test; each runs every scene below. */
type HardShadowTechnique = Extract<ShadowTechniqueName, 'shadow-map' | 'shadow-volume'>;
const techniques: readonly HardShadowTechnique[] = ['shadow-map', 'shadow-volume'];

/** The issue's acceptance figures: mismatch over compared receiver pixels, outside the bands. */
const MAX_MISMATCH: Readonly<Record<HardShadowTechnique, number>> = { 'shadow-map': 0.02, 'shadow-volume': 0.005 };
/** The technique `explain()` must name for the light: a silent fallback to another technique would void the figure. */
const TECHNIQUE_CLASS: Readonly<Record<HardShadowTechnique, string>> = {
  'shadow-map': 'ShadowMapTechnique',
  'shadow-volume': 'ShadowVolumeTechnique',
};
/** The acceptance is stated at 2048² maps; 9-tap PCF is the default filter. */
const MAP_SIZE = 2048;
/**
 * The reference must shadow at least this share of the compared pixels — twice the
 * largest allowed mismatch — so that a renderer drawing no shadow at all fails every
 * scene with room to spare; and at least this many pixels, so the figure is not noise.
 */
const MIN_SHADOW_SHARE = 2 * Math.max(...Object.values(MAX_MISMATCH));
const MIN_SHADOW_PIXELS = 800;
/**
 * In shadow below half the unshadowed irradiance (a hard shadow is 0, lit is 1, PCF
 * gives the fraction in between). Lit enough to decide above 1e-4 linear: the lights
 * give 0.01–1 where they reach, half floats resolve ~6e-5 near 0, so back faces and
 * pixels outside a spot cone (exactly 0) are left out and everything lit is kept.
 */
const THRESHOLDS: MaskThresholds = { litMin: 1e-4, ratio: 0.5 };

const size = 320;
const device = createHeadlessDevice(64, 64);
after(() => device.dispose());

const colours: readonly [number, number, number][] = [
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
];

function directional(key: string, channel: 0 | 1 | 2, direction: [number, number, number]): ShadowLightSpec {
  return {
    key,
    channel,
    make: (shadow) => new DirectionalLight({ name: key, direction, color: colours[channel], shadow }),
  };
}
function spot(
  key: string,
  channel: 0 | 1 | 2,
  position: [number, number, number],
  target: [number, number, number],
  angle: number,
  intensity: number,
): ShadowLightSpec {
  const direction: [number, number, number] = [
    target[0] - position[0],
    target[1] - position[1],
    target[2] - position[2],
  ];
  return {
    key,
    channel,
    make: (shadow) =>
      new SpotLight({
        name: key,
        position,
        direction,
        angle,
        penumbra: 0.1,
        intensity,
        color: colours[channel],
        shadow,
      }),
  };
}
function point(
  key: string,
  channel: 0 | 1 | 2,
  position: [number, number, number],
  intensity: number,
): ShadowLightSpec {
  return {
    key,
    channel,
    make: (shadow) => new PointLight({ name: key, position, intensity, color: colours[channel], shadow }),
  };
}

// ---- meshes ----------------------------------------------------------------------------------------------------

const ball = sphere({ radius: 0.6, widthSegments: 48, heightSegments: 24 });
const ring = torus({ radius: 0.6, tube: 0.16, radialSegments: 24, tubularSegments: 64 });
const pole = cylinder({ radius: 0.07, height: 3.2, radialSegments: 24 });
const flat = (width: number, height = width) => plane({ width, height });
/** A floor plane in y = 0 facing up. */
const floorPlace = [Transform.rotate(-Math.PI / 2, [1, 0, 0])];

/**
 * A closed box seen from inside: six quads facing inwards, welded into a closed
 * 2-manifold (shadow volumes need closed casters), floor at y = 0.
 */
function room(width: number, height: number, depth: number): Mesh {
  const a = width / 2,
    c = depth / 2,
    h = height;
  // Each quad: corner o, edges u and v; it faces u × v.
  const quads: [number[], number[], number[]][] = [
    [
      [-a, 0, -c],
      [0, 0, 2 * c],
      [2 * a, 0, 0],
    ], // floor, +Y
    [
      [-a, h, -c],
      [2 * a, 0, 0],
      [0, 0, 2 * c],
    ], // ceiling, −Y
    [
      [-a, 0, -c],
      [0, h, 0],
      [0, 0, 2 * c],
    ], // x = −a, +X
    [
      [a, 0, -c],
      [0, 0, 2 * c],
      [0, h, 0],
    ], // x = +a, −X
    [
      [-a, 0, -c],
      [2 * a, 0, 0],
      [0, h, 0],
    ], // z = −c, +Z
    [
      [-a, 0, c],
      [0, h, 0],
      [2 * a, 0, 0],
    ], // z = +c, −Z
  ];
  const positions: number[] = [],
    normals: number[] = [],
    indices: number[] = [];
  for (const [o, u, v] of quads) {
    const n = [u[1]! * v[2]! - u[2]! * v[1]!, u[2]! * v[0]! - u[0]! * v[2]!, u[0]! * v[1]! - u[1]! * v[0]!];
    const l = Math.hypot(...n);
    const base = positions.length / 3;
    for (const [s, t] of [
      [0, 0],
      [1, 0],
      [1, 1],
      [0, 1],
    ] as const) {
      positions.push(o[0]! + s * u[0]! + t * v[0]!, o[1]! + s * u[1]! + t * v[1]!, o[2]! + s * u[2]! + t * v[2]!);
      normals.push(n[0]! / l, n[1]! / l, n[2]! / l);
    }
    indices.push(base, base + 1, base + 2, base, base + 2, base + 3);
  }
  return new Mesh({ name: 'room', positions, normals, indices });
}

// ---- measuring -------------------------------------------------------------------------------------------------

interface Reference {
  readonly tracer: ReferenceRayTracer;
  readonly image: ReferenceImage;
  /** Per light key: the traced masks. */
  readonly masks: Map<string, ReferenceMasks>;
  ms: number;
}
const references = new Map<ShadowSceneSpec, Reference>();
after(() => {
  for (const r of references.values()) r.tracer.dispose();
});

/** The ray-traced view of a scene, once per scene (roles do not change the triangles). */
function reference(spec: ShadowSceneSpec): Reference {
  let r = references.get(spec);
  if (!r) {
    const start = performance.now();
    const tracer = new ReferenceRayTracer(buildShadowScene(spec, {}, { shadowed: true, casting: true }).scene);
    const image = tracer.render(spec.camera, size, size);
    r = { tracer, image, masks: new Map(), ms: performance.now() - start };
    references.set(spec, r);
  }
  return r;
}

/** The reference masks of one light of a scene, traced once. */
function referenceFor(
  spec: ShadowSceneSpec,
  key: string,
  light: ReferenceLight,
): { ref: Reference; masks: ReferenceMasks; roles: ShadowRoles } {
  const ref = reference(spec);
  const roles = specRoles(spec, ref.tracer, key);
  let masks = ref.masks.get(key);
  if (!masks) {
    const start = performance.now();
    masks = referenceMasks(ref.tracer, ref.image, light, roles, spec.checkRoles ?? false);
    ref.ms += performance.now() - start;
    ref.masks.set(key, masks);
  }
  return { ref, masks, roles };
}

/** What one scene measured with one technique: a comparison per light. */
interface Measured {
  readonly comparisons: ReadonlyMap<string, MaskComparison>;
  readonly explain: string;
}

/**
 * Renders `spec` with `technique` as declared and without Shadowed, compares every
 * light's mask with the reference, prints the figures and writes the images.
 */
function measure(
  spec: ShadowSceneSpec,
  technique: HardShadowTechnique,
  options: { settings?: Partial<ShadowSettings>; lights?: readonly string[] } = {},
): Measured {
  const settings = { technique, mapSize: MAP_SIZE, ...options.settings };
  const lights = options.lights ?? spec.lights.map((l) => l.key);
  // Settings other than the acceptance's name the images and lines apart.
  const variant = Object.entries(options.settings ?? {})
    .map(([k, v]) => ` ${k} ${v}`)
    .join('');
  const renderer = new Renderer(device);
  try {
    const start = performance.now();
    const declared = buildShadowScene(spec, settings, { shadowed: true, casting: true });
    const shadowed = renderLinear(device, renderer, declared.scene, spec.camera, size, size);
    const explain = renderer.explain();
    const unshadowed = renderLinear(
      device,
      renderer,
      buildShadowScene(spec, settings, { shadowed: false, casting: true }).scene,
      spec.camera,
      size,
      size,
    );
    const glMs = performance.now() - start;
    for (const key of lights) {
      const label = declared.lights.get(key)!.label();
      assert.ok(
        explain.includes(`${TECHNIQUE_CLASS[technique]} for ${label}`),
        `${spec.name}: ${label} is not shadowed by the ${TECHNIQUE_CLASS[technique]}:\n${explain}`,
      );
    }
    const base = join(shadowOutputDir, `${spec.name}-${technique}${variant.replace(/ /g, '-')}`);
    writeLinearPng(`${base}-render.png`, shadowed);
    writeLinearPng(`${base}-unshadowed.png`, unshadowed);
    const comparisons = new Map<string, MaskComparison>();
    let ref: Reference | undefined;
    for (const key of lights) {
      const light = spec.lights.find((l) => l.key === key)!;
      const name = `${spec.name} [${technique}${variant}]${spec.lights.length > 1 ? ` ${key}` : ''}`;
      const towards = referenceLight(declared.lights.get(key)!);
      const traced = referenceFor(spec, key, towards);
      ref = traced.ref;
      const c = compareShadowMasks(
        name,
        traced.ref.image,
        towards,
        traced.roles,
        traced.masks,
        glShadowMask(shadowed, unshadowed, light.channel, THRESHOLDS),
      );
      console.log(formatMaskComparison(c));
      writeMaskImages(spec.lights.length > 1 ? `${base}-${key}` : base, c);
      comparisons.set(key, c);
    }
    console.log(
      `${spec.name} [${technique}${variant}]: GL ${glMs.toFixed(0)} ms for two ${size}² renders; reference ${ref!.ms.toFixed(0)} ms so far (view and shadow rays), ` +
        `${ref!.tracer.triangles.instanceOf.length} triangles; images ${base}-*.png`,
    );
    return { comparisons, explain };
  } finally {
    renderer.dispose();
  }
}

/** The acceptance check on one light's comparison. */
function expectHardShadow(c: MaskComparison, technique: HardShadowTechnique, max = MAX_MISMATCH[technique]): void {
  assert.ok(c.compared > 2000, `${c.name}: only ${c.compared} receiver pixels compared; the scene shows too little`);
  assert.ok(
    c.referenceShadowed >= MIN_SHADOW_PIXELS && c.referenceShadowed >= MIN_SHADOW_SHARE * c.compared,
    `${c.name}: the reference shadows ${c.referenceShadowed} of ${c.compared} compared pixels; the scene cannot tell a missing shadow`,
  );
  assert.ok(c.glShadowed > 0, `${c.name}: GL draws no shadow at all`);
  assert.ok(
    c.fraction <= max,
    `${c.name}: ${(c.fraction * 100).toFixed(3)}% of compared receiver pixels differ (${c.falseShadow} false, ${c.missedShadow} missed) > ${(max * 100).toFixed(1)}%`,
  );
  assert.equal(
    c.nonReceiverShadowed,
    0,
    `${c.name}: ${c.nonReceiverShadowed} lit pixels of shapes that do not receive the shadow are darkened`,
  );
  if (c.roleChecked)
    assert.equal(
      c.roleOnlyShadowed,
      0,
      `${c.name}: ${c.roleOnlyShadowed} pixels are shadowed where only a caster without the role could shadow them`,
    );
}

/**
 * The negative control: the same scene without ShadowCasting shadows nothing — the
 * renders with and without Shadowed agree at every lit pixel.
 */
function expectNoShadowWithoutCasters(spec: ShadowSceneSpec, technique: HardShadowTechnique): void {
  const settings = { technique, mapSize: MAP_SIZE };
  const renderer = new Renderer(device);
  try {
    const uncast = renderLinear(
      device,
      renderer,
      buildShadowScene(spec, settings, { shadowed: true, casting: false }).scene,
      spec.camera,
      size,
      size,
    );
    const plain = renderLinear(
      device,
      renderer,
      buildShadowScene(spec, settings, { shadowed: false, casting: false }).scene,
      spec.camera,
      size,
      size,
    );
    for (const light of spec.lights) {
      const { mask, lit } = glShadowMask(uncast, plain, light.channel, THRESHOLDS);
      const shadowed = mask.reduce((n, v) => n + v, 0),
        litPixels = lit.reduce((n, v) => n + v, 0);
      console.log(
        `${spec.name} [${technique}] without ShadowCasting, ${light.key}: ${shadowed} of ${litPixels} lit pixels shadowed`,
      );
      assert.ok(litPixels > 1000, `${spec.name}: ${light.key} lights only ${litPixels} pixels`);
      assert.equal(
        shadowed,
        0,
        `${spec.name}: ${shadowed} pixels are shadowed by ${light.key} although nothing casts its shadow`,
      );
    }
  } finally {
    renderer.dispose();
  }
}

/**
 * A point light's shadow must be right on every cube face it is seen through, and the
 * scenes must use several: the point scene shows shadow through all six faces, the
 * room through five (nothing casts onto its ceiling), each with ≥ 100 pixels outside
 * the bands.
 */
const MIN_CUBE_FACES = 5;
const MIN_FACE_SHADOW_PIXELS = 100;
const cubeFaceNames = ['+X', '−X', '+Y', '−Y', '+Z', '−Z'];

/** Splits a point light's comparison by the cube face (major axis from the light) each compared pixel is looked up in. */
function expectCubeFaces(spec: ShadowSceneSpec, c: MaskComparison, technique: HardShadowTechnique): void {
  const light = referenceLight(spec.lights[0]!.make({}));
  assert.ok('position' in light, `${spec.name}: not a point light`);
  const { image } = reference(spec);
  const faces = cubeFaceNames.map(() => ({ compared: 0, shadowed: 0, mismatched: 0 }));
  c.classes.forEach((cls, p) => {
    if (cls < 2 || cls > 5) return;
    const d = image.hits[p]!.point.map((v, k) => v - light.position[k]!);
    const axis = [0, 1, 2].reduce((best, k) => (Math.abs(d[k]!) > Math.abs(d[best]!) ? k : best), 0);
    const face = faces[axis * 2 + (d[axis]! < 0 ? 1 : 0)]!;
    face.compared++;
    if (cls === 3 || cls === 5) face.shadowed++;
    if (cls === 4 || cls === 5) face.mismatched++;
  });
  console.log(
    `${c.name} by cube face: ${faces.map((f, i) => `${cubeFaceNames[i]} ${f.mismatched}/${f.compared} differ (${f.shadowed} shadowed)`).join(', ')}`,
  );
  const used = faces.filter((f) => f.shadowed >= MIN_FACE_SHADOW_PIXELS).length;
  assert.ok(used >= MIN_CUBE_FACES, `${c.name}: shadows are seen through only ${used} cube faces`);
  // Per face only where the face shows enough for a percentage to mean something.
  for (const [i, f] of faces.entries())
    assert.ok(
      f.compared < 1000 || f.mismatched <= MAX_MISMATCH[technique] * f.compared,
      `${c.name}: cube face ${cubeFaceNames[i]}: ${f.mismatched} of ${f.compared} compared pixels differ`,
    );
}

// ---- the acceptance scenes -------------------------------------------------------------------------------------

const both = (key: string): Pick<ShadowShapeSpec, 'casts' | 'receives'> => ({ casts: [key], receives: [key] });

/** A floor with a box, a sphere, a tilted torus and a long thin leaning cylinder; every caster also receives. */
function casterSet(key: string): ShadowShapeSpec[] {
  return [
    { name: 'floor', mesh: flat(12), place: floorPlace, receives: [key] },
    {
      name: 'box',
      mesh: box({ width: 1, height: 1.2, depth: 0.8 }),
      place: [Transform.translate(0.4, 0.6, 0.1), Transform.rotate(0.4, [0, 1, 0])],
      ...both(key),
    },
    { name: 'ball', mesh: ball, place: [Transform.translate(-1.2, 1.5, -0.6)], ...both(key) },
    {
      name: 'ring',
      mesh: ring,
      place: [Transform.translate(-1.3, 0.9, 1.5), Transform.rotate(1.1, [1, 0, 0.3])],
      ...both(key),
    },
    {
      name: 'pole',
      mesh: pole,
      place: [Transform.translate(0.6, 1.3, -1.8), Transform.rotate(0.5, [0, 1, 0]), Transform.rotate(1.25, [0, 0, 1])],
      ...both(key),
    },
  ];
}

const overview = new PerspectiveCamera({ fovY: 0.7, near: 0.5, far: 40, position: [4, 5.5, 6], target: [0, 0.4, 0.2] });

const directionalScene: ShadowSceneSpec = {
  name: 'directional',
  lights: [directional('sun', 0, [0.8, -0.6, 0.4])],
  shapes: casterSet('sun'),
  camera: overview,
};

const spotScene: ShadowSceneSpec = {
  name: 'spot',
  lights: [spot('spot', 0, [-3, 4.5, -1.5], [0.5, 0, 0.5], 0.6, 36)],
  shapes: casterSet('spot'),
  camera: overview,
};

/** A lamp low in the middle, casters on four sides, one below and one under a plate above it: every cube face but one sees a shadow. */
const pointScene: ShadowSceneSpec = {
  name: 'point',
  lights: [point('lamp', 0, [0, 1.5, 0], 6)],
  shapes: [
    { name: 'floor', mesh: flat(10), place: floorPlace, receives: ['lamp'] },
    {
      name: 'plate',
      mesh: flat(4),
      place: [Transform.translate(0, 3.2, 0), Transform.rotate(Math.PI / 2, [1, 0, 0])],
      receives: ['lamp'],
    },
    {
      name: 'box',
      mesh: box(0.8),
      place: [Transform.translate(1.7, 0.5, 0.2), Transform.rotate(0.3, [0, 1, 0])],
      ...both('lamp'),
    },
    {
      name: 'ball',
      mesh: sphere({ radius: 0.45, widthSegments: 48, heightSegments: 24 }),
      place: [Transform.translate(-1.6, 0.7, 0.3)],
      ...both('lamp'),
    },
    {
      name: 'ring',
      mesh: ring,
      place: [Transform.translate(0.2, 0.8, -1.7), Transform.rotate(Math.PI / 2, [1, 0, 0])],
      ...both('lamp'),
    },
    {
      name: 'post',
      mesh: cylinder({ radius: 0.2, height: 1.2 }),
      place: [Transform.translate(0.3, 0.6, 1.7)],
      ...both('lamp'),
    },
    {
      name: 'cap',
      mesh: sphere({ radius: 0.3, widthSegments: 32, heightSegments: 16 }),
      place: [Transform.translate(0.4, 2.4, -0.2)],
      ...both('lamp'),
    },
    {
      name: 'pebble',
      mesh: sphere({ radius: 0.2, widthSegments: 32, heightSegments: 16 }),
      place: [Transform.translate(0.3, 0.8, 0.4)],
      ...both('lamp'),
    },
  ],
  // Low enough to see the plate's underside as well as the floor.
  camera: new PerspectiveCamera({ fovY: 1.0, near: 0.3, far: 40, position: [4.5, 2.0, 5.5], target: [0, 1.3, 0] }),
};

/** A red sun and a green spot, each with its own casters and receivers. */
const twoLightScene: ShadowSceneSpec = {
  name: 'two-lights',
  lights: [directional('sun', 0, [0.8, -0.6, 0.4]), spot('spot', 1, [3.5, 4.5, -2.5], [-0.5, 0, 0.5], 0.65, 40)],
  shapes: [
    { name: 'floor', mesh: flat(12), place: floorPlace, receives: ['sun', 'spot'] },
    {
      name: 'box',
      mesh: box({ width: 1.1, height: 1, depth: 1.1 }),
      place: [Transform.translate(0.3, 0.5, -0.2)],
      casts: ['sun', 'spot'],
      receives: ['sun', 'spot'],
    },
    // Casts for the sun only, and receives the spot's shadow only.
    { name: 'ball', mesh: ball, place: [Transform.translate(-1.3, 1.4, -0.8)], casts: ['sun'], receives: ['spot'] },
    // Casts for the spot only, and receives the sun's shadow only.
    {
      name: 'post',
      mesh: cylinder({ radius: 0.2, height: 2 }),
      place: [Transform.translate(1.4, 1, -1.6)],
      casts: ['spot'],
      receives: ['sun'],
    },
    {
      name: 'ring',
      mesh: ring,
      place: [Transform.translate(-1.2, 0.9, 1.3), Transform.rotate(1.1, [1, 0, 0.3])],
      casts: ['sun', 'spot'],
    },
  ],
  camera: overview,
  checkRoles: true,
};

const acceptance = [directionalScene, spotScene, pointScene, twoLightScene];

for (const spec of acceptance) {
  describe(`hard shadows of a ${spec.name === 'two-lights' ? 'directional and a spot light at once' : `${spec.name} light`} match the ray tracer`, () => {
    for (const technique of techniques) {
      test(`${technique}: mismatch ≤ ${(MAX_MISMATCH[technique] * 100).toFixed(1)}% of receiver pixels outside the bands, for every light`, () => {
        const { comparisons } = measure(spec, technique);
        for (const c of comparisons.values()) expectHardShadow(c, technique);
        if (spec === pointScene) expectCubeFaces(spec, comparisons.get('lamp')!, technique);
      });
      test(`${technique}: without ShadowCasting the scene shows no shadow`, () =>
        expectNoShadowWithoutCasters(spec, technique));
    }
  });
}

// ---- cause and effect (§5.5) ----------------------------------------------------------------------------------

/**
 * A red sun A and a green sun B. A torus and a pillar cast both shadows but receive
 * none, and a ball above the pillar would shadow its top for A; a ball that casts only
 * B's shadow would shadow the floor for A if roles leaked between lights.
 */
const causeEffectScene: ShadowSceneSpec = {
  name: 'cause-effect',
  lights: [directional('A', 0, [0.8, -0.6, 0.4]), directional('B', 1, [-0.7, -0.45, 0.3])],
  shapes: [
    { name: 'floor', mesh: flat(12), place: floorPlace, receives: ['A', 'B'] },
    {
      name: 'ring',
      mesh: ring,
      place: [Transform.translate(-1.3, 0.6, 1.2), Transform.rotate(0.5, [1, 0, 0])],
      casts: ['A', 'B'],
    },
    {
      name: 'pillar',
      mesh: box({ width: 0.7, height: 1.6, depth: 0.7 }),
      place: [Transform.translate(0.8, 0.8, -0.4)],
      casts: ['A', 'B'],
    },
    {
      name: 'hat',
      mesh: sphere({ radius: 0.3, widthSegments: 32, heightSegments: 16 }),
      place: [Transform.translate(0.3, 2.0, -0.65)],
      casts: ['A'],
      receives: ['A'],
    },
    { name: 'B-only', mesh: ball, place: [Transform.translate(-0.6, 1.2, -1.6)], casts: ['B'], receives: ['A', 'B'] },
  ],
  camera: overview,
  checkRoles: true,
};

/**
 * A role leak is a logic error, not a sampling one, so outside the bands not one pixel
 * may show it; the region where only a leak could shadow must cover at least this many
 * pixels for that to mean something.
 */
const MIN_ROLE_REGION = 300;

describe('cause and effect are separate (§5.5)', () => {
  for (const technique of techniques) {
    test(`${technique}: a shape that casts but does not receive shows no shadow on itself, nor of others`, () => {
      const { comparisons } = measure(causeEffectScene, technique);
      const a = comparisons.get('A')!;
      expectHardShadow(a, technique);
      // The torus's own shadow on itself and the hat's on the pillar's top, had they received.
      assert.ok(
        a.roleOnlyOnNonReceivers >= MIN_ROLE_REGION,
        `${a.name}: the region only a role leak would shadow on the pure casters has ${a.roleOnlyOnNonReceivers} pixels`,
      );
      assert.equal(
        a.roleOnlyOnNonReceiversShadowed,
        0,
        `${a.name}: ${a.roleOnlyOnNonReceiversShadowed} pixels of casters that do not receive are shadowed`,
      );
      expectHardShadow(comparisons.get('B')!, technique);
    });

    test(`${technique}: a receiver of light A is not shadowed by a caster of light B only`, () => {
      const { comparisons } = measure(causeEffectScene, technique, { lights: ['A'] });
      const a = comparisons.get('A')!;
      const onReceivers = a.roleOnly - a.roleOnlyOnNonReceivers,
        shadowed = a.roleOnlyShadowed - a.roleOnlyOnNonReceiversShadowed;
      console.log(
        `${a.name}: B-only caster's would-be A shadow on receivers: ${shadowed} of ${onReceivers} pixels shadowed`,
      );
      assert.ok(
        onReceivers >= MIN_ROLE_REGION,
        `${a.name}: the B-only caster's would-be A shadow covers only ${onReceivers} receiver pixels`,
      );
      assert.equal(shadowed, 0, `${a.name}: ${shadowed} receiver pixels are shadowed for A by a caster of B only`);
    });
  }
});

// ---- extreme cases (issue: grazing light, long thin casters, light inside geometry, huge receiver, near/far) ---

/**
 * Grazing light: a floor slab that casts and receives (so its own depth is in the map:
 * the acne case) lit from 0.5° and 10° above the horizon, with one tower. False shadow
 * on floor pixels the reference sees lit must stay below this share of them at every
 * elevation: acne is a systematic error on a surface where the reference leaves no
 * doubt, so it gets the tighter of the issue's two figures. Without any bias it covers
 * about half the floor (the control below).
 */
const MAX_GRAZING_FALSE_SHADOW = 0.005;
const grazingElevations = [0.5, 10];

const grazingScenes = new Map<number, ShadowSceneSpec>();
/** One spec per elevation, so the reference is traced once for it. */
function grazingScene(degrees: number): ShadowSceneSpec {
  const e = (degrees * Math.PI) / 180;
  const known = grazingScenes.get(degrees);
  if (known) return known;
  const spec: ShadowSceneSpec = {
    name: `grazing-${degrees}deg`,
    lights: [directional('sun', 0, [Math.cos(e) * 0.8, -Math.sin(e), Math.cos(e) * 0.6])],
    shapes: [
      // A closed slab rather than a plane: shadow volumes need closed casters too.
      {
        name: 'floor',
        mesh: box({ width: 10, height: 0.2, depth: 10 }),
        place: [Transform.translate(0, -0.1, 0)],
        ...both('sun'),
      },
      {
        name: 'tower',
        mesh: box({ width: 0.8, height: 0.8, depth: 0.8 }),
        place: [Transform.translate(-2.5, 0.4, -2.5)],
        ...both('sun'),
      },
    ],
    camera: overview,
  };
  grazingScenes.set(degrees, spec);
  return spec;
}

/** A 1000 × 1000 floor under the casters of the first scene, seen out to the horizon. */
const hugeFloorScene: ShadowSceneSpec = {
  name: 'huge-floor',
  lights: [directional('sun', 0, [0.8, -0.6, 0.4])],
  shapes: [
    { name: 'floor', mesh: flat(1000), place: floorPlace, receives: ['sun'] },
    ...casterSet('sun').filter((s) => s.name !== 'floor'),
  ],
  // Low enough that the far edge of the floor, 500 away, is in view just under the horizon.
  camera: new PerspectiveCamera({ fovY: 0.7, near: 0.5, far: 3000, position: [4, 2.6, 6], target: [0, 0.3, 0] }),
};

/**
 * A point light inside a closed room that casts and receives (the light is inside the
 * caster's bounds and inside the solid), seen from inside too: a ball and a box throw
 * shadows on the floor and on the walls, through several cube faces.
 */
const roomScene: ShadowSceneSpec = {
  name: 'lamp-in-room',
  lights: [point('lamp', 0, [0.3, 1.6, -0.2], 5)],
  shapes: [
    { name: 'room', mesh: room(6, 3, 6), ...both('lamp') },
    {
      name: 'ball',
      mesh: sphere({ radius: 0.4, widthSegments: 48, heightSegments: 24 }),
      place: [Transform.translate(-0.6, 1.3, -0.8)],
      ...both('lamp'),
    },
    {
      name: 'box',
      mesh: box(0.7),
      place: [Transform.translate(1.3, 0.35, -0.6), Transform.rotate(0.5, [0, 1, 0])],
      ...both('lamp'),
    },
    {
      name: 'post',
      mesh: cylinder({ radius: 0.12, height: 1.2 }),
      place: [Transform.translate(-0.4, 1.4, 1.0), Transform.rotate(1.2, [1, 0, 0])],
      ...both('lamp'),
    },
  ],
  camera: new PerspectiveCamera({
    fovY: 1.3,
    near: 0.05,
    far: 20,
    position: [2.7, 2.8, 2.7],
    target: [-0.6, 0.6, -0.6],
  }),
};

/**
 * A wire 6 long and 0.012 thick (1 : 500) over a floor, seen from straight above
 * through a 0.24-unit-wide view (its shadow ~16 px wide): the map, fitted to the wire's
 * whole footprint, gives its width ~4 texels and must keep the shadow unbroken.
 */
const thinCasterScene: ShadowSceneSpec = {
  name: 'thin-caster',
  lights: [directional('sun', 0, [-0.3, -1, -0.2])],
  shapes: [
    { name: 'floor', mesh: flat(12), place: floorPlace, receives: ['sun'] },
    {
      name: 'wire',
      mesh: cylinder({ radius: 0.006, height: 6, radialSegments: 16 }),
      place: [
        Transform.translate(0, 0.8, 0),
        Transform.rotate(0.6, [0, 1, 0]),
        Transform.rotate(Math.PI / 2, [0, 0, 1]),
      ],
      casts: ['sun'],
    },
  ],
  // Perspective with a narrow field: shadow volumes refuse orthographic cameras.
  camera: new PerspectiveCamera({
    fovY: 2 * Math.atan(0.12 / 3),
    near: 1,
    far: 10,
    position: [-0.24, 3, -0.16],
    target: [-0.24, 0, -0.16],
    up: [0, 0, -1],
  }),
};

/**
 * Near/far extremes of the light: a spot light 20 above a floor slab that casts and
 * receives, with a 2-mm chip 1 cm below the lamp (its shadow is 4 units across on
 * the floor) and a ball near the floor: a shadow map's frustum spans ~1e-2 to ~30,
 * where 24-bit depth is coarsest at the far end, on the self-shadowing floor.
 */
const spotNearFarScene: ShadowSceneSpec = {
  name: 'spot-near-far',
  lights: [spot('spot', 0, [0, 20, 0], [0.6, 0, 0.4], 0.45, 400)],
  shapes: [
    {
      name: 'floor',
      mesh: box({ width: 24, height: 0.2, depth: 24 }),
      place: [Transform.translate(0, -0.1, 0)],
      ...both('spot'),
    },
    {
      name: 'chip',
      mesh: box({ width: 0.002, height: 0.0005, depth: 0.002 }),
      place: [Transform.translate(-0.0015, 19.99, 0.001)],
      ...both('spot'),
    },
    { name: 'ball', mesh: ball, place: [Transform.translate(2.5, 1, 2.5)], ...both('spot') },
  ],
  camera: new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 60, position: [4, 12, 12], target: [1, 0, 1] }),
};

/**
 * Near/far extremes for shadow volumes (§3.4.2: z-fail needs an infinite far plane):
 * the camera sits inside a roof's shadow volume with near 1e-3, and its far plane cuts
 * the floor, so every volume runs out through the far plane. Shadow maps do not depend
 * on the camera's planes; this runs for the volume technique only.
 */
const nearFarScene: ShadowSceneSpec = {
  name: 'near-far',
  lights: [directional('sun', 0, [0.3, -1, 0.2])],
  shapes: [
    { name: 'floor', mesh: flat(40), place: floorPlace, receives: ['sun'] },
    {
      name: 'roof',
      mesh: box({ width: 3, height: 0.2, depth: 3 }),
      place: [Transform.translate(0, 2.6, 0)],
      ...both('sun'),
    },
    { name: 'ball', mesh: ball, place: [Transform.translate(-1.5, 0.9, -4.5)], ...both('sun') },
    { name: 'box', mesh: box(1), place: [Transform.translate(2, 0.5, -6)], ...both('sun') },
  ],
  camera: new PerspectiveCamera({ fovY: 1.2, near: 1e-3, far: 12, position: [0.8, 1.6, 1.5], target: [0, 0, -4] }),
};
const nearFarTechniques: readonly HardShadowTechnique[] = ['shadow-volume'];

describe('extreme cases', () => {
  for (const technique of techniques) {
    test(`${technique}: grazing light at ${grazingElevations.join('°, ')}° on a self-shadowing floor: false shadow ≤ ${MAX_GRAZING_FALSE_SHADOW * 100}% of lit floor pixels`, () => {
      for (const degrees of grazingElevations) {
        const c = measure(grazingScene(degrees), technique).comparisons.get('sun')!;
        const lit = c.compared - c.referenceShadowed;
        console.log(
          `${c.name}: false shadow on ${c.falseShadow} of ${lit} pixels the reference sees lit (${((100 * c.falseShadow) / lit).toFixed(3)}%)`,
        );
        assert.ok(lit > 5000, `${c.name}: only ${lit} lit floor pixels compared`);
        assert.ok(
          c.falseShadow <= MAX_GRAZING_FALSE_SHADOW * lit,
          `${c.name}: false shadow (acne) on ${c.falseShadow} of ${lit} lit pixels`,
        );
        expectHardShadow(c, technique);
      }
    });

    if (technique === 'shadow-map') {
      test('shadow-map: without depth bias the grazing floor shows acne — the figure above can see it', () => {
        const c = measure(grazingScene(grazingElevations[0]!), technique, {
          settings: { slopeBias: 0, normalBias: 0 },
        }).comparisons.get('sun')!;
        const lit = c.compared - c.referenceShadowed;
        console.log(
          `${c.name}: false shadow on ${c.falseShadow} of ${lit} lit pixels (${((100 * c.falseShadow) / lit).toFixed(1)}%)`,
        );
        assert.ok(
          c.falseShadow > 10 * MAX_GRAZING_FALSE_SHADOW * lit,
          `${c.name}: no acne without bias; the grazing scene does not test acne`,
        );
      });
    }

    test(`${technique}: a 1000 × 1000 receiver plane under small casters`, () => {
      expectHardShadow(measure(hugeFloorScene, technique).comparisons.get('sun')!, technique);
    });

    test(`${technique}: a point light inside a closed room that casts and receives, camera inside too`, () => {
      const c = measure(roomScene, technique).comparisons.get('lamp')!;
      expectHardShadow(c, technique);
      expectCubeFaces(roomScene, c, technique);
    });

    test(`${technique}: a spot light with a caster 1 cm from it and a self-shadowing floor 20 away`, () => {
      expectHardShadow(measure(spotNearFarScene, technique).comparisons.get('spot')!, technique);
    });

    test(`${technique}: a long thin caster keeps an unbroken shadow`, () => {
      expectHardShadow(measure(thinCasterScene, technique).comparisons.get('sun')!, technique);
    });
  }

  for (const technique of nearFarTechniques) {
    const enabled = techniques.includes(technique);
    test(
      `${technique}: camera inside a shadow volume, near 1e-3, far plane cutting the volumes`,
      { skip: enabled ? false : `${technique} is not enabled in this file's technique list` },
      () => expectHardShadow(measure(nearFarScene, technique).comparisons.get('sun')!, technique),
    );
  }
});

// ---- the measure itself ----------------------------------------------------------------------------------------

describe('the comparison can fail', () => {
  /** The reference traced for a light turned by this angle about the vertical must miss the acceptance figure of shadow maps. */
  const TURN_DEGREES = 5;
  test(`a ${TURN_DEGREES}° error in the light direction exceeds ${MAX_MISMATCH['shadow-map'] * 100}% mismatch`, () => {
    const spec = directionalScene;
    const renderer = new Renderer(device);
    const settings = { technique: techniques[0]!, mapSize: MAP_SIZE };
    const shadowed = renderLinear(
      device,
      renderer,
      buildShadowScene(spec, settings, { shadowed: true, casting: true }).scene,
      spec.camera,
      size,
      size,
    );
    const unshadowed = renderLinear(
      device,
      renderer,
      buildShadowScene(spec, settings, { shadowed: false, casting: true }).scene,
      spec.camera,
      size,
      size,
    );
    renderer.dispose();
    const ref = reference(spec);
    const d = spec.lights[0]!.make({}) as DirectionalLight,
      a = (TURN_DEGREES * Math.PI) / 180;
    const turned: ReferenceLight = {
      direction: [
        d.direction[0] * Math.cos(a) - d.direction[2] * Math.sin(a),
        d.direction[1],
        d.direction[0] * Math.sin(a) + d.direction[2] * Math.cos(a),
      ],
    };
    const roles = specRoles(spec, ref.tracer, 'sun');
    const c = compareShadowMasks(
      `${spec.name} [${settings.technique}] against a light turned ${TURN_DEGREES}°`,
      ref.image,
      turned,
      roles,
      referenceMasks(ref.tracer, ref.image, turned, roles, false),
      glShadowMask(shadowed, unshadowed, 0, THRESHOLDS),
    );
    console.log(formatMaskComparison(c));
    assert.ok(
      c.fraction > MAX_MISMATCH['shadow-map'],
      `${c.name}: only ${(c.fraction * 100).toFixed(3)}% mismatch; the bands hide a wrong light`,
    );
  });
});
