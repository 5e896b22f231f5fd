import type { RenderStateChange } from '../gl/render-state.js';
import { potentiallyVisibleCull } from './csg-frame.js';
import type { Primitive } from './primitive.js';

/**
 * Which faces can form an inner depth layer (transparent CSG). `all`: any face of any primitive,
 * needed where several products or other transparent geometry are peeled together.
 * A product peeled alone alternates along every ray between the faces where the ray
 * enters it (front faces of intersected, back faces of subtracted primitives: odd
 * layers) and those where it leaves (the others: even layers), so `entering` and
 * `leaving` test half the faces, a speed-up for a single partial product.
 */
export type LayerSurfaces = 'all' | 'entering' | 'leaving';

/** The faces of `p` that `surfaces` lets form the layer. */
export function layerCull(surfaces: LayerSurfaces): (p: Primitive) => RenderStateChange['cull'] {
  if (surfaces === 'all') return () => ({ enabled: false });
  if (surfaces === 'entering') return potentiallyVisibleCull;
  return (p) => ({ enabled: true, face: p.operation === 'intersection' ? 'front' : 'back' });
}
