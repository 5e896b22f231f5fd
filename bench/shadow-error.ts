/**
 * The error of a shadow technique against the ray-traced hard shadow (DESIGN §5;
 * test/reference/shadow-mask.ts): the share of receiver pixels, outside a 2-px band
 * at the reference mask's edges, whose shadowed/lit classification differs.
 *
 * The GL mask comes from two frames of the mask scene (white light only, white
 * diffuse): with and without `Shadowed`. Their ratio in linear light is the light's
 * visibility; a pixel is shadowed where it is below ½. Only pixels where the shadow
 * can be seen are compared: the light must reach them unshadowed (inside a spot's
 * cone) and meet the surface at more than a grazing angle (N·L ≥ 0.1 by the
 * reference's shading normal) — at the terminator the faceted reference geometry and
 * the smooth shading normals disagree about self-shadowing by design, whatever the
 * technique.
 */
import { srgbToLinear } from '../src/extend.js';
import { ReferenceRayTracer, type ReferenceImage } from '../test/reference/ray-tracer.js';
import { silhouetteBand } from '../test/reference/metrics.js';
import { shadowMask, type ReferenceLight } from '../test/reference/shadow-mask.js';
import { effectgraphShadowScene, type ShadowBenchScene } from './shadow-scenes.js';

/** The reference hard shadow and which of its pixels are compared. */
export interface ShadowReference {
  readonly width: number;
  readonly height: number;
  /** 1 = in shadow (the ray to the light meets a caster). */
  readonly mask: Uint8Array;
  /** 1 = a receiver facing the light at N·L ≥ 0.1 (by its shading normal). */
  readonly facing: Uint8Array;
  /** 1 = within the 2-px band at an edge of `mask`. */
  readonly band: Uint8Array;
  /** Seconds the ray tracer took. */
  readonly seconds: number;
}

/** How a GL mask differs from the reference. */
export interface ShadowError {
  /** Pixels compared: receivers the light reaches at N·L ≥ 0.1, outside the band. */
  readonly compared: number;
  /** Share of compared pixels classified differently, 0..1: the error figure. */
  readonly fraction: number;
  /** GL shadowed where the reference is lit (acne, an over-wide filter), share of compared pixels. */
  readonly falseShadow: number;
  /** GL lit where the reference is shadowed (light leaks, peter-panning), share of compared pixels. */
  readonly missedShadow: number;
  /** Share of compared pixels the reference has in shadow. */
  readonly referenceShadowed: number;
  /** The same count inside the band, where rasterisation and ray casting may legitimately disagree: shows edge placement. */
  readonly band: { readonly compared: number; readonly fraction: number };
}

/** Smallest N·L compared. */
const grazing = 0.1;
/** Band radius at the reference mask's edges (silhouetteBand: the pixels touching an edge, widened by one). */
const bandRadius = 2;

/** Ray-traces the scene's hard shadow at `width`×`height` (once per scene: a few seconds). */
export function shadowReference(spec: ShadowBenchScene, width: number, height: number): ShadowReference {
  const started = performance.now();
  const { scene, camera } = effectgraphShadowScene(spec, { shadow: {}, shadowed: true, mask: true });
  const tracer = new ReferenceRayTracer(scene);
  try {
    const image: ReferenceImage = tracer.render(camera, width, height);
    const l = spec.maskLight;
    const light: ReferenceLight =
      l.type === 'directional' ? { direction: [...l.direction] } : { position: [...l.position] };
    // objects[0], the floor, is instance 0 and receives only; every instance receives.
    const mask = shadowMask(tracer, image, light, { casts: (i) => i > 0, receives: () => true });
    const band = silhouetteBand(mask, width, height, bandRadius);
    const facing = new Uint8Array(width * height);
    image.hits.forEach((hit, p) => {
      if (!hit) return;
      let toLight: [number, number, number];
      if (l.type === 'directional') toLight = [-l.direction[0], -l.direction[1], -l.direction[2]];
      else toLight = [l.position[0] - hit.point[0], l.position[1] - hit.point[1], l.position[2] - hit.point[2]];
      const length = Math.hypot(...toLight);
      const nDotL = (hit.normal[0] * toLight[0] + hit.normal[1] * toLight[1] + hit.normal[2] * toLight[2]) / length;
      if (nDotL >= grazing) facing[p] = 1;
    });
    return { width, height, mask, facing, band, seconds: (performance.now() - started) / 1000 };
  } finally {
    tracer.dispose();
  }
}

const linear = Float64Array.from({ length: 256 }, (_, v) => srgbToLinear(v / 255));

/**
 * The GL mask from the two mask frames (RGBA8, GL row order): 1 shadowed, 0 lit,
 * 255 where the light does not reach the pixel even unshadowed (outside a cone).
 */
export function glShadowMask(shadowed: Uint8Array, unshadowed: Uint8Array): Uint8Array {
  const mask = new Uint8Array(shadowed.length / 4);
  for (let p = 0; p < mask.length; p++) {
    // The green channel: the light is white, so all three carry the same ratio.
    const lit = linear[unshadowed[4 * p + 1]!]!,
      seen = linear[shadowed[4 * p + 1]!]!;
    mask[p] = lit < 0.02 ? 255 : seen / lit < 0.5 ? 1 : 0;
  }
  return mask;
}

/** Compares a GL mask with the reference over the facing pixels the light reaches. */
export function shadowError(gl: Uint8Array, reference: ShadowReference): ShadowError {
  let compared = 0,
    falseShadow = 0,
    missedShadow = 0,
    referenceShadowed = 0,
    bandCompared = 0,
    bandWrong = 0;
  for (let p = 0; p < gl.length; p++) {
    if (!reference.facing[p] || gl[p] === 255) continue;
    const expected = reference.mask[p]!;
    if (reference.band[p]) {
      bandCompared++;
      if (gl[p] !== expected) bandWrong++;
      continue;
    }
    compared++;
    if (expected) referenceShadowed++;
    if (gl[p] === 1 && !expected) falseShadow++;
    if (gl[p] === 0 && expected) missedShadow++;
  }
  const share = (n: number, of = compared) => (of === 0 ? Number.NaN : n / of);
  return {
    compared,
    fraction: share(falseShadow + missedShadow),
    falseShadow: share(falseShadow),
    missedShadow: share(missedShadow),
    referenceShadowed: share(referenceShadowed),
    band: { compared: bandCompared, fraction: share(bandWrong, bandCompared) },
  };
}

/**
 * An image of the comparison (RGBA8, GL row order) to look at: grey lit and dark grey
 * shadowed where both agree, red where only GL shadows, cyan where only the
 * reference does, dim yellow in the band, black where nothing is compared.
 */
export function shadowErrorImage(gl: Uint8Array, reference: ShadowReference): Uint8Array {
  const out = new Uint8Array(gl.length * 4);
  const { mask, facing, band } = reference;
  for (let p = 0; p < gl.length; p++) {
    let c: [number, number, number] = [0, 0, 0];
    if (!facing[p] || gl[p] === 255) c = [0, 0, 0];
    else if (band[p]) c = [90, 80, 20];
    else if (gl[p] === mask[p]) c = mask[p] ? [70, 70, 70] : [190, 190, 190];
    else c = gl[p] === 1 ? [230, 40, 40] : [40, 220, 230];
    out.set([...c, 255], 4 * p);
  }
  return out;
}
