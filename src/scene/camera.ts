/**
 * Cameras. Not nodes: a scene is viewed by a camera, the same scene by several.
 * View space is right-handed, looking down −Z. Matrices are float64 so that the
 * renderer can subtract the eye position before anything is rounded to float32. The
 * projection's depth mapping is chosen by the renderer's depth
 * convention; by default it is OpenGL's (near → −1, far → +1).
 */
import { mat4, type ReadonlyVec3, vec3 } from 'gl-matrix';
import { InvalidValueError } from './errors.js';
import { viewMatrixAlong } from './view-matrix.js';
import { booleanValue, finiteNumber, positiveNumber, stringValue, vector3, type Vector3 } from './validation.js';

/**
 * Where a projection puts the near and far planes in normalised device depth:
 * OpenGL's default is `{ near: -1, far: 1 }`; reversed-Z with clip control is
 * `{ near: 1, far: 0 }`. `infiniteFar` drops the far plane of a perspective
 * projection (depth then tends to `far` at infinity); orthographic ones ignore it.
 */
export interface DepthMapping {
  /** Clip depth at the near plane. */
  readonly near: number;
  /** Clip depth at the far plane. */
  readonly far: number;
  /** Drop the far plane of a perspective projection. */
  readonly infiniteFar?: boolean;
}

/** OpenGL's depth mapping: near → −1, far → +1. */
export const openGLDepth: DepthMapping = Object.freeze({ near: -1, far: 1 });

/** Placement options shared by all cameras. */
export interface CameraOptions {
  /** Eye position; default [0, 0, 5]. */
  position?: Vector3;
  /** Point looked at; default the origin. */
  target?: Vector3;
  /** Up direction; default +Y. Must not be parallel to the view direction. */
  up?: Vector3;
  /** Near clip distance > 0; default 0.1. */
  near?: number;
  /** Far clip distance > near; default 1000. */
  far?: number;
  /** A name for messages. */
  name?: string;
}

/** The view distances (near to far) at which a scene keeps its picture on float32 GPUs. */
const MIN_VIEW_DISTANCE = 1e-20;
const MAX_VIEW_DISTANCE = 1e20;

/** What every camera offers the renderer. */
export abstract class Camera {
  /** A name for messages. */
  readonly name: string;
  #position: Vector3;
  #target: Vector3;
  #up: Vector3;
  #near: number;
  #far: number;
  #version = 0;

  constructor(options: CameraOptions) {
    this.name = options.name === undefined ? '' : stringValue(this, 'name', options.name);
    this.#position = vector3(this, 'position', options.position ?? [0, 0, 5]);
    this.#target = vector3(this, 'target', options.target ?? [0, 0, 0]);
    this.#up = vector3(this, 'up', options.up ?? [0, 1, 0]);
    this.#near = this.#validateNear(options.near ?? 0.1);
    this.#far = this.#validateFar(options.far ?? 1000, this.#near);
    this.#checkOrientation(this.#position, this.#target, this.#up);
  }

  /** `PerspectiveCamera` or `OrthographicCamera`. */
  abstract get kind(): string;

  /** Whether the projection is parallel (one view direction instead of an eye point). */
  abstract get orthographic(): boolean;

  /** The projection matrix (float64) for a viewport of width / height `aspect`, with the given depth mapping. */
  abstract projectionMatrix(aspect: number, depth?: DepthMapping): mat4;

  /** `Kind "name"` or `Kind` when unnamed. */
  label(): string {
    return this.name ? `${this.kind} "${this.name}"` : this.kind;
  }

  /** Increases on every change. */
  get version(): number {
    return this.#version;
  }

  /** Eye position. */
  get position(): Vector3 {
    return this.#position;
  }

  set position(value: Vector3) {
    const position = vector3(this, 'position', value);
    this.#checkOrientation(position, this.#target, this.#up);
    this.#position = position;
    this.touch();
  }

  /** Point looked at. */
  get target(): Vector3 {
    return this.#target;
  }

  /** Up direction. */
  get up(): Vector3 {
    return this.#up;
  }

  set up(value: Vector3) {
    const up = vector3(this, 'up', value);
    this.#checkOrientation(this.#position, this.#target, up);
    this.#up = up;
    this.touch();
  }

  /** Near clip distance. */
  get near(): number {
    return this.#near;
  }

  /** Far clip distance. */
  get far(): number {
    return this.#far;
  }

  /** Sets both clip distances at once (setting them one by one could pass through near ≥ far). */
  setClipRange(near: number, far: number): void {
    const n = this.#validateNear(near);
    this.#far = this.#validateFar(far, n);
    this.#near = n;
    this.touch();
  }

