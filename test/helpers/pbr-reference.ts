/**
 * A CPU evaluation of glTF 2.0's metallic-roughness BRDF, written from the
 * specification (appendix B) in float64, independent of the GLSL: GGX distribution,
 * Smith height-correlated visibility, Schlick Fresnel, Lambert diffuse, and the
 * normative mix of the dielectric and metal lobes. The library's light units: a light
 * of intensity I gives irradiance π·I, so outgoing radiance is π·BRDF·cosθ·I.
 */
import type { PerspectiveCamera } from '../../src/scene/camera.js';
import { linearToSrgb } from '../../src/scene/color.js';
import type { Scene } from '../../src/scene/scene.js';
import type { Vec3 } from '../reference/camera-rays.js';
import { ReferenceRayTracer } from '../reference/ray-tracer.js';

/** A metallic-roughness surface: linear base colour, metallic, perceptual roughness. */
export interface PBRSurface {
  readonly base: readonly [number, number, number];
  readonly metallic: number;
  readonly roughness: number;
}

const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const normalize = (a: Vec3): Vec3 => {
  const l = Math.hypot(a[0], a[1], a[2]);
  return [a[0] / l, a[1] / l, a[2] / l];
};

/** Outgoing linear radiance at a point of normal `n` seen along `v` (towards the eye), lit from `l` (towards the light) with `radiance` (linear, per channel). */
export function pbrDirect(surface: PBRSurface, n: Vec3, v: Vec3, l: Vec3, radiance: Vec3): Vec3 {
  const nl = dot(n, l);
  if (nl <= 0) return [0, 0, 0];
  const h = normalize([l[0] + v[0], l[1] + v[1], l[2] + v[2]]);
  const nv = Math.max(dot(n, v), 1e-4);
  const nh = Math.max(dot(n, h), 0);
  const vh = Math.max(dot(v, h), 0);
  const r = Math.min(1, Math.max(0.045, surface.roughness));
  const alpha = r * r;
  const a2 = alpha * alpha;
  const d = nh * nh * (a2 - 1) + 1;
  const D = a2 / (Math.PI * d * d);
  const V = 0.5 / (nl * Math.sqrt(nv * nv * (1 - a2) + a2) + nv * Math.sqrt(nl * nl * (1 - a2) + a2));
  const schlick = (1 - vh) ** 5;
  const out: Vec3 = [0, 0, 0];
  for (let c = 0; c < 3; c++) {
    const base = surface.base[c]!;
    const metal = (base + (1 - base) * schlick) * D * V;
    const fd = 0.04 + 0.96 * schlick;
    const dielectric = (1 - fd) * (base / Math.PI) + fd * D * V;
    const brdf = dielectric + (metal - dielectric) * surface.metallic;
    out[c] = brdf * Math.PI * nl * radiance[c]!;
  }
  return out;
}

/** A linear value as the 8-bit sRGB byte the canvas holds. */
export function srgbByte(linear: number): number {
  return Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, linear))));
}

/** One point light of the reference: position, linear radiance at unit distance (colour × intensity). */
export interface ReferencePointLight {
  readonly position: Vec3;
  readonly radiance: Vec3;
}

/**
 * The expected 8-bit sRGB image of `scene` seen by `camera` at `size`², lit by one point
 * light (inverse square): the BRDF at each pixel's ray-cast point and interpolated normal.
 * `covered` marks the pixels compared (a surface was hit and `skip` did not reject it).
 */
export function pointLitReference(
  scene: Scene,
  camera: PerspectiveCamera,
  size: number,
  light: ReferencePointLight,
  surface: PBRSurface,
  skip: (point: Vec3, normal: Vec3) => boolean = () => false,
): { expected: Uint8Array; covered: Uint8Array } {
  const tracer = new ReferenceRayTracer(scene);
  const image = tracer.render(camera, size, size);
  tracer.dispose();
  const expected = new Uint8Array(4 * size * size);
  const covered = new Uint8Array(size * size);
  const eye = camera.position;
  for (let p = 0; p < size * size; p++) {
    const hit = image.hits[p];
    if (!hit || skip(hit.point, hit.normal)) continue;
    const q = hit.point;
    const toLight: Vec3 = [light.position[0] - q[0], light.position[1] - q[1], light.position[2] - q[2]];
    const d2 = dot(toLight, toLight);
    const toEye: Vec3 = [eye[0] - q[0], eye[1] - q[1], eye[2] - q[2]];
    const rgb = pbrDirect(surface, hit.normal, normalize(toEye), normalize(toLight), [
      light.radiance[0] / d2,
      light.radiance[1] / d2,
      light.radiance[2] / d2,
    ]);
    for (let c = 0; c < 3; c++) expected[4 * p + c] = srgbByte(rgb[c]!);
    expected[4 * p + 3] = 255;
    covered[p] = 1;
  }
  return { expected, covered };
}

/** The largest channel difference of `actual` from `expected` over the covered pixels, its mean, and where. */
export function compareCovered(
  actual: Uint8Array,
  expected: Uint8Array,
  covered: Uint8Array,
  size: number,
): { worst: number; mean: number; pixels: number; where: string } {
  let worst = 0;
  let sum = 0;
  let pixels = 0;
  let where = '';
  for (let p = 0; p < covered.length; p++) {
    if (!covered[p]) continue;
    pixels++;
    for (let c = 0; c < 3; c++) {
      const err = Math.abs(actual[p * 4 + c]! - expected[p * 4 + c]!);
      sum += err;
      if (err > worst) {
        worst = err;
        where = `pixel ${p % size},${Math.floor(p / size)} channel ${c}: got ${actual[p * 4 + c]}, want ${expected[p * 4 + c]}`;
      }
    }
  }
  return { worst, mean: sum / Math.max(1, pixels * 3), pixels, where };
}

/** `covered` without its 1-px outline, where rasterisation and ray casting may disagree about an edge pixel. */
export function insetCovered(covered: Uint8Array, size: number): Uint8Array {
  const inset = new Uint8Array(covered.length);
  for (let j = 1; j < size - 1; j++)
    for (let i = 1; i < size - 1; i++) {
      let all = 1;
      for (let dj = -1; dj <= 1; dj++) for (let di = -1; di <= 1; di++) all &= covered[(j + dj) * size + i + di]!;
      inset[j * size + i] = all;
    }
  return inset;
}
