/**
 * Orbit controls: the camera circles a target point, stays upright about its `up`
 * axis, and moves smoothly (damped) to where the pointer asks. Mouse: left drag
 * orbits, right or middle drag (or left drag with Shift, Ctrl or ⌘) pans, the wheel
 * zooms. Touch: one finger orbits, two fingers pinch to zoom and drag to pan.
 */
import { vec3 } from 'gl-matrix';
import { type Camera, OrthographicCamera, PerspectiveCamera } from '../scene/camera.js';
import type { Vector3 } from '../scene/validation.js';

/** Options of {@link OrbitControls}; every one is also a property that can be changed later. */
export interface OrbitControlsOptions {
  /** The point orbited; default the camera's target. */
  target?: Vector3;
  /** Distance from the target; default the camera's. */
  distance?: number;
  /** Angle about the up axis in radians, 0 looking from +Z (for up +Y); default the camera's. */
  azimuth?: number;
  /** Angle above the plane normal to up in radians; default the camera's. */
  elevation?: number;
  /** Closest distance to the target; default 1e-3. */
  minDistance?: number;
  /** Farthest distance to the target; default Infinity. */
  maxDistance?: number;
  /** Lowest elevation in radians; default just short of the pole, −(π/2 − 0.01). */
  minElevation?: number;
  /** Highest elevation in radians; default just short of the pole, π/2 − 0.01. */
  maxElevation?: number;
  /** Glide to rest instead of stopping with the pointer; default true. Needs `update()` every frame. */
  enableDamping?: boolean;
  /** Share of the remaining motion made per 1/60 s when damping, in (0, 1]; default 0.15. */
  dampingFactor?: number;
  /** Scale of orbiting: 1 turns a full circle for a drag across the element's height; default 1. */
  rotateSpeed?: number;
  /** Scale of zooming per wheel step or pinch; default 1. */
  zoomSpeed?: number;
  /** Scale of panning: 1 keeps the target plane under the pointer; default 1. */
  panSpeed?: number;
  /** Whether dragging orbits; default true. */
  enableRotate?: boolean;
  /** Whether the wheel and pinching zoom; default true. */
  enableZoom?: boolean;
  /** Whether right drags and two-finger drags pan; default true. */
  enablePan?: boolean;
}

const NEAR_POLE = Math.PI / 2 - 0.01;

/** A float64 vector: gl-matrix's own are float32, too coarse to land exactly where input asks. */
function v3(x = 0, y = 0, z = 0): vec3 {
  return new Float64Array([x, y, z]) as unknown as vec3;
}
/** Wheel pixels per e-fold of distance: a 100-pixel notch zooms by about 10 %. */
const WHEEL_PIXELS_PER_E = 1000;
/** Motion below this is done: the damped glide ends there. */
const REST = 1e-7;

type Gesture = 'rotate' | 'pan' | 'touch';

/**
 * Drag-to-orbit, wheel-and-pinch-to-zoom, right-drag-to-pan controls for a camera,
 * in the manner of three.js's OrbitControls. With damping (the default) call
 * `update()` once per frame, e.g. from `startRenderLoop`; it returns whether the
 * camera moved. An orthographic camera zooms by scaling its volume, not by moving.
 *
 * @example
 * ```ts
 * const controls = new OrbitControls(camera, canvas, { target: [0, 0.5, 0] });
 * startRenderLoop(canvas, device, () => {
 *   controls.update();
 *   renderer.render(scene, camera);
 * });
 * ```
 */
export class OrbitControls {
  /** Whether the controls respond to input at all. */
  enabled = true;
  /** Closest distance to the target. */
  minDistance: number;
  /** Farthest distance to the target. */
  maxDistance: number;
  /** Lowest elevation in radians. */
  minElevation: number;
  /** Highest elevation in radians. */
  maxElevation: number;
  /** Whether the camera glides to rest (then `update()` must run every frame). */
  enableDamping: boolean;
  /** Share of the remaining motion made per 1/60 s when damping. */
  dampingFactor: number;
  /** Scale of orbiting. */
  rotateSpeed: number;
  /** Scale of zooming. */
  zoomSpeed: number;
  /** Scale of panning. */
  panSpeed: number;
  /** Whether dragging orbits. */
  enableRotate: boolean;
  /** Whether the wheel and pinching zoom. */
  enableZoom: boolean;
  /** Whether right drags and two-finger drags pan. */
  enablePan: boolean;

