/**
 * References for what a mirror shows: the reflected camera's view of the scene without
 * the mirror, flipped left to right, compared inside the ray-traced region of a shape.
 */
import type { PerspectiveCamera } from '../../src/scene/camera.js';
import type { Scene } from '../../src/scene/scene.js';
import { ReferenceRayTracer } from '../reference/ray-tracer.js';

/** A square RGBA image of `size`² pixels, flipped left to right (a reflection's image). */
export function mirroredLeftToRight(pixels: Uint8Array, size: number): Uint8Array {
  const out = new Uint8Array(pixels.length);
  for (let y = 0; y < size; y++)
    for (let x = 0; x < size; x++)
      out.set(pixels.subarray(4 * (y * size + size - 1 - x), 4 * (y * size + size - x)), 4 * (y * size + x));
  return out;
}

/** Pixels (1 or 0) where `view` sees the shape named `name` at `size`², a 1-pixel band at its outline left out. */
export function regionOf(scene: Scene, view: PerspectiveCamera, name: string, size: number): Uint8Array {
  const tracer = new ReferenceRayTracer(scene);
  const id = tracer.triangles.instances.find((i) => i.shape.name === name)!.id;
  const image = tracer.render(view, size, size);
  tracer.dispose();
  const inside = (i: number, j: number) =>
    i >= 0 && i < size && j >= 0 && j < size && image.hits[j * size + i]?.instance === id;
  const region = new Uint8Array(size * size);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++) {
      let all = true;
      for (let dj = -1; dj <= 1 && all; dj++) for (let di = -1; di <= 1 && all; di++) all = inside(i + di, j + dj);
      region[j * size + i] = all ? 1 : 0;
    }
  return region;
}

/** Pixels of `region` where `a` and `b` differ by more than `tolerance` in some colour channel, and the worst difference. */
export function differing(
  a: Uint8Array,
  b: Uint8Array,
  region: Uint8Array,
  tolerance: number,
): { pixels: number; off: number; worst: number } {
  let pixels = 0;
  let off = 0;
  let worst = 0;
  for (let p = 0; p < region.length; p++) {
    if (!region[p]) continue;
    pixels++;
    let d = 0;
    for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a[4 * p + c]! - b[4 * p + c]!));
    worst = Math.max(worst, d);
    if (d > tolerance) off++;
  }
  return { pixels, off, worst };
}