  /**
   * Sets position, target and up at once; a camera that follows a moving frame needs
   * this, as setting them one by one can pass through a target at the eye or an up
   * along the view. Does nothing (and keeps the version) when all three are unchanged.
   */
  setView(position: Vector3, target: Vector3, up: Vector3): void {
    const p = vector3(this, 'position', position);
    const t = vector3(this, 'target', target);
    const u = vector3(this, 'up', up);
    this.#checkOrientation(p, t, u);
    if (vec3.exactEquals(p, this.#position) && vec3.exactEquals(t, this.#target) && vec3.exactEquals(u, this.#up))
      return;
    this.#position = p;
    this.#target = t;
    this.#up = u;
    this.touch();
  }

  /** Turns the camera to look at `target`. */
  lookAt(target: Vector3): void {
    const t = vector3(this, 'target', target);
    this.#checkOrientation(this.#position, t, this.#up);
    this.#target = t;
    this.touch();
  }

  /** World → view matrix, float64 (its translation is large when the eye is far from the origin). */
  viewMatrix(): mat4 {
    const [p, t] = [this.#position, this.#target];
    return viewMatrixAlong(p, [t[0] - p[0], t[1] - p[1], t[2] - p[2]], this.#up);
  }

  /** Records a change. */
  protected touch(): void {
    this.#version++;
  }

  /** Validates an aspect ratio for `projectionMatrix`. */
  protected validateAspect(aspect: number): number {
    return positiveNumber(this, 'projectionMatrix(aspect)', aspect);
  }

  #validateNear(near: number): number {
    const n = positiveNumber(this, 'near', near);
    if (n < MIN_VIEW_DISTANCE) throw this.#outOfRange('near', n);
    return n;
  }

  #validateFar(far: number, near: number): number {
    if (typeof far !== 'number' || !Number.isFinite(far) || far <= near) {
      throw new InvalidValueError(this.label(), 'far', `expected finite number > near (${near}), got ${String(far)}`);
    }
    if (far > MAX_VIEW_DISTANCE) throw this.#outOfRange('far', far);
    return far;
  }

  /** What is drawn lies between near and far, and the GPU squares those distances in float32. */
  #outOfRange(property: 'near' | 'far', value: number): InvalidValueError {
    return new InvalidValueError(
      this.label(),
      property,
      `is ${value.toExponential(2)}; the GPU computes in float32, which keeps a scene's picture for distances from ${MIN_VIEW_DISTANCE.toExponential(0)} to ${MAX_VIEW_DISTANCE.toExponential(0)} from the camera: scale the scene and camera into that range`,
    );
  }

  #checkOrientation(position: ReadonlyVec3, target: ReadonlyVec3, up: ReadonlyVec3): void {
    const view = [target[0] - position[0], target[1] - position[1], target[2] - position[2]] as const;
    const distance = Math.hypot(...view);
    if (distance === 0) throw new InvalidValueError(this.label(), 'target', 'expected a point different from position');
    if (!Number.isFinite(distance))
      throw new InvalidValueError(this.label(), 'position', `expected a finite distance to target, got ${distance}`);
    const unitUp = Math.hypot(up[0], up[1], up[2]);
    const side = Math.hypot(
      view[1] * up[2] - view[2] * up[1],
      view[2] * up[0] - view[0] * up[2],
      view[0] * up[1] - view[1] * up[0],
    );
    if (side <= 1e-12 * distance * unitUp) {
      throw new InvalidValueError(
        this.label(),
        'up',
        'expected a direction not parallel to the view direction (target − position)',
      );
    }
  }
}

/** Options of a perspective camera. */
export interface PerspectiveCameraOptions extends CameraOptions {
  /** Vertical field of view in radians, in (0, π); default π/3 (60°). */
  fovY?: number;
}

/** A pinhole camera. */
export class PerspectiveCamera extends Camera {
  #fovY: number;

  constructor(options: PerspectiveCameraOptions = {}) {
    super(options);
    this.#fovY = this.#validateFov(options.fovY ?? Math.PI / 3);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'PerspectiveCamera';
  }

  /** @inheritdoc */
  get orthographic(): boolean {
    return false;
  }

  /** Vertical field of view in radians. */
  get fovY(): number {
    return this.#fovY;
  }

  set fovY(value: number) {
    this.#fovY = this.#validateFov(value);
    this.touch();
  }

