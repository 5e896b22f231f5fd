/**
 * The six views of a cube target rendered from a point, shared by environment mirrors and
 * environment captures: a far plane that reaches the scene, and one camera per face in
 * GL's face order.
 */
import { vec3, type ReadonlyVec3 } from 'gl-matrix';
import { cubeFaceAxes, cubeFaces } from '../../gl/cube-depth-target.js';
import { PerspectiveCamera } from '../../scene/camera.js';
import type { Bounds } from '../../scene/mesh.js';

/** The distance from `point` to the farthest corner of `bounds`, and at least `atLeast`. */
export function farthestCorner(point: ReadonlyVec3, bounds: Bounds | undefined, atLeast: number): number {
  let far = atLeast;
  if (bounds)
    for (let i = 0; i < 8; i++) {
      const corner: ReadonlyVec3 = [
        i & 1 ? bounds.max[0] : bounds.min[0],
        i & 2 ? bounds.max[1] : bounds.min[1],
        i & 4 ? bounds.max[2] : bounds.min[2],
      ];
      far = Math.max(far, vec3.distance(point, corner));
    }
  return far;
}

/** The cameras of the six faces of a cube seen from `centre`, in `cubeFaces` order, named `<label> <face>`. */
export function cubeFaceCameras(label: string, centre: ReadonlyVec3, near: number, far: number): PerspectiveCamera[] {
  // A target at least as far as the centre is from the origin: a unit step would vanish in its rounding.
  const reach = Math.max(far, Math.hypot(centre[0], centre[1], centre[2]));
  return cubeFaces.map((face, f) => {
    const [axis, up] = cubeFaceAxes[f]!;
    return new PerspectiveCamera({
      name: `${label} ${face}`,
      fovY: Math.PI / 2,
      near,
      far,
      position: [centre[0], centre[1], centre[2]],
      target: [centre[0] + axis[0] * reach, centre[1] + axis[1] * reach, centre[2] + axis[2] * reach],
      up: [...up],
    });
  });
}
