/**
 * Camera rays for the reference ray tracer: the ray through a pixel centre is the
 * segment from the near to the far plane, found by unprojecting NDC points through
 * the inverse of the very view-projection the renderer uses, in float64.
 */
import { mat4 } from 'gl-matrix';
import type { Camera } from '../../src/scene/camera.js';

/** A world-space 3-vector. */
export type Vec3 = [number, number, number];

/** A segment origin + t · direction, 0 ≤ t ≤ length, direction of unit length. */
export interface RaySegment {
  readonly origin: Vec3;
  readonly direction: Vec3;
  readonly length: number;
}

/** The rays and depth conventions of one camera at one viewport size. */
export class CameraRays {
  readonly width: number;
  readonly height: number;
  readonly #view: Float64Array;
  readonly #viewProjection: Float64Array;
  readonly #inverse: Float64Array;

  constructor(camera: Camera, width: number, height: number) {
    this.width = width;
    this.height = height;
    this.#view = Float64Array.from(camera.viewMatrix());
    const projection = Float64Array.from(camera.projectionMatrix(width / height));
    this.#viewProjection = mat4.multiply(new Float64Array(16), projection, this.#view) as Float64Array;
    const inverse = mat4.invert(new Float64Array(16), this.#viewProjection);
    if (!inverse) throw new Error(`${camera.label()}: its view-projection matrix is singular`);
    this.#inverse = inverse as Float64Array;
  }

  /** The ray through the centre of pixel (i, j), j = 0 the bottom row (readPixels order). */
  pixel(i: number, j: number): RaySegment {
    return this.ndc(((i + 0.5) / this.width) * 2 - 1, ((j + 0.5) / this.height) * 2 - 1);
  }

  /** The ray through normalised device coordinates (x, y), from z = −1 to z = +1. */
  ndc(x: number, y: number): RaySegment {
    const near = this.#unproject(x, y, -1), far = this.#unproject(x, y, 1);
    const d: Vec3 = [far[0] - near[0], far[1] - near[1], far[2] - near[2]];
    const length = Math.hypot(...d);
    return { origin: near, direction: [d[0] / length, d[1] / length, d[2] / length], length };
  }

  /** Distance of a world point in front of the eye along the view axis (−z in view space). */
  viewDepth(p: Vec3): number {
    const v = this.#view;
    return -(v[2]! * p[0] + v[6]! * p[1] + v[10]! * p[2] + v[14]!);
  }

  /** Window depth z_ndc · 0.5 + 0.5 of a world point for the standard GL projection, 0 at near, 1 at far. */
  windowDepth(p: Vec3): number {
    const m = this.#viewProjection;
    const z = m[2]! * p[0] + m[6]! * p[1] + m[10]! * p[2] + m[14]!;
    const w = m[3]! * p[0] + m[7]! * p[1] + m[11]! * p[2] + m[15]!;
    return (z / w) * 0.5 + 0.5;
  }

  #unproject(x: number, y: number, z: number): Vec3 {
    const m = this.#inverse;
    const w = m[3]! * x + m[7]! * y + m[11]! * z + m[15]!;
    return [
      (m[0]! * x + m[4]! * y + m[8]! * z + m[12]!) / w,
      (m[1]! * x + m[5]! * y + m[9]! * z + m[13]!) / w,
      (m[2]! * x + m[6]! * y + m[10]! * z + m[14]!) / w,
    ];
  }
}
