/**
 * Hard-shadow masks of the renderer against the ray-traced ones (DESIGN §5). A GL
 * mask is read honestly from two renders of the same scene into a float target, with
 * white diffuse, no specular and no ambient, so that each colour channel holds one
 * light's irradiance: once as declared and once without its `Shadowed` attributes.
 * A pixel is in shadow where the first is below half of the second. The comparison
 * counts only receiver pixels that the light reaches, away from the edges where
 * rasterisation and ray casting may legitimately differ, and prints every count.
 */
import { join } from 'node:path';
import type { GLDevice } from '../../src/gl/device.js';
import { RenderTarget } from '../../src/gl/framebuffer.js';
import type { Camera } from '../../src/scene/camera.js';
import { linearToSrgb } from '../../src/scene/color.js';
import { Group } from '../../src/scene/group.js';
import { DirectionalLight, PointLight, type PlacedLight } from '../../src/scene/light.js';
import type { Mesh } from '../../src/scene/mesh.js';
import type { SceneNode } from '../../src/scene/node.js';
import { Scene } from '../../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../../src/scene/shadow.js';
import type { ShadowSettings } from '../../src/scene/shadow-settings.js';
import { Shape } from '../../src/scene/shape.js';
import type { Transform } from '../../src/scene/transform.js';
import type { Renderer } from '../../src/renderer.js';
import type { Vec3 } from '../reference/camera-rays.js';
import { silhouetteBand } from '../reference/metrics.js';
import type { ReferenceImage, ReferenceRayTracer } from '../reference/ray-tracer.js';
import { shadowMask, type ReferenceLight, type ShadowRoles } from '../reference/shadow-mask.js';
import { outputDir, writePng, type Image } from './image-compare.js';

/** Where the mask images go: `test/output/shadows/<case>-{render,gl,reference,diff}.png`. */
export const shadowOutputDir = join(outputDir, 'shadows');

/** One light of a shadow scene; its colour channel carries its irradiance alone. */
export interface ShadowLightSpec {
  readonly key: string;
  /** 0 red, 1 green, 2 blue: the light's colour is that primary, so a render separates the lights. */
  readonly channel: 0 | 1 | 2;
  /** Makes the light with the given shadow settings; position and direction in world space (no beacon). */
  make(shadow: Partial<ShadowSettings>): PlacedLight;
}

/** One shape and the lights it casts and receives the shadow of (by light key). */
export interface ShadowShapeSpec {
  readonly name: string;
  readonly mesh: Mesh;
  /** Transforms before the shape, inside its own group. */
  readonly place?: readonly Transform[];
  readonly casts?: readonly string[];
  readonly receives?: readonly string[];
}

/** A scene of shapes and shadowed lights, seen by one camera. */
export interface ShadowSceneSpec {
  readonly name: string;
  readonly lights: readonly ShadowLightSpec[];
  readonly shapes: readonly ShadowShapeSpec[];
  readonly camera: Camera;
  /**
   * Trace also the mask a renderer ignoring the roles would draw, to check that no
   * shadow leaks where the roles forbid it (costs one more shadow ray per pixel).
   */
  readonly checkRoles?: boolean;
}

/** Which role attributes a build keeps: the declared scene, its unshadowed twin, the negative control. */
export interface RoleVariant {
  readonly shadowed: boolean;
  readonly casting: boolean;
}

/** A built scene and its lights by key. */
export interface BuiltShadowScene {
  readonly scene: Scene;
  readonly lights: ReadonlyMap<string, PlacedLight>;
}

/**
 * Builds the scene graph of `spec`. Shapes with the same roles share one group that
 * starts with their role attributes (poly attributes accumulate for the siblings
 * that follow, §5.5), each shape in its own group with its transforms. Materials are
 * white diffuse without specular, there is no ambient light and the background is
 * black, so the only light on a surface is that of the lights, one per channel.
 */
