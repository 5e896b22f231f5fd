/**
 * Light frusta for shadow maps, fitted to the casters: only points inside a
 * caster's projection from the light can be in its shadow, so the map covers the
 * casters' footprint and nothing else — a huge receiver plane costs no resolution —
 * and depth runs from the nearest caster to the farthest receiver. The fit depends on
 * the light, the casters and the receivers, not on the camera: a walkthrough keeps
 * the same frusta and so the same maps.
 *
 * Maps store conventional window depth (near 0, far 1) under OpenGL's −1…1 clip depth.
 */
import { mat4, vec3, type ReadonlyMat4, type ReadonlyVec3 } from 'gl-matrix';
import { cubeFaceAxes } from '../../gl/cube-depth-target.js';
import { DirectionalLight, SpotLight } from '../../scene/light.js';
import type { Bounds } from '../../scene/mesh.js';
import { viewMatrixAlong } from '../../scene/view-matrix.js';
import type { LightInstance } from '../core/inspection.js';

/** A 2D shadow map's projection (directional: orthographic; spot: perspective). */
export interface MapFrustum {
  readonly kind: '2d';
  /** World → light view, float64. */
  readonly view: mat4;
  /** Light view → clip, OpenGL depth mapping. */
  readonly projection: mat4;
  readonly perspective: boolean;
  /** World units per texel: everywhere (orthographic) or at unit distance from the light (perspective). */
  readonly texelPerUnit: number;
  /** World position of a spot light. */
  readonly position: ReadonlyVec3 | undefined;
}

/** A point light's cube of six 90° faces. */
export interface CubeFrustum {
  readonly kind: 'cube';
  readonly position: ReadonlyVec3;
  readonly near: number;
  readonly far: number;
  /** World → face view, in cube-face order +X, −X, +Y, −Y, +Z, −Z. */
  readonly faceViews: readonly mat4[];
  /** Face view → clip (90°, square, OpenGL depth mapping). */
  readonly projection: mat4;
  readonly texelPerUnit: number;
}

/** The frustum of one light's shadow map. */
export type LightFrustum = MapFrustum | CubeFrustum;

function corners(b: Bounds): vec3[] {
  const list: vec3[] = [];
  for (let i = 0; i < 8; i++) {
    list.push(vec3.fromValues(i & 1 ? b.max[0] : b.min[0], i & 2 ? b.max[1] : b.min[1], i & 4 ? b.max[2] : b.min[2]));
  }
  return list;
}

function centreOf(list: readonly Bounds[]): vec3 {
  const min = vec3.fromValues(Infinity, Infinity, Infinity),
    max = vec3.fromValues(-Infinity, -Infinity, -Infinity);
  for (const b of list) {
    vec3.min(min, min, b.min);
    vec3.max(max, max, b.max);
  }
  return vec3.lerp(new Float64Array(3) as unknown as vec3, min, max, 0.5);
}

function lookAlong(eye: ReadonlyVec3, direction: ReadonlyVec3): mat4 {
  const up: vec3 = Math.abs(direction[1]) < 0.99 ? [0, 1, 0] : [1, 0, 0];
  return viewMatrixAlong(eye, direction, up);
}

/**
 * Fits the frustum of `light`'s shadow map around `casters` and `receivers` (world
 * bounds) for a `size`² map whose filter reaches `margin` texels beyond a point.
 * Returns null when no receiver can be in the casters' shadow region at all.
 */
export function fitLightFrustum(
  light: LightInstance,
  casters: readonly Bounds[],
  receivers: readonly Bounds[],
  size: number,
  margin: number,
): LightFrustum | null {
  if (light.light instanceof DirectionalLight)
    return fitDirectional(light.worldDirection!, casters, receivers, size, margin);
  if (light.light instanceof SpotLight)
    return fitSpot(light.worldPosition!, light.worldDirection!, light.light.angle, casters, receivers, size, margin);
  return fitCube(light.worldPosition!, casters, receivers, size);
}

