import type { GLDevice } from '../../gl/device.js';
import { DeviceLimitError } from '../../gl/errors.js';
import type { Shape } from '../../scene/shape.js';

/** Uniform vectors (vec4 slots) each light takes in the standard lighting chunk. */
const VECTORS_PER_LIGHT = { directional: 2, point: 3, spot: 5 } as const;

/** Kept for the rest of a program: material, matrices, shadow lookups, textures' transforms. */
const RESERVED_VECTORS = 64;

/**
 * Refuses, before compiling, a program whose light arrays overflow the fragment
 * shader's uniform storage: the driver would only say "too many uniforms".
 */
export function assertLightUniformsFit(
  device: GLDevice,
  shape: Shape,
  counts: { readonly directional: number; readonly point: number; readonly spot: number },
): void {
  const needed =
    counts.directional * VECTORS_PER_LIGHT.directional +
    counts.point * VECTORS_PER_LIGHT.point +
    counts.spot * VECTORS_PER_LIGHT.spot;
  const available = device.capabilities.maxFragmentUniformVectors - RESERVED_VECTORS;
  if (needed <= available) return;
  const lights = counts.directional + counts.point + counts.spot;
  throw new DeviceLimitError(
    shape.label(),
    'MAX_FRAGMENT_UNIFORM_VECTORS',
    `lit by ${lights} lights (${counts.directional} directional, ${counts.point} point, ${counts.spot} spot), ` +
      `whose uniforms take ${needed} vectors where this GPU's shaders have ${available} for lights ` +
      `(about ${Math.floor(available / VECTORS_PER_LIGHT.point)} point lights); ` +
      'light it with fewer lights, e.g. by placing lights in the groups they should light',
  );
}
