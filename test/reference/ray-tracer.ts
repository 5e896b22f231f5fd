/**
 * The reference ray tracer (DESIGN §5): exact visibility over the scene's own
 * triangles, independent of the GL code and of the renderer. One three-mesh-bvh BVH
 * over all instances' world-space triangles (float64) answers every ray; shadow
 * masks, mirror images and CSG visibility are built on `traceFirst`/`traceAll`.
 */
import { BufferAttribute, BufferGeometry, DoubleSide, Ray, Vector3 } from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import type { Camera } from '../../src/scene/camera.js';
import type { SceneNode } from '../../src/scene/node.js';
import { CameraRays, type Vec3 } from './camera-rays.js';
import { collectSceneTriangles, type SceneTriangles } from './scene-triangles.js';

/** One ray–triangle intersection. */
export interface RayHit {
  /** Depth-first instance number. */
  readonly instance: number;
  /** Triangle index in {@link SceneTriangles}. */
  readonly triangle: number;
  /** Distance from the ray origin (the direction is unit length). */
  readonly distance: number;
  /** Whether the ray meets the triangle's front side. */
  readonly frontFacing: boolean;
}

/** A hit with its surface: where it is and which way the surface faces. */
export interface SurfaceHit extends RayHit {
  readonly point: Vec3;
  /** Unit geometric normal, turned towards the ray's origin side. */
  readonly faceNormal: Vec3;
  /** Unit interpolated shading normal, turned towards the ray's origin side. */
  readonly normal: Vec3;
}

/** Which hits a `traceFirst` accepts. */
export interface TraceOptions {
  /** Farthest distance considered; default Infinity. */
  far?: number;
  /** Nearest distance considered; default 0. */
  near?: number;
  /**
   * `'visible'` (default) skips back faces of instances that are not double-sided,
   * as the renderer culls them; `'both'` takes every face (shadow rays: a surface
   * blocks light whichever way it faces).
   */
  sides?: 'visible' | 'both';
  /** Instances for which this is false are transparent to the ray. */
  accept?: (instance: number) => boolean;
}

/** What the camera sees at every pixel centre; arrays are per pixel, rows bottom to top. */
export interface ReferenceImage {
  readonly width: number;
  readonly height: number;
  /** Visible instance, −1 for background. */
  readonly ids: Int32Array;
  /** Distance along the view axis (−z in view space); Infinity for background. */
  readonly viewDepth: Float64Array;
  /** Window depth in [0, 1] (z_ndc · 0.5 + 0.5); 1 for background. */
  readonly windowDepth: Float64Array;
  /** World shading normal facing the eye, 3 per pixel (0 for background). */
  readonly normals: Float32Array;
  /** The visible surface per pixel, null for background. */
  readonly hits: readonly (SurfaceHit | null)[];
  /** The camera rays used. */
  readonly rays: CameraRays;
}

/** A three-mesh-bvh intersection, as far as this file reads it. */
interface BvhIntersection {
  distance: number;
  faceIndex: number;
}

/** Ray casting over every shape instance of a scene. */
export class ReferenceRayTracer {
  /** The flattened scene. */
  readonly triangles: SceneTriangles;
  readonly #geometry = new BufferGeometry();
  readonly #bvh: MeshBVH | null;
  readonly #ray = new Ray(new Vector3(), new Vector3());
  /** Distances within this of each other count as one surface crossing (float64 over the scene's extent). */
  readonly epsilon: number;

  constructor(root: SceneNode) {
    this.triangles = collectSceneTriangles(root);
    const count = this.triangles.instanceOf.length;
    this.#geometry.setAttribute('position', new BufferAttribute(this.triangles.positions, 3));
    this.#geometry.setIndex(new BufferAttribute(Uint32Array.from({ length: count * 3 }, (_, i) => i), 1));
    // Indirect: the BVH keeps our triangle order, so faceIndex is our triangle index.
    this.#bvh = count > 0 ? new MeshBVH(this.#geometry, { indirect: true }) : null;
    let extent = 0;
    for (const v of this.triangles.positions) extent = Math.max(extent, Math.abs(v));
    this.epsilon = 1e-9 * Math.max(1, extent);
  }

  /** Number of shape instances. */
  get instanceCount(): number {
    return this.triangles.instances.length;
  }

