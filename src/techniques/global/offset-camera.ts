/**
 * A camera derived from another for one sub-frame of a global effect: the eye
 * moved within the base camera's image plane, the frustum sheared so that the plane at
 * distance `focus` projects exactly as before (off-axis projection, not toe-in), and
 * the image shifted by a fraction of a pixel. Depth of field moves the eye over the
 * lens, stereo by half the eye separation, supersampling shifts the image. Offset
 * cameras nest: one made from another adds its offsets to the other's.
 */
import { type mat4, vec3 } from 'gl-matrix';
import { Camera, type DepthMapping } from '../../scene/camera.js';
import type { Vector3 } from '../../scene/validation.js';

/** How an `OffsetCamera` differs from its base. */
export interface CameraOffset {
  /** Eye offset along the base camera's right and up axes, in world units. */
  readonly eye?: readonly [number, number];
  /** Distance of the plane that stays fixed when the eye moves; needed with `eye`. */
  readonly focus?: number;
  /** Image shift in normalised device coordinates (2 / width is one pixel). */
  readonly shift?: readonly [number, number];
}

function moved(point: Vector3, right: vec3, up: vec3, [x, y]: readonly [number, number]): Vector3 {
  return [
    point[0] + right[0]! * x + up[0]! * y,
    point[1] + right[1]! * x + up[1]! * y,
    point[2] + right[2]! * x + up[2]! * y,
  ];
}

/** The base camera seen from an offset eye with a sheared, shifted frustum. */
export class OffsetCamera extends Camera {
  readonly #eye: readonly [number, number];
  readonly #focus: number;
  readonly #shift: readonly [number, number];

  constructor(
    /** The camera the offset applies to. */
    readonly base: Camera,
    offset: CameraOffset,
  ) {
    const eye = offset.eye ?? [0, 0];
    const view = base.viewMatrix();
    // The view matrix's rows are the camera's axes in world space.
    const right = vec3.fromValues(view[0]!, view[4]!, view[8]!);
    const up = vec3.fromValues(view[1]!, view[5]!, view[9]!);
    super({
      position: moved(base.position, right, up, eye),
      target: moved(base.target, right, up, eye),
      up: base.up,
      near: base.near,
      far: base.far,
      ...(base.name ? { name: base.name } : {}),
    });
    this.#eye = eye;
    this.#focus = offset.focus ?? 1;
    this.#shift = offset.shift ?? [0, 0];
  }

  /** @inheritdoc */
  get kind(): string {
    return this.base.kind;
  }

  /** @inheritdoc */
  get orthographic(): boolean {
    return this.base.orthographic;
  }

  /**
   * The base projection, sheared and shifted. A point at view depth −focus keeps its
   * clip position when the eye moves by e: clip.x = P00·(x − e) + P02'·z with z = −focus
   * equals P00·x + P02·z for P02' = P02 − P00·e/focus (for perspective and parallel
   * projections alike). The shift adds shift·w to clip x and y.
   */
  projectionMatrix(aspect: number, depth?: DepthMapping): mat4 {
    const out = this.base.projectionMatrix(aspect, depth);
    const [ex, ey] = this.#eye;
    out[8] = out[8]! - (out[0]! * ex) / this.#focus;
    out[9] = out[9]! - (out[5]! * ey) / this.#focus;
    const [sx, sy] = this.#shift;
    if (sx !== 0 || sy !== 0) {
      for (let column = 0; column < 4; column++) {
        const w = out[column * 4 + 3]!;
        out[column * 4] = out[column * 4]! + sx * w;
        out[column * 4 + 1] = out[column * 4 + 1]! + sy * w;
      }
    }
    return out;
  }
}