export function buildShadowScene(
  spec: ShadowSceneSpec,
  shadow: Partial<ShadowSettings>,
  variant: RoleVariant,
): BuiltShadowScene {
  const lights = new Map(spec.lights.map((l) => [l.key, l.make(shadow)] as const));
  const groups = new Map<string, { roles: SceneNode[]; shapes: SceneNode[] }>();
  for (const s of spec.shapes) {
    const casts = variant.casting ? (s.casts ?? []) : [];
    const receives = variant.shadowed ? (s.receives ?? []) : [];
    const signature = `${casts.join(',')}|${receives.join(',')}`;
    let group = groups.get(signature);
    if (!group) {
      const light = (key: string) => {
        const found = lights.get(key);
        if (!found) throw new Error(`${spec.name}: shape "${s.name}" names the unknown light "${key}"`);
        return found;
      };
      const roles = [
        ...casts.map((k) => new ShadowCasting({ light: light(k) })),
        ...receives.map((k) => new Shadowed({ light: light(k) })),
      ];
      groups.set(signature, (group = { roles, shapes: [] }));
    }
    const material = { diffuse: [1, 1, 1] as const, specular: [0, 0, 0] as const };
    group.shapes.push(new Group([...(s.place ?? []), new Shape(s.mesh, { name: s.name, material })]));
  }
  const children: SceneNode[] = [
    ...lights.values(),
    ...[...groups.values()].map((g) => new Group([...g.roles, ...g.shapes])),
  ];
  return { scene: new Scene(children, { background: [0, 0, 0, 1] }), lights };
}

/** The roles of one light over the reference's instances, from the spec (not from the graph). */
export function specRoles(spec: ShadowSceneSpec, tracer: ReferenceRayTracer, key: string): ShadowRoles {
  const byName = new Map(spec.shapes.map((s) => [s.name, s]));
  const of = (instance: number) => {
    const name = tracer.triangles.instances[instance]!.shape.name;
    const s = byName.get(name);
    if (!s) throw new Error(`${spec.name}: instance ${instance} ("${name}") is not in the spec`);
    return s;
  };
  return {
    casts: (i) => of(i).casts?.includes(key) ?? false,
    receives: (i) => of(i).receives?.includes(key) ?? false,
  };
}

/** The reference's view of a light in world space. */
export function referenceLight(light: PlacedLight): ReferenceLight {
  if (light.beacon) throw new Error(`${light.label()}: the shadow tests give lights in world space, without a beacon`);
  if (light instanceof DirectionalLight) return { direction: [...light.direction] as Vec3 };
  if (light instanceof PointLight) return { position: [...light.position] as Vec3 };
  throw new Error(`${light.label()}: not a directional, point or spot light`);
}

/** Unit vector from `p` towards the light. */
export function towardsLight(light: ReferenceLight, p: Vec3): Vec3 {
  if ('direction' in light) {
    const d = light.direction,
      l = Math.hypot(...d);
    return [-d[0] / l, -d[1] / l, -d[2] / l];
  }
  const d: Vec3 = [light.position[0] - p[0], light.position[1] - p[1], light.position[2] - p[2]];
  const l = Math.hypot(...d) || 1;
  return [d[0] / l, d[1] / l, d[2] / l];
}

/** A float RGBA image in linear light, rows bottom to top. */
export interface LinearImage {
  readonly width: number;
  readonly height: number;
  readonly data: Float32Array;
}

/**
 * Renders into an `rgba16f` target (linear light; half floats blend, which the
 * additive light passes need, where 32-bit floats would need EXT_float_blend) and
 * reads it back as floats.
 */
export function renderLinear(
  device: GLDevice,
  renderer: Renderer,
  scene: Scene,
  camera: Camera,
  width: number,
  height: number,
): LinearImage {
  const target = new RenderTarget(device, { width, height, color: ['rgba16f'], label: 'shadow test target' });
  try {
    renderer.render(scene, camera, { target });
    const { gl } = device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
    const data = new Float32Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, data);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    return { width, height, data };
  } finally {
    target.dispose();
  }
}