  /** Every intersection along the ray up to `far`, front and back faces, sorted by distance. */
  traceAll(origin: Vec3, direction: Vec3, far = Infinity): RayHit[] {
    if (!this.#bvh) return [];
    this.#setRay(origin, direction);
    const found = this.#bvh.raycast(this.#ray, DoubleSide, 0, far) as BvhIntersection[];
    return found.map((h) => this.#rayHit(h, direction)).sort((a, b) => a.distance - b.distance);
  }

  /** The nearest accepted intersection, with its surface, or null. */
  traceFirst(origin: Vec3, direction: Vec3, options: TraceOptions = {}): SurfaceHit | null {
    if (!this.#bvh) return null;
    const { far = Infinity, near = 0, sides = 'visible', accept } = options;
    this.#setRay(origin, direction);
    const found = this.#bvh.raycast(this.#ray, DoubleSide, near, far) as BvhIntersection[];
    let best: RayHit | null = null;
    for (const h of found) {
      if (best && h.distance >= best.distance) continue;
      const hit = this.#rayHit(h, direction);
      if (accept && !accept(hit.instance)) continue;
      if (sides === 'visible' && !hit.frontFacing && !this.triangles.instances[hit.instance]!.doubleSided) continue;
      best = hit;
    }
    return best ? this.surface(best, origin, direction) : null;
  }

  /** The surface of a hit: point, geometric and shading normal, both turned to face the ray. */
  surface(hit: RayHit, origin: Vec3, direction: Vec3): SurfaceHit {
    const { positions, cornerNormals, faceNormals } = this.triangles;
    const t = hit.distance;
    const point: Vec3 = [origin[0] + t * direction[0], origin[1] + t * direction[1], origin[2] + t * direction[2]];
    const o = hit.triangle * 9;
    const sign = hit.frontFacing ? 1 : -1;
    const f = hit.triangle * 3;
    const faceNormal: Vec3 = [sign * faceNormals[f]!, sign * faceNormals[f + 1]!, sign * faceNormals[f + 2]!];
    const [u, v, w] = barycentric(positions, o, point);
    const normal: Vec3 = [0, 0, 0];
    for (let k = 0; k < 3; k++) normal[k] = u * cornerNormals[o + k]! + v * cornerNormals[o + 3 + k]! + w * cornerNormals[o + 6 + k]!;
    const facing = normal[0] * direction[0] + normal[1] * direction[1] + normal[2] * direction[2] > 0 ? -1 : 1;
    const length = Math.hypot(...normal) || 1;
    return { ...hit, point, faceNormal, normal: [facing * normal[0] / length, facing * normal[1] / length, facing * normal[2] / length] };
  }

  /** Traces one ray per pixel centre of `camera`'s view, between its near and far planes. */
  render(camera: Camera, width: number, height: number): ReferenceImage {
    const rays = new CameraRays(camera, width, height);
    const pixels = width * height;
    const ids = new Int32Array(pixels).fill(-1);
    const viewDepth = new Float64Array(pixels).fill(Infinity);
    const windowDepth = new Float64Array(pixels).fill(1);
    const normals = new Float32Array(pixels * 3);
    const hits: (SurfaceHit | null)[] = new Array<SurfaceHit | null>(pixels).fill(null);
    for (let j = 0; j < height; j++) {
      for (let i = 0; i < width; i++) {
        const p = j * width + i;
        const ray = rays.pixel(i, j);
        const hit = this.traceFirst(ray.origin, ray.direction, { far: ray.length });
        if (!hit) continue;
        hits[p] = hit;
        ids[p] = hit.instance;
        viewDepth[p] = rays.viewDepth(hit.point);
        windowDepth[p] = rays.windowDepth(hit.point);
        normals.set(hit.normal, p * 3);
      }
    }
    return { width, height, ids, viewDepth, windowDepth, normals, hits, rays };
  }

  /** Frees the BVH's geometry. */
  dispose(): void {
    this.#geometry.dispose();
  }

  #setRay(origin: Vec3, direction: Vec3): void {
    this.#ray.origin.set(origin[0], origin[1], origin[2]);
    this.#ray.direction.set(direction[0], direction[1], direction[2]);
  }

  #rayHit(h: BvhIntersection, direction: Vec3): RayHit {
    const n = this.triangles.faceNormals, f = h.faceIndex * 3;
    const frontFacing = n[f]! * direction[0] + n[f + 1]! * direction[1] + n[f + 2]! * direction[2] < 0;
    return { instance: this.triangles.instanceOf[h.faceIndex]!, triangle: h.faceIndex, distance: h.distance, frontFacing };
  }
}

/** Barycentric weights of `p` in the triangle at `offset` (9 numbers), by sub-triangle areas. */
function barycentric(positions: Float64Array, offset: number, p: Vec3): Vec3 {
  const a = positions.subarray(offset, offset + 3), b = positions.subarray(offset + 3, offset + 6), c = positions.subarray(offset + 6, offset + 9);
  const v0 = [b[0]! - a[0]!, b[1]! - a[1]!, b[2]! - a[2]!], v1 = [c[0]! - a[0]!, c[1]! - a[1]!, c[2]! - a[2]!];
  const v2 = [p[0] - a[0]!, p[1] - a[1]!, p[2] - a[2]!];
  const dot = (x: number[], y: number[]) => x[0]! * y[0]! + x[1]! * y[1]! + x[2]! * y[2]!;
  const d00 = dot(v0, v0), d01 = dot(v0, v1), d11 = dot(v1, v1), d20 = dot(v2, v0), d21 = dot(v2, v1);
  const denominator = d00 * d11 - d01 * d01;
  if (denominator === 0) return [1 / 3, 1 / 3, 1 / 3];
  const v = (d11 * d20 - d01 * d21) / denominator, w = (d00 * d21 - d01 * d20) / denominator;
  return [1 - v - w, v, w];
}
