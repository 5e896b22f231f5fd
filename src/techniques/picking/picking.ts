/**
 * Picking (a standard service of a scene graph): which shape instance a world
 * ray or a pixel hits first, where, and on which triangle, segment or point. One
 * three-mesh-bvh BVH per triangle Mesh in its own space, rebuilt when the mesh's
 * version changes; each instance is tested by taking the ray into its object space.
 * Faces are culled as the renderer culls them unless asked otherwise, so a pick finds
 * what is seen. Lines and points are hit within a tolerance (line-picking.ts).
 */
import { mat4 } from 'gl-matrix';
import { BufferAttribute, BufferGeometry, DoubleSide, FrontSide, Ray, Vector3 } from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import type { Camera } from '../../scene/camera.js';
import { posedMesh } from '../../scene/deformation.js';
import type { Bounds, Mesh, MeshPrimitive } from '../../scene/mesh.js';
import type { SceneNode } from '../../scene/node.js';
import type { Shape } from '../../scene/shape.js';
import type { Vector3 as Vec3 } from '../../scene/validation.js';
import { Engine } from '../core/engine.js';
import { transformBounds } from '../core/inspection.js';
import { pickElementsByRay, pickElementsOnScreen, type ScreenFrame } from './line-picking.js';

/** A world-space ray; `direction` need not be unit length. */
export interface RayPickQuery {
  /** World-space start of the ray. */
  readonly origin: Vec3;
  /** World-space direction (need not be unit length). */
  readonly direction: Vec3;
}

/**
 * A pixel position as DOM events give it: x to the right, y DOWN from the top edge,
 * in pixels of a `width` × `height` viewport (pixel centres at +0.5). The ray runs
 * from the near to the far plane of `camera`.
 */
export interface ScreenPickQuery {
  /** `[x, y]` in pixels, y down from the top edge. */
  readonly screen: readonly [number, number];
  /** The camera the pixel is seen with. */
  readonly camera: Camera;
  /** Width of the viewport in pixels. */
  readonly width: number;
  /** Height of the viewport in pixels. */
  readonly height: number;
  /**
   * Drawing-buffer pixels per query pixel, e.g. `devicePixelRatio` when `width` and
   * `height` are the canvas's CSS size; default 1. Only a point's size (given in
   * drawing-buffer pixels) depends on it.
   */
  readonly pixelRatio?: number;
}

/** What to pick with. */
export type PickQuery = RayPickQuery | ScreenPickQuery;

/** Options of a pick. */
export interface PickOptions {
  /**
   * `'as-rendered'` (default): back faces of shapes without a double-sided material
   * are skipped, as the renderer culls them. `'include'`: every face is hit.
   */
  backFaces?: 'as-rendered' | 'include';
  /** Instances for which this returns false are not hit. */
  filter?: (shape: Shape, path: readonly SceneNode[]) => boolean;
  /**
   * Screen queries: a line segment is hit when the query point lies within this many
   * pixels of it as drawn, a point when the query point lies within its drawn square
   * (`pointSize`) grown by this many pixels. Default 2.
   */
  pixelThreshold?: number;
  /**
   * Ray queries: a line segment or point is hit when the ray passes within this world
   * distance of it. Default 0: a ray of no width hits no line or point.
   */
  worldThreshold?: number;
}

/** The first hit of a pick. */
export interface PickResult {
  /** The shape hit. */
  readonly shape: Shape;
  /** Depth-first number of the instance (the numbering of the id pass). */
  readonly instance: number;
  /** Nodes from the root to the shape: tells instances of a shared subgraph apart. */
  readonly path: readonly SceneNode[];
  /** World-space hit point. */
  readonly point: Vec3;
  /**
   * World-space unit geometric normal of the triangle hit, turned to face the ray; for
   * a line or point, which have no normal, the unit vector back along the ray.
   */
  readonly normal: Vec3;
  /**
   * World distance from the ray's origin to `point`; for a line or point, to where the
   * ray passes closest to it.
   */
  readonly distance: number;
  /** What the mesh hit draws: which kind of element `index` counts. */
  readonly primitive: MeshPrimitive;
  /** Index of the triangle, segment or point hit in the shape's mesh. */
  readonly index: number;
  /** Index of the triangle hit in the shape's mesh; −1 for a line or point. */
  readonly triangle: number;
  /** The world ray used (unit direction); for screen queries, it starts on the near plane. */
  readonly ray: {
    /** World-space start. */
    readonly origin: Vec3;
    /** World-space unit direction. */
    readonly direction: Vec3;
  };
}

/** Raised for a query that does not describe a ray. */
export class PickQueryError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'PickQueryError';
  }
}

