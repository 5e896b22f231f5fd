/**
 * Ray-traced references for transparency (DESIGN §5): every hit along each pixel's
 * ray from the reference ray tracer, sorted by distance, cut at the first opaque
 * surface, and composited front to back — the exact answer depth peeling converges
 * to, and the front-layer-only answer of alternatives (§3.3.3).
 */
import type { Camera } from '../../src/scene/camera.js';
import { linearToSrgb, srgbToLinear } from '../../src/scene/color.js';
import type { Scene } from '../../src/scene/scene.js';
import type { Shape } from '../../src/scene/shape.js';
import { CameraRays } from '../reference/camera-rays.js';
import { ReferenceRayTracer } from '../reference/ray-tracer.js';

/** How a shape shows in the reference: unlit colour (sRGB, as given to `emissive`) and alpha; null leaves it out. */
export type SurfaceOf = (
  shape: Shape,
) => { readonly color: readonly [number, number, number]; readonly alpha: number; readonly group?: string } | null;

/** One visible transparent surface crossing, in linear colour. */
export interface Layer {
  readonly color: [number, number, number];
  readonly alpha: number;
  readonly group?: string;
}

/** What a pixel's ray meets: the opaque colour behind, and the transparent layers in front of it, nearest first. */
export interface ReferencePixel {
  readonly opaque: [number, number, number];
  readonly layers: Layer[];
}

/** Traces every pixel of `camera`'s `width`×`height` view; the background is black. */
export function traceLayers(
  scene: Scene,
  camera: Camera,
  width: number,
  height: number,
  surfaceOf: SurfaceOf,
): ReferencePixel[] {
  const tracer = new ReferenceRayTracer(scene);
  const rays = new CameraRays(camera, width, height);
  const pixels: ReferencePixel[] = [];
  try {
    for (let j = 0; j < height; j++) {
      for (let i = 0; i < width; i++) {
        const ray = rays.pixel(i, j);
        const layers: Layer[] = [];
        let opaque: [number, number, number] = [0, 0, 0];
        let last: { instance: number; distance: number } | null = null;
        for (const hit of tracer.traceAll(ray.origin, ray.direction, ray.length)) {
          const instance = tracer.triangles.instances[hit.instance]!;
          if (!hit.frontFacing && !instance.doubleSided) continue;
          // A ray through an edge meets both triangles: one crossing.
          if (last && last.instance === hit.instance && Math.abs(last.distance - hit.distance) < 1e-7) continue;
          last = hit;
          const surface = surfaceOf(instance.shape);
          if (!surface) continue;
          const color = surface.color.map(srgbToLinear) as [number, number, number];
          if (surface.alpha >= 1 && surface.group === undefined) {
            opaque = color;
            break;
          }
          layers.push({
            color,
            alpha: surface.alpha,
            ...(surface.group !== undefined ? { group: surface.group } : {}),
          });
        }
        pixels.push({ opaque, layers });
      }
    }
  } finally {
    tracer.dispose();
  }
  return pixels;
}

/** Front-to-back composite of the first `n` layers over the opaque colour, linear. */
export function composite(
  pixel: ReferencePixel,
  n = Infinity,
  layers: readonly Layer[] = pixel.layers,
): [number, number, number] {
  const c = [0, 0, 0];
  let transmittance = 1;
  layers.slice(0, n).forEach((l) => {
    for (let k = 0; k < 3; k++) c[k]! += transmittance * l.alpha * l.color[k]!;
    transmittance *= 1 - l.alpha;
  });
  return [0, 1, 2].map((k) => c[k]! + transmittance * pixel.opaque[k]!) as [number, number, number];
}

/** Colour error of an RGBA8 sRGB image against linear expected colours, in 8-bit sRGB steps. */
export interface ColorError {
  readonly mean: number;
  readonly max: number;
  readonly over8: number;
}

/** Mean and largest per-channel error, and the share of pixels off by more than 8 steps. */
export function colorError(pixels: Uint8Array, expected: readonly (readonly number[])[]): ColorError {
  let sum = 0,
    max = 0,
    over = 0;
  expected.forEach((e, p) => {
    let worst = 0;
    for (let k = 0; k < 3; k++) {
      const want = 255 * linearToSrgb(Math.min(1, Math.max(0, e[k]!)));
      const d = Math.abs(pixels[p * 4 + k]! - want);
      sum += d;
      worst = Math.max(worst, d);
    }
    max = Math.max(max, worst);
    if (worst > 8) over++;
  });
  return { mean: sum / (3 * expected.length), max, over8: over / expected.length };
}