function fitDirectional(
  direction: ReadonlyVec3,
  casters: readonly Bounds[],
  receivers: readonly Bounds[],
  size: number,
  margin: number,
): MapFrustum | null {
  const view = lookAlong(centreOf(casters), direction);
  const p = vec3.create();
  let x0 = Infinity,
    x1 = -Infinity,
    y0 = Infinity,
    y1 = -Infinity,
    zNear = -Infinity,
    zFar = Infinity;
  for (const b of casters) {
    for (const c of corners(b)) {
      vec3.transformMat4(p, c, view);
      x0 = Math.min(x0, p[0]);
      x1 = Math.max(x1, p[0]);
      y0 = Math.min(y0, p[1]);
      y1 = Math.max(y1, p[1]);
      zNear = Math.max(zNear, p[2]);
      zFar = Math.min(zFar, p[2]);
    }
  }
  let reached = false;
  for (const b of receivers) {
    let rx0 = Infinity,
      rx1 = -Infinity,
      ry0 = Infinity,
      ry1 = -Infinity,
      rz = Infinity;
    for (const c of corners(b)) {
      vec3.transformMat4(p, c, view);
      rx0 = Math.min(rx0, p[0]);
      rx1 = Math.max(rx1, p[0]);
      ry0 = Math.min(ry0, p[1]);
      ry1 = Math.max(ry1, p[1]);
      rz = Math.min(rz, p[2]);
    }
    // Only receivers beside the casters' footprint and behind their nearest point can be shadowed.
    if (rx1 < x0 || rx0 > x1 || ry1 < y0 || ry0 > y1 || rz > zNear) continue;
    reached = true;
    zFar = Math.min(zFar, rz);
  }
  if (!reached) return null;
  // Relative to the casters, so a scene a billionth of a unit across keeps its map's resolution.
  const extent = Math.max(x1 - x0, y1 - y0, (zNear - zFar) * 1e-3) || 1e-6;
  // The filter's reach and a texel of slack on every side, so the footprint's edge is inside the map.
  const pad = (extent * (margin + 1)) / Math.max(size - 2 * (margin + 1), 1);
  const depthPad = Math.max(zNear - zFar, extent) * 1e-3;
  const projection = mat4.ortho(
    new Float64Array(16) as unknown as mat4,
    x0 - pad,
    x1 + pad,
    y0 - pad,
    y1 + pad,
    -(zNear + depthPad),
    -(zFar - depthPad),
  );
  const texelPerUnit = (Math.max(x1 - x0, y1 - y0) + 2 * pad) / size;
  return { kind: '2d', view, projection, perspective: false, texelPerUnit, position: undefined };
}

function fitSpot(
  position: ReadonlyVec3,
  direction: ReadonlyVec3,
  angle: number,
  casters: readonly Bounds[],
  receivers: readonly Bounds[],
  size: number,
  margin: number,
): MapFrustum | null {
  const view = lookAlong(position, direction);
  const p = vec3.create();
  const coneTan = Math.tan(angle);
  let spread = 0,
    near = Infinity,
    far = 0,
    straddles = false,
    extent = 0;
  for (const b of casters) {
    extent = Math.max(extent, vec3.distance(b.min, b.max));
    for (const c of corners(b)) {
      vec3.transformMat4(p, c, view);
      const depth = -p[2];
      if (depth <= 0) {
        straddles = true;
        continue;
      }
      spread = Math.max(spread, Math.abs(p[0]) / depth, Math.abs(p[1]) / depth);
      near = Math.min(near, depth);
      far = Math.max(far, depth);
    }
  }
  for (const b of receivers) for (const c of corners(b)) far = Math.max(far, -vec3.transformMat4(p, c, view)[2]);
  if (far <= 0 || near === Infinity) return null;
  // Casters reaching behind the light: the cone bounds the shadow, and near must be small.
  const halfTan = Math.min(coneTan, straddles ? coneTan : spread) * (1 + (2 * (margin + 1)) / size);
  if (straddles) near = Math.min(near, far * 1e-3, extent * 1e-2);
  near = Math.max(near * 0.99, far * 1e-5);
  far *= 1.01;
  const projection = mat4.perspective(new Float64Array(16) as unknown as mat4, 2 * Math.atan(halfTan), 1, near, far);
  return { kind: '2d', view, projection, perspective: true, texelPerUnit: (2 * halfTan) / size, position };
}

/** Distance from `point` to the box `b` (0 inside it). */
export function boxDistance(point: ReadonlyVec3, b: Bounds): number {
  let sum = 0;
  for (let k = 0; k < 3; k++) {
    const d = Math.max(b.min[k]! - point[k]!, 0, point[k]! - b.max[k]!);
    sum += d * d;
  }
  return Math.sqrt(sum);
}

function fitCube(
  position: ReadonlyVec3,
  casters: readonly Bounds[],
  receivers: readonly Bounds[],
  size: number,
): CubeFrustum | null {
  let far = 0,
    nearest = Infinity;
  for (const b of [...casters, ...receivers])
    for (const c of corners(b)) far = Math.max(far, vec3.distance(c, position));
  for (const b of casters) nearest = Math.min(nearest, boxDistance(position, b));
  if (far <= 0) return null;
  far *= 1.01;
  const near = Math.max(nearest * 0.5, far * 1e-4);
  const faceViews = cubeFaceAxes.map(([axis, up]) => viewMatrixAlong(position, axis as vec3, up as vec3));
  const projection = mat4.perspective(new Float64Array(16) as unknown as mat4, Math.PI / 2, 1, near, far);
  return { kind: 'cube', position, near, far, faceViews, projection, texelPerUnit: 2 / size };
}

/** `light view-projection × world` in float64. */
export function lightModelViewProjection(
  frustum: { readonly projection: ReadonlyMat4 },
  view: ReadonlyMat4,
  world: ReadonlyMat4,
): mat4 {
  const m = mat4.multiply(new Float64Array(16) as unknown as mat4, view, world);
  return mat4.multiply(m, frustum.projection, m);
}