/** Thresholds of the GL mask. */
export interface MaskThresholds {
  /** A pixel is lit enough to decide where the unshadowed irradiance exceeds this (linear). */
  readonly litMin: number;
  /** In shadow where shadowed < `ratio` × unshadowed. */
  readonly ratio: number;
}

/** The GL mask of one channel: 1 where lit enough and darkened below `ratio` of the unshadowed render. */
export function glShadowMask(
  shadowed: LinearImage,
  unshadowed: LinearImage,
  channel: number,
  t: MaskThresholds,
): { mask: Uint8Array; lit: Uint8Array } {
  const pixels = shadowed.width * shadowed.height;
  const mask = new Uint8Array(pixels),
    lit = new Uint8Array(pixels);
  for (let p = 0; p < pixels; p++) {
    const on = unshadowed.data[p * 4 + channel]!,
      got = shadowed.data[p * 4 + channel]!;
    if (!(on > t.litMin)) continue;
    lit[p] = 1;
    if (got < t.ratio * on) mask[p] = 1;
  }
  return { mask, lit };
}

/** How a GL mask differs from the reference over the pixels where they must agree. */
export interface MaskComparison {
  readonly name: string;
  readonly width: number;
  readonly height: number;
  /** Receiver pixels of the reference (instance under Shadowed by this light). */
  readonly receivers: number;
  /** Receiver pixels lit in the unshadowed render. */
  readonly litReceivers: number;
  /**
   * Lit receiver pixels excused: in the 2-px band of reference mask edges (and how many
   * of those differ, for information), the 1-px id band, or on the terminator.
   */
  readonly excused: {
    readonly maskBand: number;
    readonly maskBandMismatched: number;
    readonly idBand: number;
    readonly terminator: number;
  };
  /** Pixels compared, and the reference's and GL's shadowed ones among them. */
  readonly compared: number;
  readonly referenceShadowed: number;
  readonly glShadowed: number;
  /** Compared pixels GL shadows and the reference does not, and the other way round. */
  readonly falseShadow: number;
  readonly missedShadow: number;
  /** (falseShadow + missedShadow) / compared. */
  readonly fraction: number;
  /** Lit pixels of shapes that do not receive this light's shadow, outside the id band, and GL-shadowed ones among them. */
  readonly nonReceivers: number;
  readonly nonReceiverShadowed: number;
  /** Whether the role-blind mask was traced; the role-only counts are 0 when not. */
  readonly roleChecked: boolean;
  /**
   * Lit pixels that a renderer ignoring the roles would shadow (every shape casting on
   * every shape) but the declared roles do not, outside the bands; GL-shadowed ones.
   */
  readonly roleOnly: number;
  readonly roleOnlyShadowed: number;
  /** The part of the role-only region on shapes that do not receive this light's shadow (self-shadow of a pure caster, say). */
  readonly roleOnlyOnNonReceivers: number;
  readonly roleOnlyOnNonReceiversShadowed: number;
  /** Per pixel: 0 background, 1 not compared, 2 agree lit, 3 agree shadowed, 4 false shadow, 5 missed shadow, 6 non-receiver. */
  readonly classes: Uint8Array;
  readonly glMask: Uint8Array;
  readonly referenceMask: Uint8Array;
}

/** Band radii of the comparison (the figures). */
export const MASK_EDGE_BAND = 2;
export const ID_BAND = 1;

/** The reference masks of one light: with the declared roles, and (if traced) with every shape casting on every shape. */
export interface ReferenceMasks {
  readonly declared: Uint8Array;
  readonly roleless: Uint8Array | null;
}

