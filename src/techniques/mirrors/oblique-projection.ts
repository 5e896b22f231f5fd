/**
 * The oblique near plane (Lengyel 2005) for mirrored passes: the projection's
 * near plane is replaced by the mirror's plane, so geometry on the far side of the
 * mirror — which the reflection would bring between the camera and the mirror — is
 * clipped by the rasteriser, and the far plane is tilted to still enclose the view
 * frustum. Written for any depth mapping (near and far in NDC depth, reversed or not,
 * far at infinity included), since the frame's depth convention decides it.
 */
import { mat4, vec4, type ReadonlyMat4, type ReadonlyVec4 } from 'gl-matrix';
import type { DepthMapping } from '../../scene/camera.js';

/**
 * `projection` with its near plane moved onto `plane` (view space, `[a, b, c, d]`;
 * points with a·x + b·y + c·z + d > 0 are kept, and the eye must be on the other side).
 * Returns null when the eye is on the kept side or on the plane (no oblique frustum).
 */
export function obliqueNearPlane(projection: ReadonlyMat4, plane: ReadonlyVec4, mapping: DepthMapping): mat4 | null {
  if (!(plane[3] < 0)) return null;
  const inverse = mat4.invert(new Float64Array(16) as unknown as mat4, projection);
  if (!inverse) return null;
  // The plane in clip space (planes transform with the inverse transpose).
  const transposedInverse = mat4.transpose(new Float64Array(16) as unknown as mat4, inverse);
  const clipPlane = vec4.transformMat4(new Float64Array(4) as unknown as vec4, plane, transposedInverse);
  // The far corner of the frustum on the plane's kept side, back in view space (homogeneous).
  const corner = vec4.transformMat4(
    new Float64Array(4) as unknown as vec4,
    [Math.sign(clipPlane[0]) || 1, Math.sign(clipPlane[1]) || 1, mapping.far, 1] as unknown as vec4,
    inverse,
  );
  const row = (r: number): [number, number, number, number] => [
    projection[r]!,
    projection[4 + r]!,
    projection[8 + r]!,
    projection[12 + r]!,
  ];
  const w = row(3);
  const dot = (a: ArrayLike<number>, b: ArrayLike<number>) =>
    a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]! + a[3]! * b[3]!;
  const planeAtCorner = dot(plane, corner);
  if (planeAtCorner === 0) return null;
  // New depth row n·w + s·plane: zero on the plane (NDC depth = near there), NDC depth = far at the corner.
  const scale = ((mapping.far - mapping.near) * dot(w, corner)) / planeAtCorner;
  const out = Float64Array.from(projection) as unknown as mat4;
  for (let c = 0; c < 4; c++) out[4 * c + 2] = mapping.near * w[c]! + scale * plane[c]!;
  return out;
}
