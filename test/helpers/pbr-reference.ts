/**
 * A CPU evaluation of glTF 2.0's metallic-roughness BRDF, written from the
 * specification (appendix B) in float64, independent of the GLSL: GGX distribution,
 * Smith height-correlated visibility, Schlick Fresnel, Lambert diffuse, and the
 * normative mix of the dielectric and metal lobes. The library's light units: a light
 * of intensity I gives irradiance π·I, so outgoing radiance is π·BRDF·cosθ·I.
 */
import { linearToSrgb } from '../../src/scene/color.js';
import type { Vec3 } from '../reference/camera-rays.js';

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