  #target: vec3;
  #distance: number;
  #azimuth: number;
  #elevation: number;
  // Motion asked for by input and not yet made: the damped glide works these off.
  #pendingAzimuth = 0;
  #pendingElevation = 0;
  #pendingLogZoom = 0;
  #pendingPan = v3();
  #lastUpdate: number | undefined;
  readonly #detach: () => void;

  constructor(
    /** The camera moved. */
    readonly camera: Camera,
    /** The element listened to, usually the canvas. */
    readonly element: HTMLElement,
    options: OrbitControlsOptions = {},
  ) {
    this.minDistance = options.minDistance ?? 1e-3;
    this.maxDistance = options.maxDistance ?? Number.POSITIVE_INFINITY;
    this.minElevation = options.minElevation ?? -NEAR_POLE;
    this.maxElevation = options.maxElevation ?? NEAR_POLE;
    this.enableDamping = options.enableDamping ?? true;
    this.dampingFactor = options.dampingFactor ?? 0.15;
    this.rotateSpeed = options.rotateSpeed ?? 1;
    this.zoomSpeed = options.zoomSpeed ?? 1;
    this.panSpeed = options.panSpeed ?? 1;
    this.enableRotate = options.enableRotate ?? true;
    this.enableZoom = options.enableZoom ?? true;
    this.enablePan = options.enablePan ?? true;
    const start = options.target ?? camera.target;
    this.#target = v3(start[0], start[1], start[2]);
    const offset = vec3.subtract(v3(), camera.position as vec3, this.#target);
    const [x, y, z] = this.#basis();
    const along = (axis: vec3) => vec3.dot(offset, axis);
    this.#distance = options.distance ?? Math.max(vec3.length(offset), this.minDistance);
    this.#azimuth = options.azimuth ?? Math.atan2(along(x), along(z));
    this.#elevation = options.elevation ?? Math.asin(Math.max(-1, Math.min(1, along(y) / (vec3.length(offset) || 1))));
    this.#detach = this.#listen();
    this.#apply();
  }

  /** The point orbited. Setting it moves the camera at once. */
  get target(): Vector3 {
    return [this.#target[0]!, this.#target[1]!, this.#target[2]!];
  }

  set target(value: Vector3) {
    vec3.set(this.#target, value[0], value[1], value[2]);
    vec3.zero(this.#pendingPan);
    this.#apply();
  }

  /** Distance from the target. Setting it moves the camera at once. */
  get distance(): number {
    return this.#distance;
  }

  set distance(value: number) {
    this.#distance = value;
    this.#pendingLogZoom = 0;
    this.#apply();
  }

  /** Angle about the up axis in radians. Setting it moves the camera at once. */
  get azimuth(): number {
    return this.#azimuth;
  }

  set azimuth(value: number) {
    this.#azimuth = value;
    this.#pendingAzimuth = 0;
    this.#apply();
  }

  /** Angle above the plane normal to up in radians. Setting it moves the camera at once. */
  get elevation(): number {
    return this.#elevation;
  }

  set elevation(value: number) {
    this.#elevation = value;
    this.#pendingElevation = 0;
    this.#apply();
  }

  /** Orbits by angles in radians, as a drag does: positive `azimuth` turns the camera counter-clockwise about up (right-handed), positive `elevation` raises it. */
  rotate(azimuth: number, elevation: number): void {
    this.#pendingAzimuth += azimuth;
    this.#pendingElevation += elevation;
    this.#settle();
  }

  /** Zooms by `factor`: below 1 closer (or a smaller orthographic volume), above 1 farther. */
  zoom(factor: number): void {
    if (factor > 0 && Number.isFinite(factor)) this.#pendingLogZoom += Math.log(factor);
    this.#settle();
  }

  /** Pans by a drag of (dx, dy) CSS pixels: the target plane follows the pointer. */
  pan(dx: number, dy: number): void {
    this.#pan(dx, dy, this.#distance);
  }

  /** Pans as if the camera were `distance` from the target (which sets the world size of a pixel). */
  #pan(dx: number, dy: number, distance: number): void {
    const height = this.element.clientHeight || 1;
    const camera = this.camera;
    // World units per CSS pixel in the plane through the target, facing the camera.
    const perPixel =
      camera instanceof OrthographicCamera
        ? (camera.top - camera.bottom) / height
        : camera instanceof PerspectiveCamera
          ? (2 * distance * Math.tan(camera.fovY / 2)) / height
          : distance / height;
    const forward = vec3.subtract(v3(), this.#target, camera.position as vec3);
    const right = vec3.normalize(v3(), vec3.cross(v3(), forward, camera.up as vec3));
    const up = vec3.normalize(v3(), vec3.cross(v3(), right, forward));
    const s = perPixel * this.panSpeed;
    vec3.scaleAndAdd(this.#pendingPan, this.#pendingPan, right, -dx * s);
    vec3.scaleAndAdd(this.#pendingPan, this.#pendingPan, up, dy * s);
    this.#settle();
  }

  /**
   * Makes (a share of, when damping) the motion asked for so far and writes the pose
   * to the camera. Returns whether the camera moved.
   */
  update(): boolean {
    const now = performance.now();
    const elapsed = this.#lastUpdate === undefined ? 1000 / 60 : Math.min(now - this.#lastUpdate, 250);
    this.#lastUpdate = now;
    const pending =
      Math.abs(this.#pendingAzimuth) +
      Math.abs(this.#pendingElevation) +
      Math.abs(this.#pendingLogZoom) +
      vec3.length(this.#pendingPan);
    if (pending === 0) return false;
    // Frame-rate independent: the same share of the motion per 1/60 s however often update() runs.
    const share =
      !this.enableDamping || pending < REST
        ? 1
        : 1 - (1 - Math.min(1, Math.max(1e-3, this.dampingFactor))) ** (elapsed / (1000 / 60));
    const take = (value: number) => (Math.abs(value) * (1 - share) < REST ? value : value * share);
    const azimuth = take(this.#pendingAzimuth);
    const elevation = take(this.#pendingElevation);
    const logZoom = take(this.#pendingLogZoom);
    const panShare = vec3.length(this.#pendingPan) * (1 - share) < REST ? 1 : share;
    this.#pendingAzimuth -= azimuth;
    this.#pendingElevation -= elevation;
    this.#pendingLogZoom -= logZoom;
    this.#azimuth += azimuth;
    this.#elevation += elevation;
    vec3.scaleAndAdd(this.#target, this.#target, this.#pendingPan, panShare);
    vec3.scale(this.#pendingPan, this.#pendingPan, 1 - panShare);
    const camera = this.camera;
    if (camera instanceof OrthographicCamera) {
      const f = Math.exp(logZoom);
      camera.setVolume(camera.left * f, camera.right * f, camera.bottom * f, camera.top * f);
    } else {
      this.#distance *= Math.exp(logZoom);
    }
    this.#apply();
    return true;
  }

  /** Removes the event listeners and gives the element back its touch behaviour. */
  dispose(): void {
    this.#detach();
  }

  /** Without damping the motion is made at once; with it, `update()` glides there. */
  #settle(): void {
    if (!this.enableDamping) this.update();
  }

  /** Writes the pose to the camera, within the limits. */
  #apply(): void {
    this.#distance = Math.min(this.maxDistance, Math.max(this.minDistance, this.#distance));
    this.#elevation = Math.min(this.maxElevation, Math.max(this.minElevation, this.#elevation));
    const [x, y, z] = this.#basis();
    const ce = Math.cos(this.#elevation);
    const offset = v3();
    vec3.scaleAndAdd(offset, offset, x, ce * Math.sin(this.#azimuth));
    vec3.scaleAndAdd(offset, offset, y, Math.sin(this.#elevation));
    vec3.scaleAndAdd(offset, offset, z, ce * Math.cos(this.#azimuth));
    const position = vec3.scaleAndAdd(v3(), this.#target, offset, this.#distance);
    this.camera.position = [position[0]!, position[1]!, position[2]!];
    this.camera.lookAt(this.target);
  }

  /** Axes of the orbit: y is the camera's up, z the world +Z (or +X) made normal to it, x = y × z. */
  #basis(): [vec3, vec3, vec3] {
    const y = vec3.normalize(v3(), this.camera.up as vec3);
    let z = v3(0, 0, 1);
    if (Math.abs(vec3.dot(z, y)) > 0.99) z = v3(1, 0, 0);
    vec3.normalize(z, vec3.scaleAndAdd(z, z, y, -vec3.dot(z, y)));
    return [vec3.cross(v3(), y, z), y, z];
  }

  #listen(): () => void {
    const el = this.element;
    const pointers = new Map<number, { x: number; y: number }>();
    let gesture: Gesture | undefined;
    let pinch = 0;
    // The scale of a two-finger pan is fixed when the second finger lands: each finger's
    // moves arrive one by one, and the midpoint's back-and-forth must cancel exactly.
    let pinchDistance = 0;
    const spread = () => {
      const [a, b] = [...pointers.values()];
      return a && b ? Math.hypot(a.x - b.x, a.y - b.y) : 0;
    };
    const centre = () => {
      const all = [...pointers.values()];
      return {
        x: all.reduce((s, p) => s + p.x, 0) / all.length,
        y: all.reduce((s, p) => s + p.y, 0) / all.length,
      };
    };
    const orbit = (dx: number, dy: number) => {
      if (!this.enableRotate) return;
      const turn = (2 * Math.PI * this.rotateSpeed) / (el.clientHeight || 1);
      this.rotate(-dx * turn, dy * turn);
    };

    const down = (e: PointerEvent) => {
      if (!this.enabled) return;
      if (e.pointerType === 'mouse') {
        if (pointers.size > 0) return;
        const panning = e.button === 1 || e.button === 2 || (e.button === 0 && (e.shiftKey || e.ctrlKey || e.metaKey));
        if (e.button !== 0 && !panning) return;
        gesture = panning ? 'pan' : 'rotate';
      } else {
        gesture = 'touch';
      }
      pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (pointers.size === 2) {
        pinch = spread();
        pinchDistance = this.#distance;
      }
      // Captured, so a drag goes on when the pointer leaves the element.
      try {
        el.setPointerCapture(e.pointerId);
      } catch {
        // A synthetic pointer cannot be captured; its moves still reach the element.
      }
    };
    const move = (e: PointerEvent) => {
      const last = pointers.get(e.pointerId);
      if (!last || !this.enabled) return;
      const before = centre();
      const dx = e.clientX - last.x;
      const dy = e.clientY - last.y;
      pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (gesture === 'rotate') orbit(dx, dy);
      else if (gesture === 'pan') {
        if (this.enablePan) this.pan(dx, dy);
      } else if (pointers.size === 1) orbit(dx, dy);
      else {
        // Two fingers: the spread zooms, the midpoint pans.
        const now = spread();
        if (this.enableZoom && pinch > 0 && now > 0) this.zoom(pinch / now);
        pinch = now;
        const after = centre();
        if (this.enablePan) this.#pan(after.x - before.x, after.y - before.y, pinchDistance);
      }
    };
    const up = (e: PointerEvent) => {
      if (!pointers.delete(e.pointerId)) return;
      if (pointers.size === 0) gesture = undefined;
      pinch = spread();
    };
    const wheel = (e: WheelEvent) => {
      if (!this.enabled || !this.enableZoom) return;
      e.preventDefault();
      // deltaMode 1 counts lines, 2 pages (Firefox with a mouse wheel), not pixels.
      const pixels = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaMode === 2 ? e.deltaY * 400 : e.deltaY;
      this.zoom(Math.exp((pixels * this.zoomSpeed) / WHEEL_PIXELS_PER_E));
    };
    const menu = (e: Event) => {
      if (this.enabled && this.enablePan) e.preventDefault();
    };

    // The browser would scroll or zoom the page on touch drags and pinches.
    const touchAction = el.style.touchAction;
    el.style.touchAction = 'none';
    el.addEventListener('pointerdown', down);
    el.addEventListener('pointermove', move);
    el.addEventListener('pointerup', up);
    el.addEventListener('pointercancel', up);
    el.addEventListener('contextmenu', menu);
    // Not passive: preventDefault keeps the page from scrolling while zooming.
    el.addEventListener('wheel', wheel, { passive: false });
    return () => {
      el.style.touchAction = touchAction;
      el.removeEventListener('pointerdown', down);
      el.removeEventListener('pointermove', move);
      el.removeEventListener('pointerup', up);
      el.removeEventListener('pointercancel', up);
      el.removeEventListener('contextmenu', menu);
      el.removeEventListener('wheel', wheel);
    };
  }
}
