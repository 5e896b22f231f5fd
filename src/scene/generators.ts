/**
 * Mesh generators. Every mesh is centred at the origin, fits the unit cube by
 * default, has counter-clockwise front faces pointing outwards, normals, uvs and
 * tangents, and no zero-area triangle: poles and apexes get one vertex per segment
 * (at the same position) instead of collapsed quads. All but `plane` are closed.
 * Round primitives have their axis along +Y.
 */
import { Facet } from './facet.js';
import { Mesh, recordRecipe } from './mesh.js';
import { integerInRange, invalid, positiveNumber, stringValue } from './validation.js';

/** The name option every generator takes. */
export interface GeneratorOptions {
  /** Name of the mesh; defaults to the generator's name. */
  name?: string;
}

/** Collects vertices and triangles. */
class MeshBuilder {
  readonly positions: number[] = [];
  readonly normals: number[] = [];
  readonly uvs: number[] = [];
  readonly indices: number[] = [];

  vertex(position: readonly number[], normal: readonly number[], uv: readonly number[]): number {
    this.positions.push(...position);
    this.normals.push(...normal);
    this.uvs.push(...uv);
    return this.positions.length / 3 - 1;
  }

  triangle(a: number, b: number, c: number): void {
    this.indices.push(a, b, c);
  }

  /** The two triangles of quad a-b-c-d (counter-clockwise). */
  quad(a: number, b: number, c: number, d: number): void {
    this.triangle(a, b, c);
    this.triangle(a, c, d);
  }

  build(type: string, name: string, options: Record<string, number | boolean>): Mesh {
    return new Mesh({ positions: this.positions, normals: this.normals, uvs: this.uvs, indices: this.indices, name })
      .computeTangents()
      [recordRecipe]({ type, options });
  }
}

function meshName(type: string, options: GeneratorOptions): string {
  return options.name === undefined ? type : stringValue(type, 'name', options.name);
}

const segments = (type: string, property: string, value: number, min: number): number =>
  integerInRange(type, property, value, min, 1 << 20);

/**
 * Most vertices one generated mesh may have (2^24, about 1 GB of vertex data in
 * JavaScript arrays): beyond it a mistyped segment count would exhaust memory
 * before anything could be drawn.
 */
export const MAX_GENERATED_VERTICES = 1 << 24;

/** The vertex budget of the load in progress, charged by each generator before it allocates. */
let loadBudget: { limit: number; used: number } | undefined;

/**
 * Runs `load` with a budget of `limit` generated vertices in all, so that a small
 * file asking for huge meshes is refused before anything is allocated.
 */
export function withVertexBudget<T>(limit: number, load: () => T): T {
  const outer = loadBudget;
  loadBudget = { limit, used: 0 };
  try {
    return load();
  } finally {
    loadBudget = outer;
  }
}

/** Charges `count` vertices of a mesh whose size `property` chose; refuses a mesh over either limit. */
export function reserveVertices(subject: string, property: string, value: unknown, count: number): void {
  const what = `${count.toLocaleString('en')} vertices`;
  if (count > MAX_GENERATED_VERTICES)
    invalid(
      subject,
      property,
      `a size giving at most ${MAX_GENERATED_VERTICES.toLocaleString('en')} vertices, not ${what}`,
      value,
    );
  if (!loadBudget) return;
  if (loadBudget.used + count > loadBudget.limit) {
    const before = loadBudget.used > 0 ? ` after ${loadBudget.used.toLocaleString('en')} already loaded` : '';
    invalid(
      subject,
      property,
      `a size within this load's budget of ${loadBudget.limit.toLocaleString('en')} vertices (the maxVertices option), not ${what}${before}`,
      value,
    );
  }
  loadBudget.used += count;
}

/** Options of `box`. */
export interface BoxOptions extends GeneratorOptions {
  /** Edge length of a cube, the default for the three below; default 1. */
  size?: number;
  /** Extent along X. */
  width?: number;
  /** Extent along Y. */
  height?: number;
  /** Extent along Z. */
  depth?: number;
}