interface PickInstance {
  readonly shape: Shape;
  readonly path: readonly SceneNode[];
  readonly world: Float64Array;
  readonly inverse: Float64Array | null;
  readonly bounds: Bounds;
  readonly doubleSided: boolean;
}

interface CachedBvh {
  readonly version: number;
  readonly bvh: MeshBVH;
}

/** A three-mesh-bvh intersection, as far as picking reads it. */
interface BvhIntersection {
  point: Vector3;
  faceIndex: number;
}

/** Picks shape instances by ray; keeps one BVH per mesh and the instance list per scene version. */
export class Picker {
  #bvhs = new WeakMap<Mesh, CachedBvh>();
  /** Deforming shapes' current pose, posed on the CPU, by the shape's deep version. */
  #posed = new WeakMap<Shape, { stamp: number; mesh: Mesh }>();
  #instances = new WeakMap<SceneNode, { stamp: number; list: readonly PickInstance[] }>();
  readonly #ray = new Ray(new Vector3(), new Vector3());

  /** The first instance below `root` that the query's ray hits, or null. */
  pick(root: SceneNode, query: PickQuery, options: PickOptions = {}): PickResult | null {
    const { ray, frame } = 'screen' in query ? screenRay(query, options) : { ray: worldRay(query), frame: null };
    const cullBackFaces = (options.backFaces ?? 'as-rendered') === 'as-rendered';
    const worldThreshold = options.worldThreshold ?? 0;
    if (!(worldThreshold >= 0 && Number.isFinite(worldThreshold)))
      throw new PickQueryError(`pick: worldThreshold must be a finite distance ≥ 0, got ${worldThreshold}`);
    let best: PickResult | null = null;
    this.#instancesOf(root).forEach((instance, index) => {
      if (options.filter && !options.filter(instance.shape, instance.path)) return;
      const surface = instance.shape.geometry.isSurface;
      // Lines and points are tested in world space: a flattening transform leaves them pickable.
      if (surface && !instance.inverse) return;
      if (!surface && !frame && worldThreshold === 0) return;
      // A screen query's tolerance is in pixels, which no world box bounds: lines and points are tested whole.
      if (surface || !frame) {
        const box = surface ? instance.bounds : grown(instance.bounds, worldThreshold);
        const entry = rayBoxEntry(ray.origin, ray.direction, box);
        if (entry === null || entry > ray.far || (best && entry > best.distance)) return;
      }
      const hit = surface
        ? this.#pickInstance(instance, ray, cullBackFaces && !instance.doubleSided)
        : this.#pickElements(instance, ray, frame, worldThreshold);
      if (hit && (!best || hit.distance < best.distance)) best = { ...hit, instance: index };
    });
    return best;
  }

  /** Forgets every cached BVH and instance list. */
  clear(): void {
    this.#bvhs = new WeakMap();
    this.#posed = new WeakMap();
    this.#instances = new WeakMap();
  }

  #pickElements(
    instance: PickInstance,
    ray: WorldRay,
    frame: ScreenFrame | null,
    worldThreshold: number,
  ): Omit<PickResult, 'instance'> | null {
    const mesh = this.#geometryOf(instance.shape);
    const hit = frame
      ? pickElementsOnScreen(mesh, instance.world, frame, ray)
      : pickElementsByRay(mesh, instance.world, { ...ray, threshold: worldThreshold });
    if (!hit) return null;
    return {
      shape: instance.shape,
      path: instance.path,
      point: hit.point,
      normal: [0 - ray.direction[0], 0 - ray.direction[1], 0 - ray.direction[2]],
      distance: hit.distance,
      primitive: mesh.primitive,
      index: hit.index,
      triangle: -1,
      ray: { origin: ray.origin, direction: ray.direction },
    };
  }

  #pickInstance(instance: PickInstance, ray: WorldRay, frontOnly: boolean): Omit<PickResult, 'instance'> | null {
    const inverse = instance.inverse!,
      m = instance.world;
    const o = transformPoint(inverse, ray.origin);
    const d = transformVector(inverse, ray.direction);
    // Distances along the local ray are the world distances times this factor (the map is affine).
    const scale = Math.hypot(...d);
    if (scale === 0) return null;
    this.#ray.origin.set(o[0], o[1], o[2]);
    this.#ray.direction.set(d[0] / scale, d[1] / scale, d[2] / scale);
    // The front-face test is the same in object space: n · d is invariant under M and
    // its inverse transpose, also for mirroring transforms.
    const geometry = this.#geometryOf(instance.shape);
    const local = this.#bvhOf(geometry).raycastFirst(
      this.#ray,
      frontOnly ? FrontSide : DoubleSide,
      0,
      ray.far * scale,
    ) as BvhIntersection | null;
    if (!local) return null;
    const point = transformPoint(m, [local.point.x, local.point.y, local.point.z]);
    const distance =
      (point[0] - ray.origin[0]) * ray.direction[0] +
      (point[1] - ray.origin[1]) * ray.direction[1] +
      (point[2] - ray.origin[2]) * ray.direction[2];
    const normal = worldFaceNormal(geometry, local.faceIndex, m);
    if (normal[0] * ray.direction[0] + normal[1] * ray.direction[1] + normal[2] * ray.direction[2] > 0) {
      // 0 − v rather than −v: a flipped zero stays +0.
      normal[0] = 0 - normal[0];
      normal[1] = 0 - normal[1];
      normal[2] = 0 - normal[2];
    }
    return {
      shape: instance.shape,
      path: instance.path,
      point,
      normal,
      distance,
      primitive: 'triangles',
      index: local.faceIndex,
      triangle: local.faceIndex,
      ray: { origin: ray.origin, direction: ray.direction },
    };
  }

  /** What the renderer draws of `shape`: its mesh, or a deforming shape's current pose. */
  #geometryOf(shape: Shape): Mesh {
    if (!shape.deforms) return shape.geometry;
    const stamp = shape.deepVersion();
    const cached = this.#posed.get(shape);
    if (cached?.stamp === stamp) return cached.mesh;
    const mesh = posedMesh(shape.geometry, shape.skeleton, shape.morphWeights);
    this.#posed.set(shape, { stamp, mesh });
    return mesh;
  }

  #bvhOf(mesh: Mesh): MeshBVH {
    const cached = this.#bvhs.get(mesh);
    if (cached?.version === mesh.version) return cached.bvh;
    cached?.bvh.geometry.dispose();
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(mesh.positions.slice(), 3));
    const count = mesh.triangleCount * 3;
    geometry.setIndex(
      new BufferAttribute(
        mesh.indices ? Uint32Array.from(mesh.indices) : Uint32Array.from({ length: count }, (_, i) => i),
        1,
      ),
    );
    // Indirect: the BVH leaves the triangle order alone, so faceIndex is the mesh's triangle index.
    const bvh = new MeshBVH(geometry, { indirect: true });
    this.#bvhs.set(mesh, { version: mesh.version, bvh });
    return bvh;
  }

  #instancesOf(root: SceneNode): readonly PickInstance[] {
    const stamp = root.deepVersion();
    const cached = this.#instances.get(root);
    if (cached?.stamp === stamp) return cached.list;
    const list: PickInstance[] = [];
    new Engine().traverse(root, {
      shape(shape, engine) {
        const world = Float64Array.from(engine.worldMatrix);
        const inverse = mat4.invert(new Float64Array(16), world) as Float64Array | null;
        list.push({
          shape,
          path: engine.path,
          world,
          inverse,
          bounds: padded(transformBounds(shape.bounds, engine.worldMatrix)),
          doubleSided: engine.material?.doubleSided ?? false,
        });
      },
    });
    this.#instances.set(root, { stamp, list });
    return list;
  }
}

