/**
 * Orbit controls for the demos: drag rotates the camera about a target point, the
 * wheel moves it closer or farther. Spherical coordinates about the target keep the
 * camera upright (y up) and avoid gimbal flips by clamping the elevation.
 */

/** What the controls move: any camera with a settable position that can look at a point. */
export interface OrbitableCamera {
  position: readonly [number, number, number];
  lookAt(target: readonly [number, number, number]): void;
}

/** Starting pose and limits of {@link OrbitCamera}. */
export interface OrbitOptions {
  target?: readonly [number, number, number];
  /** Distance from the target. */
  distance?: number;
  /** Angle about the y axis in radians; 0 looks from +z towards -z. */
  azimuth?: number;
  /** Angle above the horizontal plane in radians. */
  elevation?: number;
  minDistance?: number;
  maxDistance?: number;
  /** Radians per pixel of drag. */
  rotateSpeed?: number;
}

// Just short of the poles, where the view direction would be parallel to up.
const maxElevation = Math.PI / 2 - 0.01;

/** Drag-to-orbit, wheel-to-zoom controls attached to a canvas. */
export class OrbitCamera {
  target: readonly [number, number, number];
  distance: number;
  azimuth: number;
  elevation: number;
  readonly minDistance: number;
  readonly maxDistance: number;
  readonly rotateSpeed: number;
  /** Advances whenever the pose changes, so a render loop may skip unchanged frames. */
  version = 0;
  private readonly detach: () => void;

  constructor(
    readonly camera: OrbitableCamera,
    readonly element: HTMLElement,
    options: OrbitOptions = {},
  ) {
    this.target = options.target ?? [0, 0, 0];
    this.distance = options.distance ?? 10;
    this.azimuth = options.azimuth ?? 0;
    this.elevation = options.elevation ?? 0.4;
    this.minDistance = options.minDistance ?? 0.5;
    this.maxDistance = options.maxDistance ?? 100;
    this.rotateSpeed = options.rotateSpeed ?? 0.008;
    this.detach = this.attach();
    this.apply();
  }

  /** Writes the pose to the camera. */
  apply(): void {
    const ce = Math.cos(this.elevation);
    const [tx, ty, tz] = this.target;
    this.camera.position = [
      tx + this.distance * ce * Math.sin(this.azimuth),
      ty + this.distance * Math.sin(this.elevation),
      tz + this.distance * ce * Math.cos(this.azimuth),
    ];
    this.camera.lookAt(this.target);
    this.version++;
  }

  /** Rotates by a drag of (dx, dy) pixels. */
  rotate(dx: number, dy: number): void {
    this.azimuth -= dx * this.rotateSpeed;
    this.elevation = Math.min(maxElevation, Math.max(-maxElevation, this.elevation + dy * this.rotateSpeed));
    this.apply();
  }

  /** Zooms by a factor (> 1 moves away). */
  zoom(factor: number): void {
    this.distance = Math.min(this.maxDistance, Math.max(this.minDistance, this.distance * factor));
    this.apply();
  }

  /** Removes the event listeners. */
  dispose(): void {
    this.detach();
  }

  private attach(): () => void {
    const el = this.element;
    let dragging: number | null = null;
    let lastX = 0;
    let lastY = 0;
    const down = (e: PointerEvent) => {
      if (e.button !== 0) return;
      dragging = e.pointerId;
      lastX = e.clientX;
      lastY = e.clientY;
      // Capture so the drag continues when the pointer leaves the canvas.
      el.setPointerCapture(e.pointerId);
    };
    const move = (e: PointerEvent) => {
      if (e.pointerId !== dragging) return;
      this.rotate(e.clientX - lastX, e.clientY - lastY);
      lastX = e.clientX;
      lastY = e.clientY;
    };
    const up = (e: PointerEvent) => {
      if (e.pointerId === dragging) dragging = null;
    };
    const wheel = (e: WheelEvent) => {
      e.preventDefault();
      // deltaMode 1 counts lines, not pixels (Firefox with a mouse wheel).
      const pixels = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaY;
      this.zoom(Math.exp(pixels * 0.001));
    };
    el.addEventListener('pointerdown', down);
    el.addEventListener('pointermove', move);
    el.addEventListener('pointerup', up);
    el.addEventListener('pointercancel', up);
    // Not passive: preventDefault keeps the page from scrolling while zooming.
    el.addEventListener('wheel', wheel, { passive: false });
    return () => {
      el.removeEventListener('pointerdown', down);
      el.removeEventListener('pointermove', move);
      el.removeEventListener('pointerup', up);
      el.removeEventListener('pointercancel', up);
      el.removeEventListener('wheel', wheel);
    };
  }
}