/** A box with one set of four vertices per face (hard edges); `box(2)` is a cube of edge 2. */
export function box(options: BoxOptions | number = {}): Mesh {
  const o = typeof options === 'number' ? { size: options } : options;
  const size = positiveNumber('box', 'size', o.size ?? 1);
  const width = positiveNumber('box', 'width', o.width ?? size);
  const height = positiveNumber('box', 'height', o.height ?? size);
  const depth = positiveNumber('box', 'depth', o.depth ?? size);
  const half = [width / 2, height / 2, depth / 2];
  reserveVertices('box', 'size', size, 24);
  const b = new MeshBuilder();
  // Per face: normal n and in-plane axes u, v with u × v = n, so the quad is CCW from outside.
  const faces: ReadonlyArray<readonly [number[], number[], number[]]> = [
    [
      [1, 0, 0],
      [0, 0, -1],
      [0, 1, 0],
    ],
    [
      [-1, 0, 0],
      [0, 0, 1],
      [0, 1, 0],
    ],
    [
      [0, 1, 0],
      [1, 0, 0],
      [0, 0, -1],
    ],
    [
      [0, -1, 0],
      [1, 0, 0],
      [0, 0, 1],
    ],
    [
      [0, 0, 1],
      [1, 0, 0],
      [0, 1, 0],
    ],
    [
      [0, 0, -1],
      [-1, 0, 0],
      [0, 1, 0],
    ],
  ];
  for (const [n, u, v] of faces) {
    const corner = (s: number, t: number): number => {
      const p = [0, 1, 2].map((k) => (n[k]! + s * u[k]! + t * v[k]!) * half[k]!);
      return b.vertex(p, n, [(s + 1) / 2, (t + 1) / 2]);
    };
    b.quad(corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1));
  }
  return b.build('box', meshName('box', o), { width, height, depth });
}

/** Options of `sphere`. */
export interface SphereOptions extends GeneratorOptions {
  /** Default 0.5. */
  radius?: number;
  /** Segments around the Y axis, ≥ 3; default 32. */
  widthSegments?: number;
  /** Segments from pole to pole, ≥ 2; default 16. */
  heightSegments?: number;
}

/** A UV sphere with poles on the Y axis; u runs around, v from the south (0) to the north pole (1). */
export function sphere(options: SphereOptions = {}): Mesh {
  const radius = positiveNumber('sphere', 'radius', options.radius ?? 0.5);
  const w = segments('sphere', 'widthSegments', options.widthSegments ?? 32, 3);
  const h = segments('sphere', 'heightSegments', options.heightSegments ?? 16, 2);
  reserveVertices('sphere', 'widthSegments', w, 2 * w + (h - 1) * (w + 1));
  const b = new MeshBuilder();
  const rows: number[][] = [];
  for (let iy = 0; iy <= h; iy++) {
    const row: number[] = [];
    if (iy === 0 || iy === h) {
      // One pole vertex per segment, so every pole triangle has its own uv and none collapses.
      const y = iy === 0 ? 1 : -1;
      for (let ix = 0; ix < w; ix++)
        row.push(b.vertex([0, y * radius, 0], [0, y, 0], [(ix + 0.5) / w, iy === 0 ? 1 : 0]));
    } else {
      const theta = (iy / h) * Math.PI;
      for (let ix = 0; ix <= w; ix++) {
        // The seam column reuses angle 0 so its positions equal the first column's exactly.
        const phi = ((ix % w) / w) * 2 * Math.PI;
        const n = [Math.sin(theta) * Math.cos(phi), Math.cos(theta), -Math.sin(theta) * Math.sin(phi)];
        row.push(
          b.vertex(
            n.map((c) => c * radius),
            n,
            [ix / w, 1 - iy / h],
          ),
        );
      }
    }
    rows.push(row);
  }
  for (let iy = 0; iy < h; iy++) {
    for (let ix = 0; ix < w; ix++) {
      if (iy === 0) b.triangle(rows[0]![ix]!, rows[1]![ix]!, rows[1]![ix + 1]!);
      else if (iy === h - 1) b.triangle(rows[iy]![ix]!, rows[h]![ix]!, rows[iy]![ix + 1]!);
      else b.quad(rows[iy]![ix]!, rows[iy + 1]![ix]!, rows[iy + 1]![ix + 1]!, rows[iy]![ix + 1]!);
    }
  }
  return b.build('sphere', meshName('sphere', options), { radius, widthSegments: w, heightSegments: h });
}