interface WorldRay {
  readonly origin: Vec3;
  /** Unit length. */
  readonly direction: Vec3;
  /** Farthest world distance considered. */
  readonly far: number;
}

function worldRay(query: RayPickQuery): WorldRay {
  const { origin, direction } = query;
  const length = Math.hypot(...direction);
  if (![...origin, ...direction].every(Number.isFinite) || length === 0) {
    throw new PickQueryError(
      `pick: expected a finite origin and a non-zero finite direction, got origin [${origin.join(', ')}], direction [${direction.join(', ')}]`,
    );
  }
  return {
    origin: [...origin],
    direction: [direction[0] / length, direction[1] / length, direction[2] / length],
    far: Infinity,
  };
}

function screenRay(query: ScreenPickQuery, options: PickOptions): { ray: WorldRay; frame: ScreenFrame } {
  const {
    screen: [x, y],
    camera,
    width,
    height,
    pixelRatio = 1,
  } = query;
  const { pixelThreshold = 2 } = options;
  if (!(width > 0 && height > 0) || !Number.isFinite(x) || !Number.isFinite(y)) {
    throw new PickQueryError(
      `pick: expected finite screen coordinates in a viewport of positive size, got [${x}, ${y}] in ${width}x${height}`,
    );
  }
  if (!(pixelRatio > 0 && Number.isFinite(pixelRatio)))
    throw new PickQueryError(`pick: pixelRatio must be a finite number > 0, got ${pixelRatio}`);
  if (!(pixelThreshold >= 0 && Number.isFinite(pixelThreshold)))
    throw new PickQueryError(`pick: pixelThreshold must be a finite number of pixels ≥ 0, got ${pixelThreshold}`);
  const viewProjection = mat4.multiply(
    new Float64Array(16),
    camera.projectionMatrix(width / height),
    camera.viewMatrix(),
  ) as Float64Array;
  const inverse = mat4.invert(new Float64Array(16), viewProjection) as Float64Array | null;
  if (!inverse) throw new PickQueryError(`pick: the view-projection of ${camera.label()} is singular`);
  // DOM y grows downwards; NDC y grows upwards.
  const nx = (x / width) * 2 - 1,
    ny = 1 - (y / height) * 2;
  const near = transformPoint(inverse, [nx, ny, -1], true),
    far = transformPoint(inverse, [nx, ny, 1], true);
  const d: Vec3 = [far[0] - near[0], far[1] - near[1], far[2] - near[2]];
  const length = Math.hypot(...d);
  return {
    ray: { origin: near, direction: [d[0] / length, d[1] / length, d[2] / length], far: length },
    frame: { viewProjection, width, height, x, y, pixelRatio, threshold: pixelThreshold },
  };
}

