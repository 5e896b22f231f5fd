/**
 * Picking line segments and points, which have no triangle to hit: a screen query
 * hits them where they are drawn, within a tolerance in pixels; a world ray hits
 * them within a world distance. A brute-force loop over the elements, as three.js's
 * raycaster does for lines and points: a BVH of triangles does not hold them.
 */
import type { Mesh } from '../../scene/mesh.js';
import type { Vector3 as Vec3 } from '../../scene/validation.js';

/** How a screen query sees the scene: clip = viewProjection · world · p, pixels y down. */
export interface ScreenFrame {
  readonly viewProjection: Float64Array;
  readonly width: number;
  readonly height: number;
  /** The query point in pixels, y down. */
  readonly x: number;
  readonly y: number;
  /** Drawing-buffer pixels per query pixel (a point's size is in drawing-buffer pixels). */
  readonly pixelRatio: number;
  /** How far from a drawn line or point, in query pixels, the query point still hits it. */
  readonly threshold: number;
}

/** A world ray with a unit direction, and how near it must pass to hit. */
export interface ThresholdRay {
  readonly origin: Vec3;
  readonly direction: Vec3;
  readonly far: number;
  readonly threshold: number;
}

/** The nearest line or point hit of one instance. */
export interface ElementHit {
  /** Index of the segment or point in the mesh. */
  readonly index: number;
  /** World point on the segment, or the point itself. */
  readonly point: Vec3;
}

/** The vertex index of element `element`'s corner `corner` (2 corners per segment, 1 per point). */
function corner(mesh: Mesh, element: number, corner: number): number {
  return mesh.vertexIndex((mesh.primitive === 'lines' ? 2 : 1) * element + corner);
}

function elementCount(mesh: Mesh): number {
  return mesh.primitive === 'lines' ? mesh.elementCount >> 1 : mesh.elementCount;
}

function worldVertex(mesh: Mesh, vertex: number, world: Float64Array): [number, number, number] {
  const p = mesh.positions,
    x = p[vertex * 3]!,
    y = p[vertex * 3 + 1]!,
    z = p[vertex * 3 + 2]!;
  return [
    world[0]! * x + world[4]! * y + world[8]! * z + world[12]!,
    world[1]! * x + world[5]! * y + world[9]! * z + world[13]!,
    world[2]! * x + world[6]! * y + world[10]! * z + world[14]!,
  ];
}

function clip(m: Float64Array, p: Vec3): [number, number, number, number] {
  return [
    m[0]! * p[0] + m[4]! * p[1] + m[8]! * p[2] + m[12]!,
    m[1]! * p[0] + m[5]! * p[1] + m[9]! * p[2] + m[13]!,
    m[2]! * p[0] + m[6]! * p[1] + m[10]! * p[2] + m[14]!,
    m[3]! * p[0] + m[7]! * p[1] + m[11]! * p[2] + m[15]!,
  ];
}

const along = (origin: Vec3, direction: Vec3, p: Vec3) =>
  (p[0] - origin[0]) * direction[0] + (p[1] - origin[1]) * direction[1] + (p[2] - origin[2]) * direction[2];

const lerp = (a: Vec3, b: Vec3, t: number): [number, number, number] => [
  a[0] + t * (b[0] - a[0]),
  a[1] + t * (b[1] - a[1]),
  a[2] + t * (b[2] - a[2]),
];

/**
 * The nearest segment or point of `mesh` (placed by `world`) drawn within the frame's
 * threshold of the query point, measured along `ray` (the query's ray from the near
 * plane), or null.
 */
