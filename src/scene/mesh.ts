/**
 * Indexed triangle meshes: the geometry a Shape draws. A mesh knows its
 * bounds and whether it is closed (2-manifold, consistently oriented), because CSG
 * and shadow volumes need closed geometry and must say so when it is not. A mesh may
 * instead draw line segments or points (glTF's LINES and POINTS): those are drawn
 * unlit, and every effect that needs a surface leaves them out or refuses them by name.
 */
import { vec3, type ReadonlyVec3 } from 'gl-matrix';
import { Dependents, dependents, nextStamp } from './change-tracking.js';
import { GeometryError } from './errors.js';
import { finiteNumbers, knownOptions, oneOf, positiveNumber, stringValue } from './validation.js';
import {
  type MeshSkin,
  type MorphTarget,
  type MorphTargetData,
  morphTargetsOf,
  morphWeightsOf,
  type SkinData,
  skinOf,
} from './mesh-deformation.js';

/**
 * What a mesh's indices (or consecutive vertices) draw: triangles (3 per triangle),
 * line segments (2 per segment, 1 px wide) or points (1 per point, `pointSize` px).
 */
export type MeshPrimitive = 'triangles' | 'lines' | 'points';

/** The sprite uv transform that leaves a point's square as it is. */
export const IDENTITY_SPRITE_UVS: readonly number[] = Object.freeze([1, 0, 0, 1, 0, 0]);

/** The primitives a mesh can draw. */
export const MESH_PRIMITIVES: readonly MeshPrimitive[] = ['triangles', 'lines', 'points'];

/** The arrays a mesh is made of; plain number arrays are copied into typed arrays. */
export interface MeshData {
  /** 3 components per vertex. */
  positions: Float32Array | readonly number[];
  /** 3 components per vertex, unit length. */
  normals?: Float32Array | readonly number[];
  /** 2 components per vertex. */
  uvs?: Float32Array | readonly number[];
  /**
   * A second texture-coordinate set, 2 components per vertex, for maps placed apart
   * from the others (glTF's TEXCOORD_1, e.g. an occlusion map); needs `uvs`.
   */
  uvs1?: Float32Array | readonly number[];
  /** 4 components per vertex; w = ±1 is the handedness of the bitangent `w · (n × t)`. */
  tangents?: Float32Array | readonly number[];
  /** 4 components per vertex: linear RGBA multiplied into the material's diffuse colour and alpha (glTF COLOR_0). */
  colors?: Float32Array | readonly number[];
  /**
   * 3 per triangle, counter-clockwise seen from the front (2 per segment for `lines`, 1
   * per point for `points`); omitted = consecutive vertices.
   */
  indices?: Uint16Array | Uint32Array | readonly number[];
  /**
   * What the mesh draws; default `triangles`. Line segments and points are drawn unlit
   * (material diffuse × texture × vertex colour) and are no surface: they cast and
   * receive no shadow, are no CSG primitive, mirror or outline target; a `Picker` hits
   * them within a tolerance.
   */
  primitive?: MeshPrimitive;
  /** Diameter of each point in pixels, for `primitive: 'points'`; default 1. */
  pointSize?: number;
  /**
   * For `primitive: 'points'` without `uvs`, where a texture spans each point's square:
   * the affine map from the square's coordinates (x right, y up, 0…1) to uvs, as
   * `[a, b, c, d, e, f]` with u = a·x + c·y + e, v = b·x + d·y + f (a glTF texture
   * transform, as the importer gives it); default `[1, 0, 0, 1, 0, 0]`, the whole image upright.
   */
  spriteUvTransform?: readonly number[] | Float32Array;
  /** A name for messages. */
  name?: string;
  /** Morph targets: per-vertex deltas blended by a shape's `morphWeights`. */
  morphTargets?: readonly MorphTargetData[];
  /** The weights of the morph targets where a shape gives none; default all 0. */
  morphWeights?: readonly number[] | Float32Array;
  /** Joint indices and weights (4 or 8 per vertex), posed by a shape's `Skeleton`. */
  skin?: SkinData;
}

