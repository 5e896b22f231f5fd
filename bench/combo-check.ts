/**
 * The combo benchmark's image checks, shared by the bench and its smoke test
 * (test/combo-bench.test.ts): where the wall mirror lies on screen, and how many
 * pixels carry the outline's signal colour. Images are RGBA8 in GL row order.
 */
import { mat4, vec4 } from 'gl-matrix';
import { comboCameraPosition, type ComboBenchScene } from './combo-scenes.js';

/** Pixel indices (row-major from the bottom row, as readPixels gives them) inside the mirror's quad in frame `n`, at least `inset` pixels from its edges. */
export function mirrorPixels(spec: ComboBenchScene, width: number, height: number, n = 0, inset = 3): number[] {
  const { target, fovY, near, far } = spec.base.camera;
  const view = mat4.lookAt(new Float64Array(16), comboCameraPosition(spec, n), target, [0, 1, 0]);
  const projection = mat4.perspective(new Float64Array(16), fovY, width / height, near, far);
  const toClip = mat4.multiply(
    new Float64Array(16),
    projection,
    mat4.multiply(new Float64Array(16), view, spec.mirror.matrix as unknown as mat4),
  );
  const { min, max } = spec.mirror.mesh.bounds;
  // The plane lies in its local xy; corners counter-clockwise as seen from +z, where the camera is.
  const corners = [
    [min[0], min[1]],
    [max[0], min[1]],
    [max[0], max[1]],
    [min[0], max[1]],
  ].map(([x, y]) => {
    const c = vec4.transformMat4(new Float64Array(4), [x!, y!, 0, 1], toClip);
    return [((c[0]! / c[3]!) * 0.5 + 0.5) * width, ((c[1]! / c[3]!) * 0.5 + 0.5) * height] as const;
  });
  const inside: number[] = [];
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const px = x + 0.5,
        py = y + 0.5;
      const ok = corners.every(([ax, ay], i) => {
        const [bx, by] = corners[(i + 1) % 4]!;
        const ex = bx - ax,
          ey = by - ay;
        // Signed distance to the edge, positive inside a counter-clockwise quad.
        return (ex * (py - ay) - ey * (px - ax)) / Math.hypot(ex, ey) >= inset;
      });
      if (ok) inside.push(y * width + x);
    }
  }
  return inside;
}

/** Whether pixel `p` of `data` is the outline's signal colour (sRGB 255, 140, 0 give or take rounding and blending at its rim). */
export function isOutlineColour(data: Uint8Array, p: number): boolean {
  return data[p * 4]! >= 245 && data[p * 4 + 1]! >= 115 && data[p * 4 + 1]! <= 165 && data[p * 4 + 2]! <= 30;
}

/** Pixels of the outline's signal colour in `data`. */
export function outlinePixelCount(data: Uint8Array): number {
  let n = 0;
  for (let p = 0; p < data.length / 4; p++) if (isOutlineColour(data, p)) n++;
  return n;
}

/** Share of `pixels` whose colour differs from `other`'s (or from `background`, sRGB 0..1, when `other` is absent) by more than `threshold` in some channel. */
export function differingShare(
  data: Uint8Array,
  pixels: readonly number[],
  other: Uint8Array | readonly number[],
  threshold = 10,
): number {
  const reference = (p: number, c: number) =>
    other instanceof Uint8Array ? other[p * 4 + c]! : Math.round(other[c]! * 255);
  let n = 0;
  for (const p of pixels) if ([0, 1, 2].some((c) => Math.abs(data[p * 4 + c]! - reference(p, c)) > threshold)) n++;
  return n / Math.max(1, pixels.length);
}
