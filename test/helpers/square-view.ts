/**
 * The view many image tests draw in: the square −1…1 of the z = 0 plane seen head-on,
 * filling the image, so a window position maps to a world point by scaling alone.
 */
import { OrthographicCamera } from '../../src/scene/camera.js';

/** An orthographic camera at z = 5 looking at the origin, the square −1…1 filling the image; near 1, far `far`. */
export function squareView(far = 10): OrthographicCamera {
  return new OrthographicCamera({
    left: -1,
    right: 1,
    bottom: -1,
    top: 1,
    position: [0, 0, 5],
    target: [0, 0, 0],
    near: 1,
    far,
  });
}

/** The world point at window position (x, y) of a `size`² image drawn through {@link squareView}, at depth z. */
export function squarePoint(size: number, x: number, y: number, z = 0): number[] {
  return [(x / size) * 2 - 1, (y / size) * 2 - 1, z];
}