/** Adds a disc cap at height y facing +Y (`up`) or −Y, sharing the side's ring positions. */
function cap(b: MeshBuilder, radius: number, y: number, radial: number, up: boolean): void {
  const normal = [0, up ? 1 : -1, 0];
  const centre = b.vertex([0, y, 0], normal, [0.5, 0.5]);
  const ring: number[] = [];
  for (let ix = 0; ix < radial; ix++) {
    const phi = (ix / radial) * 2 * Math.PI;
    const c = Math.cos(phi),
      s = Math.sin(phi);
    ring.push(b.vertex([radius * c, y, -radius * s], normal, [0.5 + 0.5 * c, 0.5 + (up ? 0.5 : -0.5) * s]));
  }
  for (let ix = 0; ix < radial; ix++) {
    const next = ring[(ix + 1) % radial]!;
    if (up) b.triangle(centre, ring[ix]!, next);
    else b.triangle(centre, next, ring[ix]!);
  }
}

/** Options of `cylinder`. */
export interface CylinderOptions extends GeneratorOptions {
  /** Default 0.5. */
  radius?: number;
  /** Extent along Y; default 1. */
  height?: number;
  /** Segments around the axis, ≥ 3; default 32. */
  radialSegments?: number;
  /** Close both ends with discs; default true (an open tube is not closed). */
  capped?: boolean;
}

/** A cylinder along Y. */
export function cylinder(options: CylinderOptions = {}): Mesh {
  const radius = positiveNumber('cylinder', 'radius', options.radius ?? 0.5);
  const height = positiveNumber('cylinder', 'height', options.height ?? 1);
  const radial = segments('cylinder', 'radialSegments', options.radialSegments ?? 32, 3);
  const capped = options.capped ?? true;
  if (typeof capped !== 'boolean') invalid('cylinder', 'capped', 'boolean', capped);
  reserveVertices('cylinder', 'radialSegments', radial, 2 * (radial + 1) + (capped ? 2 * (radial + 1) : 0));
  const b = new MeshBuilder();
  const top: number[] = [],
    bottom: number[] = [];
  for (let ix = 0; ix <= radial; ix++) {
    const phi = ((ix % radial) / radial) * 2 * Math.PI;
    const c = Math.cos(phi),
      s = Math.sin(phi);
    top.push(b.vertex([radius * c, height / 2, -radius * s], [c, 0, -s], [ix / radial, 1]));
    bottom.push(b.vertex([radius * c, -height / 2, -radius * s], [c, 0, -s], [ix / radial, 0]));
  }
  for (let ix = 0; ix < radial; ix++) b.quad(top[ix]!, bottom[ix]!, bottom[ix + 1]!, top[ix + 1]!);
  if (capped) {
    cap(b, radius, height / 2, radial, true);
    cap(b, radius, -height / 2, radial, false);
  }
  return b.build('cylinder', meshName('cylinder', options), { radius, height, radialSegments: radial, capped });
}

/** Options of `cone`. */
export interface ConeOptions extends GeneratorOptions {
  /** Radius of the base; default 0.5. */
  radius?: number;
  /** Extent along Y, base at −height/2, apex at +height/2; default 1. */
  height?: number;
  /** Segments around the axis, ≥ 3; default 32. */
  radialSegments?: number;
}

/** A closed cone along Y with its apex up. */
export function cone(options: ConeOptions = {}): Mesh {
  const radius = positiveNumber('cone', 'radius', options.radius ?? 0.5);
  const height = positiveNumber('cone', 'height', options.height ?? 1);
  const radial = segments('cone', 'radialSegments', options.radialSegments ?? 32, 3);
  reserveVertices('cone', 'radialSegments', radial, 3 * radial + 2);
  const b = new MeshBuilder();
  const slope = Math.hypot(height, radius);
  const normalAt = (phi: number): number[] => [
    (height * Math.cos(phi)) / slope,
    radius / slope,
    (-height * Math.sin(phi)) / slope,
  ];
  const base: number[] = [];
  for (let ix = 0; ix <= radial; ix++) {
    const phi = ((ix % radial) / radial) * 2 * Math.PI;
    base.push(
      b.vertex([radius * Math.cos(phi), -height / 2, -radius * Math.sin(phi)], normalAt(phi), [ix / radial, 0]),
    );
  }
  for (let ix = 0; ix < radial; ix++) {
    // One apex vertex per segment, with the normal of the segment's middle.
    const phi = ((ix + 0.5) / radial) * 2 * Math.PI;
    const apex = b.vertex([0, height / 2, 0], normalAt(phi), [(ix + 0.5) / radial, 1]);
    b.triangle(apex, base[ix]!, base[ix + 1]!);
  }
  cap(b, radius, -height / 2, radial, false);
  return b.build('cone', meshName('cone', options), { radius, height, radialSegments: radial });
}

