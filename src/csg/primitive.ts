import { CSGError } from './errors.js';

/**
 * How a primitive joins the partial product: intersected primitives bound the
 * product, subtracted ones carve it. `x − y` is `x ∩ complement(y)`.
 */
export type CSGOperation = 'intersection' | 'subtraction';

/** An axis-aligned box in the primitive's own (object) coordinates. */
export interface BoundingBox {
  /** The smallest x, y and z. */
  readonly min: readonly [number, number, number];
  /** The largest x, y and z. */
  readonly max: readonly [number, number, number];
}

/**
 * One CSG primitive of a partial product: a closed solid wound counter-clockwise seen
 * from outside in its own coordinates, that the application draws itself, as in
 * OpenCSG's `Primitive`. A mirroring transform (negative scale) is allowed: the
 * library takes the winding on screen from the transform, not from `gl.frontFace`.
 */
export interface Primitive {
  /** Intersected with, or subtracted from, the partial product. */
  readonly operation: CSGOperation;
  /**
   * The most front faces any ray meets: 1 for convex solids, 2 for a torus seen
   * edge-on, and so on. Goldfeather tests that many layers; SCS needs 1.
   */
  readonly convexity: number;
  /** Bounds of the positions `draw` sends, in the same (object) coordinates. */
  readonly bounds: BoundingBox;
  /** Clip-from-object matrix (projection × view × model), column-major 4×4. */
  readonly transform: ArrayLike<number>;
  /**
   * Names the triangles `draw` sends: a string or number that changes whenever they
   * change — the mesh's identity and its edit count, e.g. `` `${mesh.id}:${mesh.version}` ``.
   * Where queries answer frames late (browsers), a call whose every primitive has one
   * reuses the ID-texture readbacks of an earlier call on identical input instead of
   * stalling for them (or going without), and the frame-lagged occlusion queries are
   * keyed by it too. Without it nothing is reused that depends on the triangles beyond
   * their bounds, except the frame-lagged queries, which then take unchanged bounds
   * and transforms for unchanged geometry.
   */
  readonly geometryKey?: string | number;
  /**
   * Draws the solid's triangles with positions in attribute location 0 (vec3 or
   * vec4) and nothing else: no program, state or framebuffer changes. The library
   * binds its own program before calling and restores the caller's VAO afterwards.
   */
  draw(gl: WebGL2RenderingContext): void;
}

/**
 * Whether `p`'s front faces are clockwise on screen: its transform mirrors (a negative
 * scale, a reflected camera) where a projection alone, whose determinant is negative,
 * keeps counter-clockwise front faces counter-clockwise. That holds for projections
 * whose depth grows away from the eye, which renderCSG's less-than test needs anyway
 * (a reversed-Z projection would flip it).
 */
export function clockwiseOnScreen(p: Primitive): boolean {
  return determinant(p.transform) > 0;
}

/** The determinant of a column-major 4×4 matrix, by its 2×2 minors. */
function determinant(m: ArrayLike<number>): number {
  const a = (i: number) => m[i]!;
  const s0 = a(0) * a(5) - a(4) * a(1);
  const s1 = a(0) * a(9) - a(8) * a(1);
  const s2 = a(0) * a(13) - a(12) * a(1);
  const s3 = a(4) * a(9) - a(8) * a(5);
  const s4 = a(4) * a(13) - a(12) * a(5);
  const s5 = a(8) * a(13) - a(12) * a(9);
  const c5 = a(10) * a(15) - a(14) * a(11);
  const c4 = a(6) * a(15) - a(14) * a(7);
  const c3 = a(6) * a(11) - a(10) * a(7);
  const c2 = a(2) * a(15) - a(14) * a(3);
  const c1 = a(2) * a(11) - a(10) * a(3);
  const c0 = a(2) * a(7) - a(6) * a(3);
  return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
}

/** Rejects what would render garbage silently: NaN/∞ matrices and bounds, bad convexity, empty boxes. */
export function validatePrimitives(primitives: readonly Primitive[]): void {
  primitives.forEach((p, i) => {
    const name = `primitive ${i}`;
    if (p.operation !== 'intersection' && p.operation !== 'subtraction') {
      throw new CSGError(`${name}: operation must be 'intersection' or 'subtraction', got ${String(p.operation)}`);
    }
    if (!Number.isInteger(p.convexity) || p.convexity < 1) {
      throw new CSGError(`${name}: convexity must be an integer ≥ 1 (1 for convex solids), got ${p.convexity}`);
    }
    if (p.transform.length !== 16 || !Array.from(p.transform).every(Number.isFinite)) {
      throw new CSGError(`${name}: transform must be 16 finite numbers (a column-major clip-from-object matrix)`);
    }
    const { min, max } = p.bounds;
    for (let a = 0; a < 3; a++) {
      if (!Number.isFinite(min[a]!) || !Number.isFinite(max[a]!) || min[a]! > max[a]!) {
        throw new CSGError(
          `${name}: bounds must be finite with min ≤ max on every axis, got min ${min.join(',')} max ${max.join(',')}`,
        );
      }
    }
    if (typeof p.draw !== 'function') throw new CSGError(`${name}: draw must be a function`);
    const key = p.geometryKey;
    if (key !== undefined && typeof key !== 'string' && !(typeof key === 'number' && Number.isFinite(key)))
      throw new CSGError(`${name}: geometryKey must be a string or a finite number, got ${String(key)}`);
  });
}