export function pickElementsOnScreen(
  mesh: Mesh,
  world: Float64Array,
  frame: ScreenFrame,
  ray: { readonly origin: Vec3; readonly direction: Vec3 },
): (ElementHit & { distance: number }) | null {
  const { viewProjection: vp, width, height, x: qx, y: qy, threshold } = frame;
  const toPixels = (c: readonly number[]): [number, number] => [
    (c[0]! / c[3]! + 1) * 0.5 * width,
    (1 - c[1]! / c[3]!) * 0.5 * height,
  ];
  let best: (ElementHit & { distance: number }) | null = null;
  const consider = (index: number, point: [number, number, number]) => {
    const distance = Math.max(0, along(ray.origin, ray.direction, point));
    if (!best || distance < best.distance) best = { index, point, distance };
  };
  const count = elementCount(mesh);
  if (mesh.primitive === 'points') {
    const half = (0.5 * mesh.pointSize) / frame.pixelRatio + threshold;
    for (let i = 0; i < count; i++) {
      const p = worldVertex(mesh, corner(mesh, i, 0), world);
      const c = clip(vp, p);
      // A point is clipped by its centre, as the GPU clips it.
      if (c[2] < -c[3] || c[2] > c[3] || c[3] <= 0) continue;
      const [sx, sy] = toPixels(c);
      if (Math.abs(sx - qx) <= half && Math.abs(sy - qy) <= half) consider(i, p);
    }
    return best;
  }
  for (let i = 0; i < count; i++) {
    const a = worldVertex(mesh, corner(mesh, i, 0), world),
      b = worldVertex(mesh, corner(mesh, i, 1), world);
    const ca = clip(vp, a),
      cb = clip(vp, b);
    // Clip the segment's parameter range to the near (z ≥ −w) and far (z ≤ w) planes.
    let t0 = 0,
      t1 = 1;
    for (const [da, db] of [
      [ca[2] + ca[3], cb[2] + cb[3]],
      [ca[3] - ca[2], cb[3] - cb[2]],
    ] as const) {
      if (da < 0 && db < 0) {
        t0 = 1;
        t1 = 0;
        break;
      }
      if (da < 0) t0 = Math.max(t0, da / (da - db));
      else if (db < 0) t1 = Math.min(t1, da / (da - db));
    }
    if (t0 >= t1) continue;
    const c0 = ca.map((v, k) => v + t0 * (cb[k]! - v)),
      c1 = ca.map((v, k) => v + t1 * (cb[k]! - v));
    const s0 = toPixels(c0),
      s1 = toPixels(c1);
    const ex = s1[0] - s0[0],
      ey = s1[1] - s0[1];
    const length2 = ex * ex + ey * ey;
    const s = length2 > 0 ? Math.min(1, Math.max(0, ((qx - s0[0]) * ex + (qy - s0[1]) * ey) / length2)) : 0;
    if (Math.hypot(s0[0] + s * ex - qx, s0[1] + s * ey - qy) > threshold) continue;
    // 1/w is linear across the screen: turn the screen parameter into the clip one.
    const u = s / c1[3]! / ((1 - s) / c0[3]! + s / c1[3]!);
    consider(i, lerp(a, b, t0 + u * (t1 - t0)));
  }
  return best;
}

/**
 * The nearest segment or point of `mesh` (placed by `world`) within `ray.threshold`
 * world units of the ray, measured along the ray to its closest approach, or null.
 */
export function pickElementsByRay(
  mesh: Mesh,
  world: Float64Array,
  ray: ThresholdRay,
): (ElementHit & { distance: number }) | null {
  const { origin: o, direction: d, far, threshold } = ray;
  let best: (ElementHit & { distance: number }) | null = null;
  const consider = (index: number, point: [number, number, number], t: number, gap: number) => {
    if (t < 0 || t > far || gap > threshold) return;
    if (!best || t < best.distance) best = { index, point, distance: t };
  };
  const count = elementCount(mesh);
  for (let i = 0; i < count; i++) {
    const a = worldVertex(mesh, corner(mesh, i, 0), world);
    if (mesh.primitive === 'points') {
      const t = Math.max(0, along(o, d, a));
      consider(i, a, t, Math.hypot(a[0] - o[0] - t * d[0], a[1] - o[1] - t * d[1], a[2] - o[2] - t * d[2]));
      continue;
    }
    const b = worldVertex(mesh, corner(mesh, i, 1), world);
    // Closest points of the ray o + t·d (t ≥ 0) and the segment a + s·(b − a), s in [0, 1].
    const e: Vec3 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    const w: Vec3 = [a[0] - o[0], a[1] - o[1], a[2] - o[2]];
    const ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2],
      de = d[0] * e[0] + d[1] * e[1] + d[2] * e[2],
      dw = d[0] * w[0] + d[1] * w[1] + d[2] * w[2],
      ew = e[0] * w[0] + e[1] * w[1] + e[2] * w[2];
    const denominator = ee - de * de;
    let s = denominator > 1e-12 * ee ? (de * dw - ew) / denominator : 0;
    s = ee > 0 ? Math.min(1, Math.max(0, s)) : 0;
    let t = dw + s * de;
    if (t < 0) {
      t = 0;
      s = ee > 0 ? Math.min(1, Math.max(0, -ew / ee)) : 0;
    }
    const p = lerp(a, b, s);
    consider(i, p, t, Math.hypot(p[0] - o[0] - t * d[0], p[1] - o[1] - t * d[1], p[2] - o[2] - t * d[2]));
  }
  return best;
}