  /** Perspective projection; clip w is the distance in front of the eye, depth follows `depth`. */
  projectionMatrix(aspect: number, depth: DepthMapping = openGLDepth): mat4 {
    const out = mat4.perspective(new Float64Array(16), this.#fovY, this.validateAspect(aspect), this.near, this.far);
    // z_clip = a·z_view + b with w_clip = −z_view, so NDC depth = −a + b/distance;
    // a and b solve NDC(near) = depth.near and NDC(far) = depth.far (far → ∞ if infinite).
    const n = this.near,
      f = this.far;
    const b = depth.infiniteFar ? (depth.near - depth.far) * n : ((depth.near - depth.far) * n * f) / (f - n);
    out[10] = b / n - depth.near;
    out[14] = b;
    return out;
  }

  #validateFov(value: unknown): number {
    if (typeof value !== 'number' || !(value > 0 && value < Math.PI)) {
      throw new InvalidValueError(this.label(), 'fovY', `expected angle in radians in (0, π), got ${String(value)}`);
    }
    return value;
  }
}

/** Options of an orthographic camera. */
export interface OrthographicCameraOptions extends CameraOptions {
  /** Left side of the view volume in view space; default −1. */
  left?: number;
  /** Right side; default 1. */
  right?: number;
  /** Bottom side; default −1. */
  bottom?: number;
  /** Top side; default 1. */
  top?: number;
  /**
   * Widen or narrow left/right about their centre so that the volume has the
   * viewport's aspect ratio (top/bottom stay). Default false: the volume is used as
   * given, and a viewport of another shape stretches the image.
   */
  adaptToAspect?: boolean;
}

/** A parallel projection. */
export class OrthographicCamera extends Camera {
  #left: number;
  #right: number;
  #bottom: number;
  #top: number;
  #adaptToAspect: boolean;

  constructor(options: OrthographicCameraOptions = {}) {
    super(options);
    [this.#left, this.#right, this.#bottom, this.#top] = this.#validateVolume(
      options.left ?? -1,
      options.right ?? 1,
      options.bottom ?? -1,
      options.top ?? 1,
    );
    this.#adaptToAspect = booleanValue(this, 'adaptToAspect', options.adaptToAspect ?? false);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'OrthographicCamera';
  }

  /** @inheritdoc */
  get orthographic(): boolean {
    return true;
  }

  /** Left side of the view volume. */
  get left(): number {
    return this.#left;
  }

  /** Right side of the view volume. */
  get right(): number {
    return this.#right;
  }

  /** Bottom of the view volume. */
  get bottom(): number {
    return this.#bottom;
  }

  /** Top of the view volume. */
  get top(): number {
    return this.#top;
  }

  /** Whether the horizontal extent follows the viewport's aspect ratio. */
  get adaptToAspect(): boolean {
    return this.#adaptToAspect;
  }

  set adaptToAspect(value: boolean) {
    this.#adaptToAspect = booleanValue(this, 'adaptToAspect', value);
    this.touch();
  }

  /** Sets the view volume. */
  setVolume(left: number, right: number, bottom: number, top: number): void {
    [this.#left, this.#right, this.#bottom, this.#top] = this.#validateVolume(left, right, bottom, top);
    this.touch();
  }

  /** Orthographic projection; see `adaptToAspect` for what `aspect` does. Depth is linear in distance. */
  projectionMatrix(aspect: number, depth: DepthMapping = openGLDepth): mat4 {
    const a = this.validateAspect(aspect);
    let left = this.#left,
      right = this.#right;
    if (this.#adaptToAspect) {
      const centre = (left + right) / 2,
        half = ((this.#top - this.#bottom) * a) / 2;
      left = centre - half;
      right = centre + half;
    }
    const out = mat4.ortho(new Float64Array(16), left, right, this.#bottom, this.#top, this.near, this.far);
    // NDC depth = −a·distance + b, through depth.near at near and depth.far at far.
    const slope = (depth.near - depth.far) / (this.far - this.near);
    out[10] = slope;
    out[14] = depth.near + slope * this.near;
    return out;
  }

  #validateVolume(left: number, right: number, bottom: number, top: number): [number, number, number, number] {
    finiteNumber(this, 'left', left);
    finiteNumber(this, 'right', right);
    finiteNumber(this, 'bottom', bottom);
    finiteNumber(this, 'top', top);
    if (!(right > left))
      throw new InvalidValueError(this.label(), 'right', `expected a number > left (${left}), got ${right}`);
    if (!(top > bottom))
      throw new InvalidValueError(this.label(), 'top', `expected a number > bottom (${bottom}), got ${top}`);
    return [left, right, bottom, top];
  }
}
