/**
 * The geometry of planar reflection: a mirror instance's world plane, the
 * reflection about it, and the camera's view reflected in it with an oblique near
 * plane on the mirror — shared by the stencil and the texture mirror techniques.
 */
import { mat4, type vec3, vec4 } from 'gl-matrix';
import type { Facet } from '../../scene/facet.js';
import { float32Vector } from '../core/float32-range.js';
import { obliqueNearPlane } from './oblique-projection.js';
import type { PassView } from '../core/pass-view.js';
import { isPlacedAt, type ShapePlacement } from '../core/draw-item.js';

/** A mirror instance: the shape and its world matrix. */
export type MirrorPlacement = ShapePlacement;

export { isPlacedAt };

/** The world-space plane of a mirror instance, its normal on the front side. */
export function mirrorPlane(mirror: MirrorPlacement): vec4 {
  const [a, b, c, d] = (mirror.shape.geometry as Facet).plane;
  const inverse = mat4.invert(new Float64Array(16) as unknown as mat4, mirror.worldMatrix)!;
  const transposed = mat4.transpose(inverse, inverse);
  const plane = vec4.transformMat4(new Float64Array(4) as unknown as vec4, [a, b, c, d] as unknown as vec4, transposed);
  const length = Math.hypot(plane[0], plane[1], plane[2]);
  return vec4.scale(plane, plane, 1 / length);
}

/** The reflection about a plane with unit normal (float64). */
export function reflectionMatrix(plane: vec4): mat4 {
  const [nx, ny, nz, d] = plane;
  const n = [nx, ny, nz];
  const m = new Float64Array(16) as unknown as mat4;
  for (let col = 0; col < 3; col++)
    for (let row = 0; row < 3; row++) m[4 * col + row] = (row === col ? 1 : 0) - 2 * n[row]! * n[col]!;
  for (let row = 0; row < 3; row++) m[12 + row] = -2 * d * n[row]!;
  m[15] = 1;
  return m;
}

/** Whether the eye (world position) is on the mirror's front side. */
export function facesEye(plane: vec4, eye: vec3): boolean {
  return plane[0] * eye[0] + plane[1] * eye[1] + plane[2] * eye[2] + plane[3] > 0;
}

/** `view` reflected in `plane`, its near plane on the mirror; null when no oblique frustum exists. */
export function reflectedView(view: PassView, plane: vec4): PassView | null {
  const reflected = mat4.multiply(new Float64Array(16) as unknown as mat4, view.view, reflectionMatrix(plane));
  // The kept side is behind the mirror as the camera sees it: the plane turned away from the eye, in view space.
  const inverseView = mat4.invert(new Float64Array(16) as unknown as mat4, view.view)!;
  const viewPlane = vec4.transformMat4(
    new Float64Array(4) as unknown as vec4,
    vec4.negate(vec4.create(), plane),
    mat4.transpose(inverseView, inverseView),
  );
  const { convention } = view;
  const projection = convention.projection(view.camera, view.width / view.height, view.infiniteFar);
  const mapping = { ...convention.mapping, ...(view.infiniteFar ? { infiniteFar: true } : {}) };
  const oblique = obliqueNearPlane(projection, viewPlane, mapping);
  if (!oblique) return null;
  return { ...view, view: reflected, projection: float32Vector(view.camera, 'projectionMatrix', oblique) };
}
