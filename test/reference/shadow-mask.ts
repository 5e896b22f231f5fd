/**
 * Reference hard shadows (DESIGN §5): a visible point of a receiver is in shadow of
 * a light when the segment from it to the light meets a caster. Which instances cast
 * and receive is the caller's (ShadowCasting / Shadowed, §5.5), given as predicates.
 */
import type { Vec3 } from './camera-rays.js';
import type { ReferenceImage, ReferenceRayTracer } from './ray-tracer.js';

/** A light as the shadow test sees it: a point, or a direction the light travels in. */
export type ReferenceLight = { readonly position: Vec3 } | { readonly direction: Vec3 };

/** Cause and effect of shadows, separated (§5.5). */
export interface ShadowRoles {
  casts(instance: number): boolean;
  receives(instance: number): boolean;
}

/**
 * 1 where the visible surface receives and is shadowed from `light`, else 0 (also
 * for background). Geometric only: a receiver's side facing away from the light is
 * shadowed by a caster behind it, including itself when it casts.
 */
export function shadowMask(tracer: ReferenceRayTracer, image: ReferenceImage, light: ReferenceLight, roles: ShadowRoles): Uint8Array {
  const mask = new Uint8Array(image.width * image.height);
  // Starting the shadow ray off the surface, on the side it is seen from, keeps the
  // receiver's own triangle from shadowing its visible point.
  const offset = tracer.epsilon * 1e3;
  image.hits.forEach((hit, p) => {
    if (!hit || !roles.receives(hit.instance)) return;
    const n = hit.faceNormal;
    const origin: Vec3 = [hit.point[0] + n[0] * offset, hit.point[1] + n[1] * offset, hit.point[2] + n[2] * offset];
    let direction: Vec3, far: number;
    if ('position' in light) {
      const d: Vec3 = [light.position[0] - origin[0], light.position[1] - origin[1], light.position[2] - origin[2]];
      far = Math.hypot(...d);
      direction = [d[0] / far, d[1] / far, d[2] / far];
    } else {
      const length = Math.hypot(...light.direction);
      direction = [-light.direction[0] / length, -light.direction[1] / length, -light.direction[2] / length];
      far = Infinity;
    }
    if (tracer.traceFirst(origin, direction, { far, sides: 'both', accept: (i) => roles.casts(i) })) mask[p] = 1;
  });
  return mask;
}
