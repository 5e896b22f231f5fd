/**
 * Culling of a planar mirror's reflection pass: the reflected camera draws onto
 * the same screen as the camera, and only where the mirror is (its stencil region, or
 * the fragments that look its texture up), so the pass culls by the reflected view
 * narrowed to the mirror's rectangle on screen — a portal, not the whole reflected
 * frustum. The oblique projection changes only the depth row, so the rectangle the
 * camera sees the mirror in is where its reflection lands.
 */
import { mat4, vec4 } from 'gl-matrix';
import type { Bounds } from '../../scene/mesh.js';
import type { PassCulling } from '../core/pass-declaration.js';
import type { PassView } from '../core/pass-view.js';
import { worldToClip } from '../culling/view-frustum.js';

/** Clip w (eye distance) below which a point counts as behind the eye. */
const MIN_W = 1e-6;

/**
 * The culling of the pass that draws `reflected` for a mirror with world `bounds` seen
 * by `camera`: the reflected clip volume narrowed to the mirror's screen rectangle, or
 * the plain reflected view when the mirror reaches behind the camera (no rectangle).
 */
export function reflectionCulling(camera: PassView, reflected: PassView, bounds: Bounds): PassCulling {
  const clip = worldToClip(camera);
  const corners: vec4[] = [];
  for (let i = 0; i < 8; i++) {
    const p = vec4.fromValues(
      i & 1 ? bounds.max[0]! : bounds.min[0]!,
      i & 2 ? bounds.max[1]! : bounds.min[1]!,
      i & 4 ? bounds.max[2]! : bounds.min[2]!,
      1,
    );
    corners.push(vec4.transformMat4(p, p, clip));
  }
  // The part of the box in front of the eye is the hull of its corners there and of the
  // points where its edges cross w = MIN_W: their projections bound its rectangle.
  const front: vec4[] = corners.filter((c) => c[3] > MIN_W);
  for (let i = 0; i < 8; i++) {
    for (const bit of [1, 2, 4]) {
      if (i & bit) continue;
      const a = corners[i]!,
        b = corners[i | bit]!;
      if (a[3] > MIN_W === b[3] > MIN_W) continue;
      front.push(vec4.lerp(vec4.create(), a, b, (MIN_W - a[3]) / (b[3] - a[3])));
    }
  }
  if (front.length === 0) return { kind: 'view' };
  let x0 = Infinity,
    x1 = -Infinity,
    y0 = Infinity,
    y1 = -Infinity;
  for (const p of front) {
    const w = Math.max(p[3], MIN_W);
    x0 = Math.min(x0, p[0] / w);
    x1 = Math.max(x1, p[0] / w);
    y0 = Math.min(y0, p[1] / w);
    y1 = Math.max(y1, p[1] / w);
  }
  // A pixel of slack on every side: the rectangle is rasterised, not exact.
  const padX = 2 / camera.width,
    padY = 2 / camera.height;
  x0 = Math.max(-1, x0 - padX);
  x1 = Math.min(1, x1 + padX);
  y0 = Math.max(-1, y0 - padY);
  y1 = Math.min(1, y1 + padY);
  if (!(x1 > x0 && y1 > y0)) return { kind: 'view' };
  // Clip-space scale and offset that maps the rectangle onto −1…1 in x and y.
  const narrow = mat4.identity(new Float64Array(16) as unknown as mat4);
  narrow[0] = 2 / (x1 - x0);
  narrow[12] = -(x0 + x1) / (x1 - x0);
  narrow[5] = 2 / (y1 - y0);
  narrow[13] = -(y0 + y1) / (y1 - y0);
  return {
    kind: 'clip',
    clip: mat4.multiply(narrow, narrow, worldToClip(reflected)),
    what: "the reflected view through the mirror's area on screen",
  };
}