/** An axis-aligned box. */
export interface Bounds {
  /** The smallest x, y and z. */
  readonly min: ReadonlyVec3;
  /** The largest x, y and z. */
  readonly max: ReadonlyVec3;
}

/** Connectivity of a mesh after welding vertices with equal positions. */
export interface MeshTopology {
  /** Every edge is shared by exactly two triangles that traverse it in opposite directions. */
  readonly closed: boolean;
  /** Edges used by one triangle only (holes, borders). */
  readonly openEdges: number;
  /** Edges used by more than two triangles. */
  readonly nonManifoldEdges: number;
  /** Edges whose two triangles traverse them in the same direction (flipped winding). */
  readonly inconsistentEdges: number;
  /** Triangles with zero area; those with a repeated welded vertex are left out of the edge count. */
  readonly degenerateTriangles: number;
  /** Number of distinct positions after welding. */
  readonly weldedVertexCount: number;
}

/** How a generator made a mesh, so the scene file can write `{"type": "box", …}` back. */
export interface GeneratorRecipe {
  /** The generator's name, e.g. `box`. */
  readonly type: string;
  /** The options it was called with. */
  readonly options: Readonly<Record<string, number | boolean>>;
}

/** @internal Key under which generators record their recipe. */
export const recordRecipe = Symbol('recordRecipe');

/** Welding tolerance relative to the bounding-box diagonal (float32 seams differ by ~1e-7). */
const WELD_TOLERANCE = 1e-6;
/** Twice the area over the squared longest edge below which a triangle counts as zero-area. */
const ZERO_AREA = 1e-7;

let nextMeshId = 1;

function toFloat32(value: Float32Array | readonly number[] | undefined): Float32Array | undefined {
  if (value === undefined) return undefined;
  return value instanceof Float32Array ? value : Float32Array.from(value);
}

/** An indexed triangle mesh with optional normals, uvs and tangents. Not a node: shapes reference it. */
export class Mesh {
  /** Identity used in messages of unnamed meshes. */
  readonly id: number = nextMeshId++;
  /** @internal Shapes drawing this mesh. */
  readonly [dependents] = new Dependents();
  /** The name used in messages. */
  readonly name: string;
  #positions: Float32Array;
  #normals: Float32Array | undefined;
  #uvs: Float32Array | undefined;
  #uvs1: Float32Array | undefined;
  #tangents: Float32Array | undefined;
  #colors: Float32Array | undefined;
  #indices: Uint16Array | Uint32Array | undefined;
  readonly #morphTargets: readonly MorphTarget[];
  readonly #morphWeights: Float32Array;
  readonly #skin: MeshSkin | undefined;
  readonly #primitive: MeshPrimitive;
  readonly #pointSize: number;
  readonly #spriteUvTransform: readonly number[];
  #version = 0;
  #recipe: GeneratorRecipe | undefined;
  #bounds: { version: number; value: Bounds } | undefined;
  #topology: { version: number; value: MeshTopology } | undefined;
  #welded: { version: number; value: Uint32Array } | undefined;

