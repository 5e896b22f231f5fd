/**
 * Reference one-bounce mirror images (DESIGN §5, §3.4.1): for every pixel that sees a
 * mirror, which instance the mirror shows there. Planar mirrors reflect about the
 * plane of the triangle hit; environment mirrors reflect the view ray about the
 * interpolated normal, as an environment-map lookup does, but trace the reflected
 * ray exactly (no parallax error of a cube map).
 */
import type { Vec3 } from './camera-rays.js';
import type { ReferenceImage, ReferenceRayTracer } from './ray-tracer.js';

/** Marks pixels whose visible instance is not a mirror. */
export const NOT_A_MIRROR = -2;

/** Which instances are mirrors and what each shows (PlanarMirror / EnvironmentMirror + Mirrored, §5.5). */
export interface MirrorRoles {
  isMirror(instance: number): 'planar' | 'environment' | false;
  visibleInMirror(instance: number, mirror: number): boolean;
}

/**
 * Per pixel: the instance seen in the mirror, −1 where the reflection shows the
 * background, {@link NOT_A_MIRROR} where no mirror is visible. A mirror never shows
 * itself (one bounce).
 */
export function mirrorImage(tracer: ReferenceRayTracer, image: ReferenceImage, roles: MirrorRoles): Int32Array {
  const ids = new Int32Array(image.width * image.height).fill(NOT_A_MIRROR);
  image.hits.forEach((hit, p) => {
    if (!hit) return;
    const kind = roles.isMirror(hit.instance);
    if (!kind) return;
    const i = p % image.width, j = Math.floor(p / image.width);
    const d = image.rays.pixel(i, j).direction;
    const n = kind === 'planar' ? hit.faceNormal : hit.normal;
    const k = 2 * (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    const reflected: Vec3 = [d[0] - k * n[0], d[1] - k * n[1], d[2] - k * n[2]];
    const mirror = hit.instance;
    const seen = tracer.traceFirst(hit.point, reflected, {
      near: tracer.epsilon * 1e3,
      accept: (instance) => instance !== mirror && roles.visibleInMirror(instance, mirror),
    });
    ids[p] = seen ? seen.instance : -1;
  });
  return ids;
}