/** The box grown by `by` on every side. */
function grown(box: Bounds, by: number): Bounds {
  return {
    min: [box.min[0]! - by, box.min[1]! - by, box.min[2]! - by],
    max: [box.max[0]! + by, box.max[1]! + by, box.max[2]! + by],
  };
}

/** m · (p, 1), divided by w when `project` is set. */
function transformPoint(m: Float64Array, p: Vec3, project = false): [number, number, number] {
  const w = project ? m[3]! * p[0] + m[7]! * p[1] + m[11]! * p[2] + m[15]! : 1;
  return [
    (m[0]! * p[0] + m[4]! * p[1] + m[8]! * p[2] + m[12]!) / w,
    (m[1]! * p[0] + m[5]! * p[1] + m[9]! * p[2] + m[13]!) / w,
    (m[2]! * p[0] + m[6]! * p[1] + m[10]! * p[2] + m[14]!) / w,
  ];
}

function transformVector(m: Float64Array, v: Vec3): [number, number, number] {
  return [
    m[0]! * v[0] + m[4]! * v[1] + m[8]! * v[2],
    m[1]! * v[0] + m[5]! * v[1] + m[9]! * v[2],
    m[2]! * v[0] + m[6]! * v[1] + m[10]! * v[2],
  ];
}

/** Unit normal of the world-space triangle, on the side the local winding calls front. */
function worldFaceNormal(mesh: Mesh, triangle: number, m: Float64Array): [number, number, number] {
  const p = mesh.positions;
  const corner = (k: number) => {
    const v = mesh.vertexIndex(triangle * 3 + k);
    return transformPoint(m, [p[v * 3]!, p[v * 3 + 1]!, p[v * 3 + 2]!]);
  };
  const a = corner(0),
    b = corner(1),
    c = corner(2);
  const e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
    e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
  const n: [number, number, number] = [
    e1[1]! * e2[2]! - e1[2]! * e2[1]!,
    e1[2]! * e2[0]! - e1[0]! * e2[2]!,
    e1[0]! * e2[1]! - e1[1]! * e2[0]!,
  ];
  // A mirroring transform reverses the winding of the world triangle.
  const sign = mat4.determinant(m) < 0 ? -1 : 1;
  const length = Math.hypot(...n) || 1;
  return [(sign * n[0]) / length, (sign * n[1]) / length, (sign * n[2]) / length];
}

/** The box grown by float32 rounding, so that a grazing ray is not refused by its rounded bounds. */
function padded(box: Bounds): Bounds {
  const pad = [0, 1, 2].map((k) => 1e-6 * (box.max[k]! - box.min[k]! + Math.abs(box.min[k]!) + Math.abs(box.max[k]!)));
  return {
    min: [box.min[0]! - pad[0]!, box.min[1]! - pad[1]!, box.min[2]! - pad[2]!],
    max: [box.max[0]! + pad[0]!, box.max[1]! + pad[1]!, box.max[2]! + pad[2]!],
  };
}

/** Distance along a unit ray to where it enters the box (0 when it starts inside), or null if it misses. */
function rayBoxEntry(origin: Vec3, direction: Vec3, box: Bounds): number | null {
  let near = 0,
    far = Infinity;
  for (let k = 0; k < 3; k++) {
    const o = origin[k]!,
      d = direction[k]!,
      lo = box.min[k]!,
      hi = box.max[k]!;
    if (d === 0) {
      if (o < lo || o > hi) return null;
      continue;
    }
    let t0 = (lo - o) / d,
      t1 = (hi - o) / d;
    if (t0 > t1) [t0, t1] = [t1, t0];
    near = Math.max(near, t0);
    far = Math.min(far, t1);
    if (near > far) return null;
  }
  return near;
}