  constructor(data: MeshData) {
    if (data instanceof Mesh)
      throw new GeometryError(
        'new Mesh() takes vertex data, not a Mesh; a shape that draws a mesh is new Shape(mesh, options)',
      );
    knownOptions(
      'mesh',
      data,
      [
        'name',
        'positions',
        'normals',
        'uvs',
        'uvs1',
        'tangents',
        'colors',
        'indices',
        'primitive',
        'pointSize',
        'spriteUvTransform',
        'morphTargets',
        'morphWeights',
        'skin',
      ],
      {
        position: 'use "positions"',
        index: 'use "indices"',
      },
    );
    this.name = data.name === undefined ? '' : stringValue('mesh', 'name', data.name);
    this.#primitive =
      data.primitive === undefined ? 'triangles' : oneOf(this.label(), 'primitive', data.primitive, MESH_PRIMITIVES);
    if (data.pointSize !== undefined && this.#primitive !== 'points')
      throw new GeometryError(`${this.label()}: has a pointSize but draws ${this.#primitive}; give primitive "points"`);
    this.#pointSize = data.pointSize === undefined ? 1 : positiveNumber(this.label(), 'pointSize', data.pointSize);
    if (data.spriteUvTransform !== undefined && (this.#primitive !== 'points' || data.uvs !== undefined))
      throw new GeometryError(
        `${this.label()}: has a spriteUvTransform but ${this.#primitive === 'points' ? 'has uvs, which place its texture per point' : `draws ${this.#primitive}`}; it places a texture across points that have no uvs`,
      );
    this.#spriteUvTransform =
      data.spriteUvTransform === undefined
        ? IDENTITY_SPRITE_UVS
        : Object.freeze(finiteNumbers(this.label(), 'spriteUvTransform', data.spriteUvTransform, 6));
    if (data.positions === undefined) throw new GeometryError(`${this.label()}: positions are missing`);
    this.#positions = toFloat32(data.positions)!;
    this.#normals = toFloat32(data.normals);
    this.#uvs = toFloat32(data.uvs);
    this.#uvs1 = toFloat32(data.uvs1);
    this.#tangents = toFloat32(data.tangents);
    this.#colors = toFloat32(data.colors);
    this.#indices = this.#toIndices(data.indices);
    this.#validate();
    const count = this.vertexCount;
    this.#morphTargets = morphTargetsOf(
      this.label(),
      data.morphTargets,
      count,
      this.#normals !== undefined,
      this.#tangents !== undefined,
    );
    this.#morphWeights = morphWeightsOf(this.label(), data.morphWeights, this.#morphTargets.length);
    this.#skin = skinOf(this.label(), data.skin, count);
  }

  /** The morph targets (empty when the mesh has none). */
  get morphTargets(): readonly MorphTarget[] {
    return this.#morphTargets;
  }

  /** The weights a shape starts with (a copy; one per morph target). */
  get defaultMorphWeights(): Float32Array {
    return this.#morphWeights.slice();
  }

  /** Joint indices and weights, if the mesh is skinned. */
  get skin(): MeshSkin | undefined {
    return this.#skin;
  }

  /** `mesh "name"`, or `mesh #id` when unnamed. */
  label(): string {
    return this.name ? `${this.kind} "${this.name}"` : `${this.kind} #${this.id}`;
  }

  /** The word messages use for this kind of geometry. */
  protected get kind(): string {
    return 'mesh';
  }

  /** What the mesh draws: triangles, line segments or points. */
  get primitive(): MeshPrimitive {
    return this.#primitive;
  }

  /** Whether the mesh draws triangles: a surface that can be lit, shadowed, reflected in, outlined and cut. */
  get isSurface(): boolean {
    return this.#primitive === 'triangles';
  }

  /** Diameter of the points in pixels (1 for meshes that draw no points). */
  get pointSize(): number {
    return this.#pointSize;
  }

  /** The uvs of a point's square, `[a, b, c, d, e, f]` (see `MeshData.spriteUvTransform`). */
  get spriteUvTransform(): readonly number[] {
    return this.#spriteUvTransform;
  }

  /** Vertex positions, 3 per vertex. After editing in place, call `markChanged()`. */
  get positions(): Float32Array {
    return this.#positions;
  }

  /** Vertex normals, 3 per vertex, if present. */
  get normals(): Float32Array | undefined {
    return this.#normals;
  }

  /** Texture coordinates, 2 per vertex, if present. */
  get uvs(): Float32Array | undefined {
    return this.#uvs;
  }

  /** The second texture-coordinate set, 2 per vertex, if present. */
  get uvs1(): Float32Array | undefined {
    return this.#uvs1;
  }

  /** Tangents with handedness, 4 per vertex, if present. */
  get tangents(): Float32Array | undefined {
    return this.#tangents;
  }

  /** Linear RGBA vertex colours, 4 per vertex, if present. */
  get colors(): Float32Array | undefined {
    return this.#colors;
  }

  /** Triangle indices, if the mesh is indexed. */
  get indices(): Uint16Array | Uint32Array | undefined {
    return this.#indices;
  }

  /** Number of vertices. */
  get vertexCount(): number {
    return this.#positions.length / 3;
  }

  /** Number of triangles (0 for a mesh of lines or points). */
  get triangleCount(): number {
    return this.#primitive === 'triangles' ? this.elementCount / 3 : 0;
  }

  /** Number of indices drawn, or of vertices without indices: 3 per triangle, 2 per segment, 1 per point. */
  get elementCount(): number {
    return this.#indices ? this.#indices.length : this.vertexCount;
  }

  /** Increases on every change (`markChanged`, `computeNormals`, `computeTangents`). */
  get version(): number {
    return this.#version;
  }

  /** The generator and options that made this mesh, while it is unmodified. */
  get generator(): GeneratorRecipe | undefined {
    return this.#recipe;
  }

  /** The vertex index of corner `corner` (0…3·triangleCount−1). */
  vertexIndex(corner: number): number {
    return this.#indices ? this.#indices[corner]! : corner;
  }

  /** Axis-aligned bounds of the positions (cached until the next change). */
  get bounds(): Bounds {
    if (this.#bounds?.version !== this.#version) {
      const p = this.#positions;
      const min = vec3.fromValues(Infinity, Infinity, Infinity);
      const max = vec3.fromValues(-Infinity, -Infinity, -Infinity);
      for (let i = 0; i < p.length; i += 3) {
        for (let k = 0; k < 3; k++) {
          const c = p[i + k]!;
          if (c < min[k]!) min[k] = c;
          if (c > max[k]!) max[k] = c;
        }
      }
      this.#bounds = { version: this.#version, value: { min, max } };
    }
    return this.#bounds.value;
  }

  /**
   * Re-validates after in-place edits of the arrays and records the change, so that
   * caches (bounds, topology, GPU buffers, dynamic textures) are refreshed.
   */
  markChanged(): void {
    this.#validate();
    this.checkGeometry();
    this.#changed();
  }

  /** Hook for subclasses with extra constraints, run by `markChanged()`. */
  protected checkGeometry(): void {}

  /**
   * Connectivity after welding positions that agree within 1e-6 of the bounding-box
   * diagonal (generators' seams and poles weld exactly). Cached until the next change.
   */
  topology(): MeshTopology {
    if (this.#topology?.version !== this.#version) {
      this.#topology = { version: this.#version, value: this.#computeTopology() };
    }
    return this.#topology.value;
  }

  /**
   * For every vertex, the index of its welded position (the welding `topology()` uses):
   * vertices that differ only in normals or uvs share one. Cached until the next change.
   */
  weldedIndices(): Uint32Array {
    if (this.#welded?.version !== this.#version)
      this.#welded = { version: this.#version, value: Uint32Array.from(this.#weld()) };
    return this.#welded.value;
  }

  /** Replaces the normals by area-weighted vertex normals; a vertex on no proper triangle gets +Z. */
  computeNormals(): this {
    const p = this.#positions;
    const n = new Float32Array(p.length);
    const e1 = vec3.create(),
      e2 = vec3.create(),
      face = vec3.create();
    for (let t = 0; t < this.triangleCount; t++) {
      const a = this.vertexIndex(3 * t),
        b = this.vertexIndex(3 * t + 1),
        c = this.vertexIndex(3 * t + 2);
      vec3.set(e1, p[3 * b]! - p[3 * a]!, p[3 * b + 1]! - p[3 * a + 1]!, p[3 * b + 2]! - p[3 * a + 2]!);
      vec3.set(e2, p[3 * c]! - p[3 * a]!, p[3 * c + 1]! - p[3 * a + 1]!, p[3 * c + 2]! - p[3 * a + 2]!);
      // The unnormalised cross product is twice the area: the weighting comes for free.
      vec3.cross(face, e1, e2);
      for (const v of [a, b, c]) for (let k = 0; k < 3; k++) n[3 * v + k] += face[k]!;
    }
    for (let v = 0; v < this.vertexCount; v++) {
      const length = Math.hypot(n[3 * v]!, n[3 * v + 1]!, n[3 * v + 2]!);
      if (length > 0 && Number.isFinite(length)) {
        for (let k = 0; k < 3; k++) n[3 * v + k]! /= length;
      } else {
        n.set([0, 0, 1], 3 * v);
      }
    }
    this.#normals = n;
    this.#changed();
    return this;
  }

  /**
   * Replaces the tangents by per-vertex tangents along increasing u (Lengyel's
   * method), orthogonalised against the normal (Gram-Schmidt), with the bitangent's
   * handedness in w. Needs uvs; computes normals first if there are none.
   */
  computeTangents(): this {
    const uv = this.#uvs;
    if (!uv) throw new GeometryError(`${this.label()}: computeTangents needs uvs; give the mesh texture coordinates`);
    if (!this.#normals) this.computeNormals();
    const p = this.#positions,
      n = this.#normals!;
    const tan = new Float32Array(p.length),
      bitan = new Float32Array(p.length);
    for (let t = 0; t < this.triangleCount; t++) {
      const a = this.vertexIndex(3 * t),
        b = this.vertexIndex(3 * t + 1),
        c = this.vertexIndex(3 * t + 2);
      const x1 = p[3 * b]! - p[3 * a]!,
        y1 = p[3 * b + 1]! - p[3 * a + 1]!,
        z1 = p[3 * b + 2]! - p[3 * a + 2]!;
      const x2 = p[3 * c]! - p[3 * a]!,
        y2 = p[3 * c + 1]! - p[3 * a + 1]!,
        z2 = p[3 * c + 2]! - p[3 * a + 2]!;
      const s1 = uv[2 * b]! - uv[2 * a]!,
        t1 = uv[2 * b + 1]! - uv[2 * a + 1]!;
      const s2 = uv[2 * c]! - uv[2 * a]!,
        t2 = uv[2 * c + 1]! - uv[2 * a + 1]!;
      const det = s1 * t2 - s2 * t1;
      // A triangle whose uvs have no area says nothing about the tangent direction.
      if (det === 0 || !Number.isFinite(det)) continue;
      const r = 1 / det;
      const sdir = [(t2 * x1 - t1 * x2) * r, (t2 * y1 - t1 * y2) * r, (t2 * z1 - t1 * z2) * r];
      const tdir = [(s1 * x2 - s2 * x1) * r, (s1 * y2 - s2 * y1) * r, (s1 * z2 - s2 * z1) * r];
      for (const v of [a, b, c]) {
        for (let k = 0; k < 3; k++) {
          tan[3 * v + k] += sdir[k]!;
          bitan[3 * v + k] += tdir[k]!;
        }
      }
    }
    const out = new Float32Array(this.vertexCount * 4);
    const nv = vec3.create(),
      tv = vec3.create(),
      bv = vec3.create(),
      cross = vec3.create();
    for (let v = 0; v < this.vertexCount; v++) {
      vec3.set(nv, n[3 * v]!, n[3 * v + 1]!, n[3 * v + 2]!);
      vec3.set(tv, tan[3 * v]!, tan[3 * v + 1]!, tan[3 * v + 2]!);
      vec3.set(bv, bitan[3 * v]!, bitan[3 * v + 1]!, bitan[3 * v + 2]!);
      vec3.scaleAndAdd(tv, tv, nv, -vec3.dot(nv, tv));
      if (vec3.length(tv) < 1e-12) anyPerpendicular(tv, nv);
      vec3.normalize(tv, tv);
      vec3.cross(cross, nv, tv);
      out.set([tv[0]!, tv[1]!, tv[2]!, vec3.dot(cross, bv) < 0 ? -1 : 1], 4 * v);
    }
    this.#tangents = out;
    this.#changed();
    return this;
  }

  /** @internal Called by generators right after construction. */
  [recordRecipe](recipe: GeneratorRecipe): this {
    this.#recipe = recipe;
    return this;
  }

  #changed(): void {
    this.#version++;
    this.#recipe = undefined;
    this[dependents].notify(nextStamp());
  }

  #toIndices(value: MeshData['indices']): Uint16Array | Uint32Array | undefined {
    if (value === undefined || value instanceof Uint16Array || value instanceof Uint32Array) return value;
    if (!Array.isArray(value)) {
      throw new GeometryError(`${this.label()}: indices must be a Uint16Array, Uint32Array or array of integers`);
    }
    value.forEach((index, i) => {
      if (!Number.isInteger(index) || index < 0) {
        throw new GeometryError(`${this.label()}: index ${i} is ${String(index)}; expected an integer ≥ 0`);
      }
    });
    return this.#positions.length / 3 <= 65536 ? Uint16Array.from(value) : Uint32Array.from(value);
  }

  #validate(): void {
    const label = this.label();
    const p = this.#positions;
    if (!(p instanceof Float32Array))
      throw new GeometryError(`${label}: positions must be a Float32Array or array of numbers`);
    if (p.length % 3 !== 0) {
      throw new GeometryError(`${label}: positions has ${p.length} values; expected 3 per vertex`);
    }
    const count = p.length / 3;
    if (count === 0) throw new GeometryError(`${label}: has no vertices`);
    const check = (array: Float32Array | undefined, what: string, size: number, plural: string): void => {
      if (array === undefined) return;
      if (array.length !== size * count) {
        throw new GeometryError(
          `${label}: ${plural} has ${array.length} values; expected ${size} per vertex (${size * count} for ${count} vertices)`,
        );
      }
      for (let i = 0; i < array.length; i++) {
        if (!Number.isFinite(array[i]))
          throw new GeometryError(`${label}: ${what} ${Math.floor(i / size)} is ${array[i]}`);
      }
    };
    check(p, 'position', 3, 'positions');
    check(this.#normals, 'normal', 3, 'normals');
    check(this.#uvs, 'uv', 2, 'uvs');
    check(this.#uvs1, 'second-set uv', 2, 'uvs1');
    if (this.#uvs1 && !this.#uvs)
      throw new GeometryError(`${label}: has uvs1 but no uvs; the second set needs the first`);
    check(this.#tangents, 'tangent', 4, 'tangents');
    check(this.#colors, 'colour', 4, 'colors');
    const tangents = this.#tangents;
    if (tangents) {
      for (let v = 0; v < count; v++) {
        const w = tangents[4 * v + 3]!;
        if (w !== 1 && w !== -1)
          throw new GeometryError(`${label}: tangent ${v} has handedness ${w}; expected 1 or -1`);
      }
    }
    const indices = this.#indices;
    const per = this.#primitive === 'triangles' ? 3 : this.#primitive === 'lines' ? 2 : 1;
    if (indices) {
      if (indices.length === 0 || indices.length % per !== 0) {
        throw new GeometryError(`${label}: ${indices.length} indices is not a positive multiple of ${per}`);
      }
      for (let i = 0; i < indices.length; i++) {
        if (indices[i]! >= count)
          throw new GeometryError(`${label}: index ${i} is ${indices[i]}, out of range for ${count} vertices`);
      }
    } else if (count % per !== 0) {
      throw new GeometryError(`${label}: ${count} vertices without indices is not a multiple of ${per}; add indices`);
    }
  }

  #computeTopology(): MeshTopology {
    const weld = this.weldedIndices();
    let welded = 0;
    for (const w of weld) if (w + 1 > welded) welded = w + 1;
    const forward = new Map<number, number>();
    const backward = new Map<number, number>();
    let degenerate = 0;
    const p = this.#positions;
    const e1 = vec3.create(),
      e2 = vec3.create(),
      e3 = vec3.create(),
      cross = vec3.create();
    for (let t = 0; t < this.triangleCount; t++) {
      const a = this.vertexIndex(3 * t),
        b = this.vertexIndex(3 * t + 1),
        c = this.vertexIndex(3 * t + 2);
      const corners = [weld[a]!, weld[b]!, weld[c]!];
      if (corners[0] === corners[1] || corners[1] === corners[2] || corners[2] === corners[0]) {
        degenerate++;
        continue;
      }
      vec3.set(e1, p[3 * b]! - p[3 * a]!, p[3 * b + 1]! - p[3 * a + 1]!, p[3 * b + 2]! - p[3 * a + 2]!);
      vec3.set(e2, p[3 * c]! - p[3 * a]!, p[3 * c + 1]! - p[3 * a + 1]!, p[3 * c + 2]! - p[3 * a + 2]!);
      vec3.sub(e3, e2, e1);
      const longest = Math.max(vec3.sqrLen(e1), vec3.sqrLen(e2), vec3.sqrLen(e3));
      // A collinear triangle with three distinct corners still connects its edges, so it stays in.
      if (vec3.length(vec3.cross(cross, e1, e2)) <= ZERO_AREA * longest) degenerate++;
      for (let k = 0; k < 3; k++) {
        const from = corners[k]!,
          to = corners[(k + 1) % 3]!;
        const key = Math.min(from, to) * welded + Math.max(from, to);
        const map = from < to ? forward : backward;
        map.set(key, (map.get(key) ?? 0) + 1);
      }
    }
    let openEdges = 0,
      nonManifoldEdges = 0,
      inconsistentEdges = 0;
    for (const key of new Set([...forward.keys(), ...backward.keys()])) {
      const f = forward.get(key) ?? 0,
        b = backward.get(key) ?? 0;
      if (f + b === 1) openEdges++;
      else if (f + b > 2) nonManifoldEdges++;
      else if (f !== b) inconsistentEdges++;
    }
    const edges = forward.size + backward.size;
    return {
      closed: edges > 0 && openEdges === 0 && nonManifoldEdges === 0 && inconsistentEdges === 0,
      openEdges,
      nonManifoldEdges,
      inconsistentEdges,
      degenerateTriangles: degenerate,
      weldedVertexCount: welded,
    };
  }

  /** Maps each vertex to a welded index; looks in neighbouring grid cells so near-equal points never straddle a cell border. */
  #weld(): number[] {
    const { min, max } = this.bounds;
    const tolerance = WELD_TOLERANCE * vec3.distance(min, max);
    const p = this.#positions;
    const result: number[] = new Array(this.vertexCount);
    if (tolerance === 0) {
      const exact = new Map<string, number>();
      for (let v = 0; v < this.vertexCount; v++) {
        const key = `${p[3 * v]},${p[3 * v + 1]},${p[3 * v + 2]}`;
        if (!exact.has(key)) exact.set(key, exact.size);
        result[v] = exact.get(key)!;
      }
      return result;
    }
    const cells = new Map<string, number[]>();
    const representatives: number[] = [];
    for (let v = 0; v < this.vertexCount; v++) {
      const x = p[3 * v]!,
        y = p[3 * v + 1]!,
        z = p[3 * v + 2]!;
      const cx = Math.floor(x / tolerance),
        cy = Math.floor(y / tolerance),
        cz = Math.floor(z / tolerance);
      let found = -1;
      search: for (let dx = -1; dx <= 1; dx++) {
        for (let dy = -1; dy <= 1; dy++) {
          for (let dz = -1; dz <= 1; dz++) {
            for (const r of cells.get(`${cx + dx},${cy + dy},${cz + dz}`) ?? []) {
              const u = representatives[r]!;
              if (
                Math.abs(p[3 * u]! - x) <= tolerance &&
                Math.abs(p[3 * u + 1]! - y) <= tolerance &&
                Math.abs(p[3 * u + 2]! - z) <= tolerance
              ) {
                found = r;
                break search;
              }
            }
          }
        }
      }
      if (found < 0) {
        found = representatives.length;
        representatives.push(v);
        const key = `${cx},${cy},${cz}`;
        const list = cells.get(key);
        if (list) list.push(found);
        else cells.set(key, [found]);
      }
      result[v] = found;
    }
    return result;
  }
}

/** Some unit vector perpendicular to `n`, for vertices whose uvs give no tangent. */
function anyPerpendicular(out: vec3, n: ReadonlyVec3): vec3 {
  const axis = Math.abs(n[0]) < 0.9 ? vec3.fromValues(1, 0, 0) : vec3.fromValues(0, 1, 0);
  vec3.cross(out, n, axis);
  return vec3.normalize(out, out);
}
