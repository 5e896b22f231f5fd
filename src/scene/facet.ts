/**
 * Facet: planar geometry, the kind a planar mirror reflects in. The plane is
 * derived from the triangles, so it cannot disagree with what is drawn.
 */
import { vec3 } from 'gl-matrix';
import { GeometryError } from './errors.js';
import { Mesh, type MeshData } from './mesh.js';

/** A plane `[nx, ny, nz, d]` with unit normal n and n·p + d = 0 for points p on it. */
export type Plane = readonly [number, number, number, number];

/** Distance from the plane allowed for a vertex, relative to the bounding-box diagonal. */
const PLANARITY_TOLERANCE = 1e-5;

/** A mesh whose vertices all lie on one plane and whose triangles all face one way. */
export class Facet extends Mesh {
  #plane: Plane;

  /** Throws `GeometryError` if the vertices are not coplanar or a triangle faces the other way. */
  constructor(data: MeshData) {
    super(data);
    if (!this.isSurface)
      throw new GeometryError(`${this.label()}: draws ${this.primitive}; a facet is a planar surface of triangles`);
    this.#plane = this.#computePlane();
  }

  /** @inheritdoc */
  protected override get kind(): string {
    return 'facet';
  }

  /** The plane; its normal points to the front side (where the winding looks counter-clockwise). */
  get plane(): Plane {
    return this.#plane;
  }

  /** @inheritdoc */
  protected override checkGeometry(): void {
    this.#plane = this.#computePlane();
  }

  #computePlane(): Plane {
    const p = this.positions;
    const normal = vec3.create(),
      e1 = vec3.create(),
      e2 = vec3.create(),
      face = vec3.create();
    const faces: vec3[] = [];
    for (let t = 0; t < this.triangleCount; t++) {
      const a = this.vertexIndex(3 * t),
        b = this.vertexIndex(3 * t + 1),
        c = this.vertexIndex(3 * t + 2);
      vec3.set(e1, p[3 * b]! - p[3 * a]!, p[3 * b + 1]! - p[3 * a + 1]!, p[3 * b + 2]! - p[3 * a + 2]!);
      vec3.set(e2, p[3 * c]! - p[3 * a]!, p[3 * c + 1]! - p[3 * a + 1]!, p[3 * c + 2]! - p[3 * a + 2]!);
      vec3.cross(face, e1, e2);
      faces.push(vec3.clone(face));
      vec3.add(normal, normal, face);
    }
    const length = vec3.length(normal);
    if (!(length > 0)) throw new GeometryError(`${this.label()}: has no area, so it defines no plane`);
    vec3.scale(normal, normal, 1 / length);
    faces.forEach((f, t) => {
      const area = vec3.length(f);
      if (area > 0 && vec3.dot(f, normal) < -1e-6 * area) {
        throw new GeometryError(`${this.label()}: triangle ${t} faces the other way; a facet must have one front side`);
      }
    });
    const centroid = vec3.create();
    for (let v = 0; v < this.vertexCount; v++) {
      centroid[0] += p[3 * v]!;
      centroid[1] += p[3 * v + 1]!;
      centroid[2] += p[3 * v + 2]!;
    }
    vec3.scale(centroid, centroid, 1 / this.vertexCount);
    // `+ 0` turns −0 into 0 so plane equations print and compare cleanly.
    const d = -vec3.dot(normal, centroid) + 0;
    const { min, max } = this.bounds;
    const tolerance = PLANARITY_TOLERANCE * vec3.distance(min, max);
    for (let v = 0; v < this.vertexCount; v++) {
      const distance = normal[0]! * p[3 * v]! + normal[1]! * p[3 * v + 1]! + normal[2]! * p[3 * v + 2]! + d;
      if (Math.abs(distance) > tolerance) {
        throw new GeometryError(
          `${this.label()}: vertex ${v} is ${Math.abs(distance).toPrecision(3)} off the plane (tolerance ${tolerance.toPrecision(3)}); a facet must be planar`,
        );
      }
    }
    return Object.freeze([normal[0]!, normal[1]!, normal[2]!, d] as const);
  }
}
