/**
 * The reference strokes of TextureEdges on a CSG solid, computed on the CPU from a
 * ray-traced image of the solid (its visible primitive and depth per pixel):
 * - each primitive's mesh edges that TextureEdges shows (open borders, creases above its
 *   angle, silhouettes), over the pixels of its stroke whose edge point the solid's
 *   surface passes through: among the ray-traced texels around the point one lies no
 *   farther and one no nearer than the edge, within `SOLID_SURFACE_TOLERANCE` pixels'
 *   worth of view depth;
 * - the curves where one primitive cuts another: per pair of neighbouring texels of
 *   different primitives whose window depths, each extended linearly from its own side,
 *   cross between them, the pixels within half the width of the point half-way between.
 * Strokes are the pixels a stroke covers by half or more.
 */
import { mat3, mat4, vec3 } from 'gl-matrix';
import type { Camera } from '../../src/scene/camera.js';
import type { Mesh } from '../../src/scene/mesh.js';
import type { StrokePattern } from '../../src/scene/texture-edges.js';
import { meshEdges } from '../../src/techniques/highlighting/edge-geometry.js';
import { CURVE_DEPTH_EPSILON, SOLID_SURFACE_TOLERANCE } from '../../src/techniques/highlighting/solid-edges.js';

/** A ray-traced image of the solid alone, rows bottom to top. */
export interface SolidImageReference {
  /** The primitive seen per pixel (any number per primitive), −1 where the solid is not. */
  readonly ids: Int32Array;
  /** Window depth in [0, 1]. */
  readonly windowDepth: Float64Array;
  /** Distance along the view axis. */
  readonly viewDepth: Float64Array;
}

/** A primitive's mesh where the scene places it. */
export interface StrokedPrimitive {
  readonly mesh: Mesh;
  readonly worldMatrix: ArrayLike<number>;
}

/** How TextureEdges is declared. */
export interface StrokeStyle {
  readonly width: number;
  /** Default 30 degrees. */
  readonly creaseAngle?: number;
  /** Default true. */
  readonly silhouettes?: boolean;
  /** `solid` strokes keep their width; `ink` tapers towards an edge's ends (the curves are drawn solid). Default solid. */
  readonly stroke?: Extract<StrokePattern, 'solid' | 'ink'>;
}