/** Traces the reference masks (the costly part: a shadow ray per pixel and mask). */
export function referenceMasks(
  tracer: ReferenceRayTracer,
  image: ReferenceImage,
  light: ReferenceLight,
  roles: ShadowRoles,
  roleless: boolean,
): ReferenceMasks {
  return {
    declared: shadowMask(tracer, image, light, roles),
    roleless: roleless ? shadowMask(tracer, image, light, { casts: () => true, receives: () => true }) : null,
  };
}

/**
 * Compares the GL mask of one light with the reference. The terminator — pixels
 * where the mesh's flat triangle and its interpolated shading normal disagree about
 * facing the light — is excused: the reference shadows by the triangle, the shading
 * by the smooth normal, and neither is the one right answer there.
 */
export function compareShadowMasks(
  name: string,
  image: ReferenceImage,
  light: ReferenceLight,
  roles: ShadowRoles,
  reference: ReferenceMasks,
  gl: { mask: Uint8Array; lit: Uint8Array },
): MaskComparison {
  const { width, height } = image;
  const pixels = width * height;
  const { declared: referenceMask, roleless } = reference;
  const maskBand = silhouetteBand(referenceMask, width, height, MASK_EDGE_BAND);
  const rolelessBand = roleless && silhouetteBand(roleless, width, height, MASK_EDGE_BAND);
  const idBand = silhouetteBand(image.ids, width, height, ID_BAND);
  const classes = new Uint8Array(pixels);
  let receivers = 0,
    litReceivers = 0,
    inMaskBand = 0,
    bandMismatched = 0,
    inIdBand = 0,
    terminator = 0;
  let compared = 0,
    referenceShadowed = 0,
    glShadowed = 0,
    falseShadow = 0,
    missedShadow = 0;
  let nonReceivers = 0,
    nonReceiverShadowed = 0,
    roleOnly = 0,
    roleOnlyShadowed = 0,
    roleOnlyOff = 0,
    roleOnlyOffShadowed = 0;
  for (let p = 0; p < pixels; p++) {
    const hit = image.hits[p];
    if (!hit) continue;
    const receives = roles.receives(hit.instance);
    const lit = gl.lit[p] === 1,
      shadowedGL = gl.mask[p] === 1;
    classes[p] = receives ? 1 : 6;
    if (!lit) continue;
    if (idBand[p]) {
      if (receives) inIdBand++;
      continue;
    }
    if (roleless && rolelessBand && roleless[p] && !referenceMask[p] && !rolelessBand[p] && !maskBand[p]) {
      roleOnly++;
      if (shadowedGL) roleOnlyShadowed++;
      if (!receives) {
        roleOnlyOff++;
        if (shadowedGL) roleOnlyOffShadowed++;
      }
    }
    if (!receives) {
      nonReceivers++;
      if (shadowedGL) nonReceiverShadowed++;
      continue;
    }
    litReceivers++;
    if (maskBand[p]) {
      inMaskBand++;
      if (shadowedGL !== (referenceMask[p] === 1)) bandMismatched++;
      continue;
    }
    const l = towardsLight(light, hit.point);
    const flat = dot(hit.faceNormal, l),
      smooth = dot(hit.normal, l);
    if (flat > 0 !== smooth > 0) {
      terminator++;
      continue;
    }
    compared++;
    const expected = referenceMask[p] === 1;
    if (expected) referenceShadowed++;
    if (shadowedGL) glShadowed++;
    if (shadowedGL && !expected) {
      falseShadow++;
      classes[p] = 4;
    } else if (!shadowedGL && expected) {
      missedShadow++;
      classes[p] = 5;
    } else classes[p] = expected ? 3 : 2;
  }
  for (let p = 0; p < pixels; p++) if (image.hits[p] && roles.receives(image.hits[p]!.instance)) receivers++;
  return {
    name,
    width,
    height,
    receivers,
    litReceivers,
    excused: { maskBand: inMaskBand, maskBandMismatched: bandMismatched, idBand: inIdBand, terminator },
    compared,
    referenceShadowed,
    glShadowed,
    falseShadow,
    missedShadow,
    fraction: compared === 0 ? 0 : (falseShadow + missedShadow) / compared,
    nonReceivers,
    nonReceiverShadowed,
    roleChecked: roleless !== null,
    roleOnly,
    roleOnlyShadowed,
    roleOnlyOnNonReceivers: roleOnlyOff,
    roleOnlyOnNonReceiversShadowed: roleOnlyOffShadowed,
    classes,
    glMask: gl.mask,
    referenceMask,
  };
}

