/**
 * The volume a pass sees, as six world-space planes taken from its clip matrix
 * (projection × view; Gribb and Hartmann's row sums), so that a mirror's oblique near
 * plane, a light's fitted frustum and a cube face are culled by exactly what the GPU
 * clips to (each pass culls with its own camera). The planes are those of the
 * −w ≤ x, y, z ≤ w clip volume, which contains the 0 ≤ z ≤ w one of clip control, so
 * a box found outside is outside under every depth convention.
 */
import { mat4, type ReadonlyMat4 } from 'gl-matrix';
import type { Bounds } from '../../scene/mesh.js';
import type { PassView } from '../core/pass-view.js';

/** Relative slack of the plane test: a box must be clearly outside to be culled (float32 clipping rounds). */
const SLACK = 1e-6;

/** Six planes a·x + b·y + c·z + d ≥ 0 inside, unit normals; a plane with no normal (an infinite far plane) is left out. */
export class ViewFrustum {
  /** a, b, c, d per plane. */
  readonly planes: Float64Array;
  /** Planes kept (at most 6). */
  readonly count: number;

  private constructor(planes: Float64Array, count: number) {
    this.planes = planes;
    this.count = count;
  }

  /** The volume `clip` (world → clip, float64 preferred) keeps. */
  static fromClip(clip: ReadonlyMat4): ViewFrustum {
    const planes = new Float64Array(24);
    let count = 0;
    // Row r of the column-major matrix is (m[r], m[4 + r], m[8 + r], m[12 + r]); w ± x, w ± y, w ± z.
    for (const [row, sign] of [
      [0, 1],
      [0, -1],
      [1, 1],
      [1, -1],
      [2, 1],
      [2, -1],
    ] as const) {
      const a = clip[3] + sign * clip[row]!,
        b = clip[7] + sign * clip[4 + row]!;
      const c = clip[11] + sign * clip[8 + row]!,
        d = clip[15] + sign * clip[12 + row]!;
      const length = Math.hypot(a, b, c);
      // An infinite far plane gives w − z = const: no normal, and it keeps everything in front.
      if (!(length > 1e-12 * (Math.abs(d) + 1))) continue;
      planes.set([a / length, b / length, c / length, d / length], 4 * count++);
    }
    return new ViewFrustum(planes, count);
  }

  /** The volume a pass view's camera sees (its projection as uploaded, times its float64 view). */
  static ofView(view: PassView): ViewFrustum {
    return ViewFrustum.fromClip(worldToClip(view));
  }

  /** False only when the box lies wholly outside one plane. */
  intersects(bounds: Bounds): boolean {
    return (
      this.test(bounds.min[0], bounds.min[1], bounds.min[2], bounds.max[0], bounds.max[1], bounds.max[2], 0) !== OUTSIDE
    );
  }

  /**
   * Classifies a box against the planes not in `inside` (a bit per plane known to
   * contain the box's parent): OUTSIDE, or the mask of planes that contain it wholly
   * (all `count` bits set: inside). Used by the bounds hierarchy to stop testing planes
   * a parent is already inside of.
   */
  test(x0: number, y0: number, z0: number, x1: number, y1: number, z1: number, inside: number): number {
    const p = this.planes;
    let mask = inside;
    for (let i = 0; i < this.count; i++) {
      if (inside & (1 << i)) continue;
      const a = p[4 * i]!,
        b = p[4 * i + 1]!,
        c = p[4 * i + 2]!,
        d = p[4 * i + 3]!;
      // The corner farthest along the normal, and the nearest.
      const far = a * (a > 0 ? x1 : x0) + b * (b > 0 ? y1 : y0) + c * (c > 0 ? z1 : z0) + d;
      const slack =
        SLACK * (Math.abs(d) + Math.abs(a * (x1 - x0)) + Math.abs(b * (y1 - y0)) + Math.abs(c * (z1 - z0)) + 1);
      if (far < -slack) return OUTSIDE;
      const near = a * (a > 0 ? x0 : x1) + b * (b > 0 ? y0 : y1) + c * (c > 0 ? z0 : z1) + d;
      if (near >= 0) mask |= 1 << i;
    }
    return mask;
  }

  /** The mask `test` returns for a box inside every plane. */
  get allInside(): number {
    return (1 << this.count) - 1;
  }
}

/** What `ViewFrustum.test` returns for a box outside. */
export const OUTSIDE = -1;

/** World → clip of a pass view in float64: its projection as uploaded, times its view. */
export function worldToClip(view: PassView): mat4 {
  return mat4.multiply(
    new Float64Array(16) as unknown as mat4,
    Float64Array.from(view.projection) as unknown as mat4,
    view.view,
  );
}