/** The reference strokes, per pixel (1/0), mesh edges and intersection curves apart. */
export function solidStrokes(
  image: SolidImageReference,
  primitives: readonly StrokedPrimitive[],
  camera: Camera,
  size: number,
  style: StrokeStyle,
): { meshEdges: Uint8Array; curves: Uint8Array } {
  const { ids, windowDepth, viewDepth } = image;
  const half = style.width / 2;
  const id = (i: number, j: number) => (i < 0 || j < 0 || i >= size || j >= size ? -1 : ids[j * size + i]!);
  const z = (i: number, j: number) => windowDepth[j * size + i]!;

  const curves = new Uint8Array(size * size);
  for (let j = 0; j < size; j++)
    for (let i = 0; i < size; i++)
      for (const [di, dj] of [
        [1, 0],
        [0, 1],
      ] as const) {
        const a = id(i, j),
          b = id(i + di, j + dj);
        if (a < 0 || b < 0 || a === b) continue;
        const za = z(i, j),
          zb = z(i + di, j + dj);
        const sa = id(i - di, j - dj) === a ? za - z(i - di, j - dj) : 0;
        const sb = id(i + 2 * di, j + 2 * dj) === b ? z(i + 2 * di, j + 2 * dj) - zb : 0;
        const f0 = za - (zb - sb),
          f1 = za + sa - zb;
        if (Math.min(f0, f1) > CURVE_DEPTH_EPSILON || Math.max(f0, f1) < -CURVE_DEPTH_EPSILON) continue;
        const bx = i + 0.5 + di / 2,
          by = j + 0.5 + dj / 2;
        for (let y = Math.floor(by - half - 1); y <= by + half + 1; y++)
          for (let x = Math.floor(bx - half - 1); x <= bx + half + 1; x++)
            if (x >= 0 && y >= 0 && x < size && y < size && Math.hypot(x + 0.5 - bx, y + 0.5 - by) <= half)
              curves[y * size + x] = 1;
      }

  const view = Float64Array.from(camera.viewMatrix()) as unknown as mat4;
  const projection = Float64Array.from(camera.projectionMatrix(1)) as unknown as mat4;
  const pixelSize = 2 / (projection[5] * size);
  const creaseCos = Math.cos(((style.creaseAngle ?? 30) * Math.PI) / 180);
  const edges = new Uint8Array(size * size);
  for (const primitive of primitives) {
    const modelView = mat4.multiply(
      new Float64Array(16) as unknown as mat4,
      view,
      Float64Array.from(primitive.worldMatrix) as unknown as mat4,
    );
    const normalMatrix = mat3.normalFromMat4(new Float64Array(9) as unknown as mat3, modelView)!;
    const { data, count } = meshEdges(primitive.mesh);
    for (let e = 0; e < count; e++) {
      const at = (k: number) => vec3.fromValues(data[12 * e + k]!, data[12 * e + k + 1]!, data[12 * e + k + 2]!);
      const n1 = vec3.transformMat3(vec3.create(), at(6), normalMatrix);
      const n2 = vec3.transformMat3(vec3.create(), at(9), normalMatrix);
      const open = vec3.squaredLength(at(9)) < 0.25;
      const a = vec3.transformMat4(vec3.create(), at(0), modelView);
      const b = vec3.transformMat4(vec3.create(), at(3), modelView);
      const mid = vec3.lerp(vec3.create(), a, b, 0.5);
      const facing = (n: vec3) => vec3.dot(n, vec3.negate(vec3.create(), mid)) > 0;
      const crease = !open && vec3.dot(vec3.normalize(n1, n1), vec3.normalize(n2, n2)) < creaseCos;
      const silhouette = !open && (style.silhouettes ?? true) && facing(n1) !== facing(n2);
      if (!(open || crease || silhouette)) continue;
      const screen = (p: vec3): [number, number] => {
        const c = vec3.transformMat4(vec3.create(), p, projection);
        return [(c[0] * 0.5 + 0.5) * size, (c[1] * 0.5 + 0.5) * size];
      };
      const sa = screen(a),
        sb = screen(b);
      const da = -a[2],
        db = -b[2];
      const length = Math.hypot(sb[0] - sa[0], sb[1] - sa[1]);
      const dir = length > 1e-4 ? [(sb[0] - sa[0]) / length, (sb[1] - sa[1]) / length] : [1, 0];
      const onSurface = (along: number) => {
        const s = Math.min(Math.max(along, 0), length) / Math.max(length, 1e-9);
        const cx = sa[0] + dir[0]! * s * length,
          cy = sa[1] + dir[1]! * s * length;
        // 1 / view depth is affine in screen space along the edge.
        const depth = 1 / ((1 - s) / da + s / db);
        const slack = SOLID_SURFACE_TOLERANCE * pixelSize * depth;
        const ti = Math.floor(cx),
          tj = Math.floor(cy);
        let nearer = false,
          farther = false;
        for (let dj = -1; dj <= 1; dj++)
          for (let di = -1; di <= 1; di++) {
            if (id(ti + di, tj + dj) < 0) continue;
            const d = viewDepth[(tj + dj) * size + ti + di]!;
            nearer ||= d <= depth + slack;
            farther ||= d >= depth - slack;
          }
        return nearer && farther;
      };
      const lo = [Math.min(sa[0], sb[0]) - half - 1, Math.min(sa[1], sb[1]) - half - 1];
      const hi = [Math.max(sa[0], sb[0]) + half + 1, Math.max(sa[1], sb[1]) + half + 1];
      for (let j = Math.max(0, Math.floor(lo[1]!)); j <= Math.min(size - 1, hi[1]!); j++)
        for (let i = Math.max(0, Math.floor(lo[0]!)); i <= Math.min(size - 1, hi[0]!); i++) {
          const px = i + 0.5 - sa[0],
            py = j + 0.5 - sa[1];
          const along = px * dir[0]! + py * dir[1]!;
          const across = -px * dir[1]! + py * dir[0]!;
          const t = Math.min(Math.max(along / Math.max(length, 1), 0), 1);
          const w = style.stroke === 'ink' ? half * (0.3 + 0.7 * Math.sqrt(Math.sin(Math.PI * t))) : half;
          if (Math.abs(across) > w || along < -half || along > length + half) continue;
          if (onSurface(along)) edges[j * size + i] = 1;
        }
    }
  }
  return { meshEdges: edges, curves };
}