function dot(a: Vec3, b: Vec3): number {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

const pct = (n: number, of: number) => (of === 0 ? '0.000' : ((100 * n) / of).toFixed(3));

/** The comparison in two lines of figures. */
export function formatMaskComparison(c: MaskComparison): string {
  return (
    `${c.name}: mismatch ${pct(c.falseShadow + c.missedShadow, c.compared)}% of ${c.compared} compared receiver pixels ` +
    `(${c.falseShadow} false shadow, ${c.missedShadow} missed; reference shadows ${c.referenceShadowed} = ${pct(c.referenceShadowed, c.compared)}%, GL ${c.glShadowed})\n` +
    `  ${c.receivers} receiver pixels, ${c.litReceivers} lit; excused: ${c.excused.maskBand} in the ${MASK_EDGE_BAND}-px mask-edge band (${pct(c.excused.maskBandMismatched, c.excused.maskBand)}% of them differ), ` +
    `${c.excused.idBand} in the ${ID_BAND}-px id band, ${c.excused.terminator} on the terminator; ` +
    `non-receivers: ${c.nonReceiverShadowed}/${c.nonReceivers} lit pixels shadowed; ` +
    (c.roleChecked
      ? `role-only region: ${c.roleOnlyShadowed}/${c.roleOnly} shadowed (${c.roleOnlyOnNonReceiversShadowed}/${c.roleOnlyOnNonReceivers} on non-receivers)`
      : 'role-only region not traced')
  );
}

const classColours: readonly (readonly [number, number, number])[] = [
  [0, 0, 0], // background
  [70, 70, 110], // receiver, not compared (unlit, band, terminator)
  [235, 235, 235], // agree: lit
  [90, 90, 90], // agree: shadowed
  [255, 40, 40], // false shadow: GL only
  [40, 110, 255], // missed shadow: reference only
  [40, 70, 40], // not a receiver of this light
];

/** Writes `<base>-gl.png`, `-reference.png` (white lit, grey shadowed receiver, dark green non-receiver) and `-diff.png`. */
export function writeMaskImages(base: string, c: MaskComparison): string[] {
  const { width, height } = c;
  const maskImage = (mask: Uint8Array): Image => {
    const data = new Uint8Array(width * height * 4);
    for (let p = 0; p < width * height; p++) {
      const cls = c.classes[p]!;
      const colour =
        cls === 0 ? classColours[0]! : cls === 6 ? classColours[6]! : mask[p] ? classColours[3]! : classColours[2]!;
      data.set([...colour, 255], p * 4);
    }
    return { width, height, data };
  };
  const diff = new Uint8Array(width * height * 4);
  for (let p = 0; p < width * height; p++) diff.set([...classColours[c.classes[p]!]!, 255], p * 4);
  const files = [`${base}-gl.png`, `${base}-reference.png`, `${base}-diff.png`];
  writePng(files[0]!, maskImage(c.glMask));
  writePng(files[1]!, maskImage(c.referenceMask));
  writePng(files[2]!, { width, height, data: diff });
  return files;
}

/** Writes a linear render as an sRGB PNG. */
export function writeLinearPng(path: string, image: LinearImage): void {
  const data = new Uint8Array(image.width * image.height * 4);
  for (let p = 0; p < image.width * image.height; p++) {
    for (let c = 0; c < 3; c++)
      data[p * 4 + c] = Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, image.data[p * 4 + c]!))));
    data[p * 4 + 3] = 255;
  }
  writePng(path, { width: image.width, height: image.height, data });
}