/** Options of `torus`. */
export interface TorusOptions extends GeneratorOptions {
  /** Distance from the centre to the middle of the tube; default 0.35. */
  radius?: number;
  /** Radius of the tube, < radius; default 0.15. */
  tube?: number;
  /** Segments around the tube, ≥ 3; default 16. */
  radialSegments?: number;
  /** Segments around the ring, ≥ 3; default 48. */
  tubularSegments?: number;
}

/** A torus lying in the XZ plane, around the Y axis. */
export function torus(options: TorusOptions = {}): Mesh {
  const radius = positiveNumber('torus', 'radius', options.radius ?? 0.35);
  const tube = positiveNumber('torus', 'tube', options.tube ?? 0.15);
  if (tube >= radius) invalid('torus', 'tube', `number < radius (${radius}), else the torus intersects itself`, tube);
  const radial = segments('torus', 'radialSegments', options.radialSegments ?? 16, 3);
  const tubular = segments('torus', 'tubularSegments', options.tubularSegments ?? 48, 3);
  reserveVertices('torus', 'tubularSegments', tubular, (radial + 1) * (tubular + 1));
  const b = new MeshBuilder();
  const grid: number[][] = [];
  for (let i = 0; i <= tubular; i++) {
    const u = ((i % tubular) / tubular) * 2 * Math.PI;
    const row: number[] = [];
    for (let j = 0; j <= radial; j++) {
      const v = ((j % radial) / radial) * 2 * Math.PI;
      const n = [Math.cos(v) * Math.cos(u), Math.sin(v), -Math.cos(v) * Math.sin(u)];
      const p = [radius * Math.cos(u) + tube * n[0]!, tube * n[1]!, -radius * Math.sin(u) + tube * n[2]!];
      row.push(b.vertex(p, n, [i / tubular, j / radial]));
    }
    grid.push(row);
  }
  for (let i = 0; i < tubular; i++) {
    for (let j = 0; j < radial; j++) b.quad(grid[i]![j]!, grid[i + 1]![j]!, grid[i + 1]![j + 1]!, grid[i]![j + 1]!);
  }
  return b.build('torus', meshName('torus', options), {
    radius,
    tube,
    radialSegments: radial,
    tubularSegments: tubular,
  });
}

/** Options of `plane`. */
export interface PlaneOptions extends GeneratorOptions {
  /** Extent along X; default 1. */
  width?: number;
  /** Extent along Y; default 1. */
  height?: number;
  /** Subdivisions along X; default 1. */
  widthSegments?: number;
  /** Subdivisions along Y; default 1. */
  heightSegments?: number;
}

/**
 * A rectangle in the XY plane facing +Z (like a wall or a screen; rotate it by
 * −π/2 about X for a floor facing +Y). u runs along +X, v along +Y. It is a `Facet`,
 * so it can be a planar mirror.
 */
export function plane(options: PlaneOptions = {}): Facet {
  const width = positiveNumber('plane', 'width', options.width ?? 1);
  const height = positiveNumber('plane', 'height', options.height ?? 1);
  const ws = segments('plane', 'widthSegments', options.widthSegments ?? 1, 1);
  const hs = segments('plane', 'heightSegments', options.heightSegments ?? 1, 1);
  reserveVertices('plane', 'widthSegments', ws, (ws + 1) * (hs + 1));
  const positions: number[] = [],
    normals: number[] = [],
    uvs: number[] = [],
    tangents: number[] = [],
    indices: number[] = [];
  for (let iy = 0; iy <= hs; iy++) {
    for (let ix = 0; ix <= ws; ix++) {
      positions.push((ix / ws - 0.5) * width, (iy / hs - 0.5) * height, 0);
      normals.push(0, 0, 1);
      uvs.push(ix / ws, iy / hs);
      tangents.push(1, 0, 0, 1);
    }
  }
  const at = (ix: number, iy: number): number => iy * (ws + 1) + ix;
  for (let iy = 0; iy < hs; iy++) {
    for (let ix = 0; ix < ws; ix++) {
      indices.push(at(ix, iy), at(ix + 1, iy), at(ix + 1, iy + 1), at(ix, iy), at(ix + 1, iy + 1), at(ix, iy + 1));
    }
  }
  return new Facet({ positions, normals, uvs, tangents, indices, name: meshName('plane', options) })[recordRecipe]({
    type: 'plane',
    options: { width, height, widthSegments: ws, heightSegments: hs },
  });
}
