/**
 * The CSG tests' scenes, shared by the headless-gl tests, the Chromium page
 * (test/csg-browser-page.ts) and the benchmark: meshes, the OpenCSG example scenes,
 * the cameras they are looked at with, and their upload as library primitives.
 * Browser-safe; the CPU reference is in test/csg-reference.ts, the render-and-read
 * procedure in test/csg-harness.ts.
 */
import { mat4 } from 'gl-matrix';
import type { CSGOptions } from '../src/csg/render-csg.js';
import type { Primitive, CSGOperation } from '../src/csg/primitive.js';
import { PerspectiveCamera } from '../src/scene/camera.js';

/** A closed triangle mesh in object space, counter-clockwise from outside. */
export interface Mesh {
  positions: Float32Array;
}

export function sphereMesh(segments = 32, rings = 16): Mesh {
  const p = (i: number, j: number): [number, number, number] => {
    const theta = (j / rings) * Math.PI;
    const phi = (i / segments) * 2 * Math.PI;
    return [Math.sin(theta) * Math.cos(phi), Math.cos(theta), -Math.sin(theta) * Math.sin(phi)];
  };
  const out: number[] = [];
  for (let j = 0; j < rings; j++) {
    for (let i = 0; i < segments; i++) {
      const a = p(i, j),
        b = p(i, j + 1),
        c = p(i + 1, j + 1),
        d = p(i + 1, j);
      if (j > 0) out.push(...a, ...b, ...d);
      if (j < rings - 1) out.push(...b, ...c, ...d);
    }
  }
  return { positions: new Float32Array(out) };
}

export function cubeMesh(): Mesh {
  const out: number[] = [];
  // Each face: axis a, sign s; corners ordered counter-clockwise seen from outside.
  for (let a = 0; a < 3; a++) {
    for (const s of [1, -1]) {
      const u = (a + 1) % 3,
        v = (a + 2) % 3;
      const corner = (cu: number, cv: number) => {
        const q = [0, 0, 0];
        q[a] = s;
        q[u] = cu;
        q[v] = cv;
        return q;
      };
      const quad =
        s > 0
          ? [corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)]
          : [corner(-1, -1), corner(-1, 1), corner(1, 1), corner(1, -1)];
      out.push(...quad[0]!, ...quad[1]!, ...quad[2]!, ...quad[0]!, ...quad[2]!, ...quad[3]!);
    }
  }
  return { positions: new Float32Array(out) };
}

/** Unit-radius cylinder along y from −1 to 1, with caps. */
export function cylinderMesh(segments = 32): Mesh {
  const out: number[] = [];
  const ring = (i: number): [number, number] => [
    Math.cos((i / segments) * 2 * Math.PI),
    -Math.sin((i / segments) * 2 * Math.PI),
  ];
  for (let i = 0; i < segments; i++) {
    const [x0, z0] = ring(i),
      [x1, z1] = ring(i + 1);
    out.push(x0, -1, z0, x1, -1, z1, x1, 1, z1, x0, -1, z0, x1, 1, z1, x0, 1, z0);
    out.push(0, 1, 0, x0, 1, z0, x1, 1, z1);
    out.push(0, -1, 0, x1, -1, z1, x0, -1, z0);
  }
  return { positions: new Float32Array(out) };
}

/** A primitive of a test scene: mesh, model matrix, operation. */
export interface ScenePrimitive {
  name: string;
  mesh: Mesh;
  model: mat4;
  operation: CSGOperation;
  convexity?: number;
}

/** A scene sent as data (OpenCSG's exact scenes, read from files in Node) to a browser page, seen by one fixed camera. */
export interface DataScene {
  /** Names the scene and its view in logs and the reference cache. */
  readonly name: string;
  readonly products: readonly (readonly {
    readonly name: string;
    /** The mesh's float32 positions, base64. */
    readonly positions: string;
    readonly model: readonly number[];
    readonly operation: CSGOperation;
    readonly convexity: number;
  }[])[];
  readonly viewProjection: readonly number[];
  /** The camera's near plane cuts primitives (the Node side checks for native clamping). */
  readonly nearCut?: boolean;
}

/** The scene primitives of a data scene (its meshes decoded once per product list). */
export function dataScenePrimitives(data: DataScene): ScenePrimitive[][] {
  const meshes = new Map<string, { positions: Float32Array }>();
  const mesh = (base64: string) => {
    let m = meshes.get(base64);
    if (!m) {
      const bytes = Uint8Array.from(atob(base64), (ch) => ch.charCodeAt(0));
      meshes.set(base64, (m = { positions: new Float32Array(bytes.buffer) }));
    }
    return m;
  };
  return data.products.map((product) =>
    product.map((p) => ({
      name: p.name,
      mesh: mesh(p.positions),
      model: new Float32Array(p.model),
      operation: p.operation,
      convexity: p.convexity,
    })),
  );
}

export function modelMatrix(
  translate: [number, number, number],
  scale: [number, number, number],
  rotate?: { axis: [number, number, number]; angle: number },
): mat4 {
  const m = mat4.create();
  mat4.translate(m, m, translate);
  if (rotate) mat4.rotate(m, m, rotate.angle, rotate.axis);
  mat4.scale(m, m, scale);
  return m;
}

/** OpenCSG's "basic" scene: two spheres intersected, minus an ellipsoid. */
export function basicScene(): ScenePrimitive[] {
  const sphere = sphereMesh();
  return [
    { name: 'sphere A', mesh: sphere, model: modelMatrix([-0.35, 0, 0], [1, 1, 1]), operation: 'intersection' },
    { name: 'sphere B', mesh: sphere, model: modelMatrix([0.35, 0, 0], [1, 1, 1]), operation: 'intersection' },
    { name: 'ellipsoid', mesh: sphere, model: modelMatrix([0, 0.2, 0.3], [0.35, 1.4, 0.5]), operation: 'subtraction' },
  ];
}

/** The "widget": sphere ∩ cube − three cylinders along x, y and z. */
export function widgetScene(): ScenePrimitive[] {
  const cylinder = cylinderMesh();
  return [
    { name: 'sphere', mesh: sphereMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 1.3]), operation: 'intersection' },
    { name: 'cube', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1, 1, 1]), operation: 'intersection' },
    { name: 'cylinder y', mesh: cylinder, model: modelMatrix([0, 0, 0], [0.5, 1.6, 0.5]), operation: 'subtraction' },
    {
      name: 'cylinder x',
      mesh: cylinder,
      model: modelMatrix([0, 0, 0], [0.5, 1.6, 0.5], { axis: [0, 0, 1], angle: Math.PI / 2 }),
      operation: 'subtraction',
    },
    {
      name: 'cylinder z',
      mesh: cylinder,
      model: modelMatrix([0, 0, 0], [0.5, 1.6, 0.5], { axis: [1, 0, 0], angle: Math.PI / 2 }),
      operation: 'subtraction',
    },
  ];
}

/** A slab minus three spheres in a row along z: each hole opens into the next (a subtraction chain of length 3). View it from +z. */
export function chainScene(): ScenePrimitive[] {
  const sphere = sphereMesh();
  return [
    { name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.2, 1.2, 1.6]), operation: 'intersection' },
    { name: 's3', mesh: sphere, model: modelMatrix([0.1, 0, -0.9], [0.55, 0.55, 0.55]), operation: 'subtraction' },
    { name: 's2', mesh: sphere, model: modelMatrix([0.05, 0, 0], [0.6, 0.6, 0.6]), operation: 'subtraction' },
    { name: 's1', mesh: sphere, model: modelMatrix([0, 0, 1.0], [0.65, 0.65, 0.65]), operation: 'subtraction' },
  ];
}

/** A slab minus a 2×2 grid of spheres that do not overlap on screen from +z: depth complexity 1 of the subtracted primitives. */
export function gridScene(): ScenePrimitive[] {
  const sphere = sphereMesh();
  const holes: ScenePrimitive[] = [
    [-0.6, -0.6],
    [0.6, -0.6],
    [-0.6, 0.6],
    [0.6, 0.6],
  ].map(([x, y], i) => ({
    name: `hole ${i}`,
    mesh: sphere,
    model: modelMatrix([x!, y!, 0.4], [0.45, 0.45, 0.45]),
    operation: 'subtraction',
  }));
  return [
    { name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.5]), operation: 'intersection' },
    ...holes,
  ];
}

/** A slab minus a `columns` × `rows` grid of small low-poly spheres: more primitives than 8 stencil bits or 255 IDs of one byte. */
export function manyHolesScene(columns: number, rows: number): ScenePrimitive[] {
  const sphere = sphereMesh(8, 6);
  const holes: ScenePrimitive[] = [];
  for (let j = 0; j < rows; j++) {
    for (let i = 0; i < columns; i++) {
      const x = -1.2 + (2.4 * (i + 0.5)) / columns,
        y = -1.2 + (2.4 * (j + 0.5)) / rows;
      holes.push({
        name: `hole ${i},${j}`,
        mesh: sphere,
        model: modelMatrix([x, y, 0.25], [0.05, 0.05, 0.05]),
        operation: 'subtraction',
      });
    }
  }
  return [
    { name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.25]), operation: 'intersection' },
    ...holes,
  ];
}

/** OpenCSG's "Grid2D": a slab minus a 5 × 5 grid of spheres that punch through it; neighbours overlap a little. */
export function grid2DScene(): ScenePrimitive[] {
  const sphere = sphereMesh(16, 10);
  const holes: ScenePrimitive[] = [];
  for (let j = 0; j < 5; j++) {
    for (let i = 0; i < 5; i++) {
      holes.push({
        name: `hole ${i},${j}`,
        mesh: sphere,
        model: modelMatrix([-1 + 0.5 * i, -1 + 0.5 * j, 0], [0.3, 0.3, 0.3]),
        operation: 'subtraction',
      });
    }
  }
  return [
    { name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.22]), operation: 'intersection' },
    ...holes,
  ];
}

/**
 * A cube minus an m × m × m lattice of spheres on its corners, edges, faces and
 * inside: m = 3 is OpenCSG's "Grid3D" (27 spheres), m = 7 its "Cuberack" (343).
 * Neighbouring spheres overlap, so the holes open into each other.
 */
export function cubeLatticeScene(m: number): ScenePrimitive[] {
  const sphere = m > 3 ? sphereMesh(8, 6) : sphereMesh(16, 10);
  const spacing = 2 / (m - 1),
    radius = 0.6 * spacing;
  const holes: ScenePrimitive[] = [];
  for (let k = 0; k < m; k++) {
    for (let j = 0; j < m; j++) {
      for (let i = 0; i < m; i++) {
        holes.push({
          name: `sphere ${i},${j},${k}`,
          mesh: sphere,
          model: modelMatrix([-1 + spacing * i, -1 + spacing * j, -1 + spacing * k], [radius, radius, radius]),
          operation: 'subtraction',
        });
      }
    }
  }
  return [
    { name: 'cube', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1, 1, 1]), operation: 'intersection' },
    ...holes,
  ];
}

/**
 * A pipe junction as a union of three partial products: tubes along x, y and z, each
 * an outer cylinder minus a longer inner one, so every tube is open at both ends and
 * the other tubes' walls show through the openings.
 */
export function pipeProducts(): ScenePrimitive[][] {
  const cylinder = cylinderMesh();
  const axes: { name: string; rotate?: { axis: [number, number, number]; angle: number } }[] = [
    { name: 'y' },
    { name: 'x', rotate: { axis: [0, 0, 1], angle: Math.PI / 2 } },
    { name: 'z', rotate: { axis: [1, 0, 0], angle: Math.PI / 2 } },
  ];
  return axes.map(({ name, rotate }, i) => {
    const length = 1.1 - 0.15 * i;
    return [
      {
        name: `tube ${name}`,
        mesh: cylinder,
        model: modelMatrix([0, 0, 0], [0.42, length, 0.42], rotate),
        operation: 'intersection' as const,
      },
      {
        name: `bore ${name}`,
        mesh: cylinder,
        model: modelMatrix([0, 0, 0], [0.32, length + 0.2, 0.32], rotate),
        operation: 'subtraction' as const,
      },
    ];
  });
}

/**
 * A slab minus n spheres in `depth`-deep stacks along z, the stacks on a square grid
 * seen from +z: n grows the primitive count at a fixed depth complexity, `depth` the
 * depth complexity at a fixed n (for the scaling benchmark).
 */
export function stackedHolesScene(n: number, depth: number): ScenePrimitive[] {
  const sphere = sphereMesh(12, 8);
  const stacks = Math.ceil(n / depth),
    side = Math.ceil(Math.sqrt(stacks));
  const spacing = 2.4 / side,
    radius = 0.42 * spacing;
  const holes: ScenePrimitive[] = [];
  for (let s = 0; s < n; s++) {
    const stack = Math.floor(s / depth),
      layer = s % depth;
    const x = -1.2 + spacing * ((stack % side) + 0.5),
      y = -1.2 + spacing * (Math.floor(stack / side) + 0.5);
    // A chain into the slab: each sphere opens into the next one, as in chainScene.
    holes.push({
      name: `hole ${s}`,
      mesh: sphere,
      model: modelMatrix([x, y, 0.3 - 0.8 * radius * layer], [radius, radius, radius]),
      operation: 'subtraction',
    });
  }
  return [
    { name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.3]), operation: 'intersection' },
    ...holes,
  ];
}

/**
 * A slab minus n parallel diagonal rods grooving its front face: the rods never
 * overlap on screen (depth complexity 1), but every rod's screen bounding box covers
 * most of the others', so bounding-box culling cannot spare per-primitive Goldfeather
 * its O(n²) parity draws (for the scaling benchmark).
 */
export function groovesScene(n: number): ScenePrimitive[] {
  const cylinder = cylinderMesh(12);
  const spacing = 3.2 / n;
  const rods: ScenePrimitive[] = [];
  for (let i = 0; i < n; i++) {
    // Offsets across the rods' direction (−1, 1, 0)/√2, i.e. along (1, 1, 0)/√2.
    const t = -1.6 + spacing * (i + 0.5);
    rods.push({
      name: `rod ${i}`,
      mesh: cylinder,
      model: modelMatrix([t / Math.SQRT2, t / Math.SQRT2, 0.3], [0.35 * spacing, 1.9, 0.35 * spacing], {
        axis: [0, 0, 1],
        angle: Math.PI / 4,
      }),
      operation: 'subtraction',
    });
  }
  return [
    { name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.3]), operation: 'intersection' },
    ...rods,
  ];
}

/** Torus ∩ slab − sphere: a concave primitive (convexity 2) for layered Goldfeather. */
export function concaveScene(): ScenePrimitive[] {
  return [
    {
      name: 'torus',
      mesh: torusMesh(),
      model: modelMatrix([0, 0, 0], [1, 1, 1], { axis: [1, 0, 0], angle: 0.5 }),
      operation: 'intersection',
      convexity: 2,
    },
    { name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.5, 0.25, 1.5]), operation: 'intersection' },
    {
      name: 'sphere',
      mesh: sphereMesh(),
      model: modelMatrix([0.9, 0, 0.3], [0.45, 0.45, 0.45]),
      operation: 'subtraction',
    },
  ];
}

/** Torus about the y axis: ring radius 1, tube radius `tube`; convexity 2 (a ray meets up to 2 front faces). */
export function torusMesh(tube = 0.35, segments = 48, sides = 24): Mesh {
  const out: number[] = [];
  const p = (i: number, j: number): [number, number, number] => {
    const u = (i / segments) * 2 * Math.PI,
      v = (j / sides) * 2 * Math.PI;
    const r = 1 + tube * Math.cos(v);
    return [r * Math.cos(u), tube * Math.sin(v), -r * Math.sin(u)];
  };
  for (let i = 0; i < segments; i++) {
    for (let j = 0; j < sides; j++) {
      const a = p(i, j),
        b = p(i + 1, j),
        c = p(i + 1, j + 1),
        d = p(i, j + 1);
      out.push(...a, ...b, ...c, ...a, ...c, ...d);
    }
  }
  return { positions: new Float32Array(out) };
}

/** A perspective camera of a square viewport: the scene-graph camera the reference traces with, and its float64 view-projection. */
export interface Camera {
  readonly view: PerspectiveCamera;
  readonly viewProjection: Float64Array;
  readonly near: number;
  readonly far: number;
}

/** Looks from `eye` at `target`, 45° vertical field of view, square viewport. */
export function camera(
  eye: [number, number, number],
  near = 1,
  far = 20,
  target: [number, number, number] = [0, 0, 0],
): Camera {
  const view = new PerspectiveCamera({ position: eye, target, near, far, fovY: Math.PI / 4 });
  const viewProjection = mat4.multiply(
    new Float64Array(16),
    view.projectionMatrix(1),
    view.viewMatrix(),
  ) as Float64Array;
  return { view, viewProjection, near, far };
}

/** `cam` with its eye turned by `angle` radians about the vertical through its target (a moving view, frame by frame). */
export function turned(cam: Camera, angle: number): Camera {
  const [ex, ey, ez] = cam.view.position,
    [tx, ty, tz] = cam.view.target;
  const c = Math.cos(angle),
    s = Math.sin(angle),
    dx = ex - tx,
    dz = ez - tz;
  return camera([tx + c * dx + s * dz, ey, tz - s * dx + c * dz], cam.near, cam.far, [tx, ty, tz]);
}

/** The views the tests and the benchmark look at the scenes with. */
export const views = {
  /** Three-quarter view of the unit-sized scenes. */
  overview: () => camera([2.2, 1.8, 3.6]),
  /** Straight at the slab scenes' front face. */
  front: () => camera([0.3, 0.4, 6], 2, 12),
  grid2d: () => camera([1.2, 1.6, 3.8]),
  concave: () => camera([0.5, 2.6, 3.4]),
  /** The near plane slices the widget: a sizeable cap, bore walls grazing the near plane. */
  nearCut: () => camera([0.4, 0.3, 3.2], 2.3, 10),
  /** Inside the widget's sphere and its subtracted y cylinder, looking down the hole. */
  inside: () => camera([0.05, 0.02, 1.2], 0.05, 10, [0.3, 0.2, 0]),
};

/** One scene of the comparisons: a union of partial products and the view. */
export interface CSGCase {
  readonly products: () => ScenePrimitive[][];
  readonly camera: () => Camera;
  /** Some primitive has convexity > 1: SCS cannot render it. */
  readonly concave?: boolean;
  /** The view cuts primitives with the near plane. */
  readonly nearCut?: boolean;
}

/** A name of {@link opencsgCases}. */
export type OpenCSGCaseName = 'basic' | 'widget' | 'grid2d' | 'grid3d' | 'cuberack' | 'pipe' | 'concave' | 'near cut';

/** OpenCSG's example scenes (issue 8's list) plus the near-plane cut, by name. */
export const opencsgCases: Readonly<Record<OpenCSGCaseName, CSGCase>> = {
  basic: { products: () => [basicScene()], camera: views.overview },
  widget: { products: () => [widgetScene()], camera: views.overview },
  grid2d: { products: () => [grid2DScene()], camera: views.grid2d },
  grid3d: { products: () => [cubeLatticeScene(3)], camera: views.overview },
  cuberack: { products: () => [cubeLatticeScene(7)], camera: views.overview },
  pipe: { products: pipeProducts, camera: views.overview },
  concave: { products: () => [concaveScene()], camera: views.concave, concave: true },
  'near cut': { products: () => [widgetScene()], camera: views.nearCut, nearCut: true },
};

/** One setting of renderCSG, as tables and test names call it. */
export interface CSGSetting {
  readonly label: string;
  readonly options: CSGOptions;
}

/**
 * Every algorithm × variant × depth-complexity setting the comparisons run: per-primitive
 * Goldfeather (which uses no depth complexity), layered Goldfeather and SCS with each
 * strategy, and `auto` without and with stencil counting.
 */
export const csgSettings: readonly CSGSetting[] = [
  { label: 'GF', options: { algorithm: 'goldfeather', goldfeatherVariant: 'per-primitive' } },
  { label: 'GF layered', options: { algorithm: 'goldfeather', goldfeatherVariant: 'layered' } },
  {
    label: 'GF layered+stencil',
    options: { algorithm: 'goldfeather', goldfeatherVariant: 'layered', depthComplexity: 'stencil' },
  },
  {
    label: 'GF layered+OQ',
    options: { algorithm: 'goldfeather', goldfeatherVariant: 'layered', depthComplexity: 'occlusion-query' },
  },
  { label: 'SCS', options: { algorithm: 'scs' } },
  { label: 'SCS+stencil', options: { algorithm: 'scs', depthComplexity: 'stencil' } },
  { label: 'SCS+OQ', options: { algorithm: 'scs', depthComplexity: 'occlusion-query' } },
  { label: 'auto', options: { algorithm: 'auto' } },
  { label: 'auto+stencil', options: { algorithm: 'auto', depthComplexity: 'stencil' } },
];

/** Viewport side of the scene × setting matrix: Cuberack's 344 primitives are drawn up to ~40 000 times in some settings, so it runs smaller. */
export const matrixSize = (scene: OpenCSGCaseName): number => (scene === 'cuberack' ? 128 : 160);

/** Whether `s` can render `c` at all: SCS and per-primitive Goldfeather need convex primitives. */
export function settingApplies(c: CSGCase, s: CSGSetting): boolean {
  return !c.concave || (s.options.algorithm !== 'scs' && s.options.goldfeatherVariant !== 'per-primitive');
}

const uploads = new WeakMap<Primitive, { vao: WebGLVertexArrayObject; buffer: WebGLBuffer }>();

/** Ids of the fixtures' meshes: their geometry keys (a fixture mesh is never edited in place, so its identity names its triangles). */
const meshIds = new WeakMap<Mesh, number>();
let meshCount = 0;

/** The {@link Primitive.geometryKey} of `mesh`. */
export function fixtureGeometryKey(mesh: Mesh): string {
  let id = meshIds.get(mesh);
  if (id === undefined) meshIds.set(mesh, (id = ++meshCount));
  return `fixture mesh ${id}`;
}

/** Uploads the scene and wraps it as library primitives (positions only, attribute 0). */

export function gpuPrimitives(
  device: { readonly gl: WebGL2RenderingContext },
  scene: readonly ScenePrimitive[],
  cam: Pick<Camera, 'viewProjection'>,
): Primitive[] {
  const { gl } = device;
  return scene.map((s) => {
    const vao = gl.createVertexArray()!;
    const buffer = gl.createBuffer()!;
    gl.bindVertexArray(vao);
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.bufferData(gl.ARRAY_BUFFER, s.mesh.positions, gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    gl.bindVertexArray(null);
    gl.bindBuffer(gl.ARRAY_BUFFER, null);
    const count = s.mesh.positions.length / 3;
    const primitive = {
      operation: s.operation,
      convexity: s.convexity ?? 1,
      bounds: meshBounds(s.mesh),
      geometryKey: fixtureGeometryKey(s.mesh),
      transform: new Float32Array(mat4.multiply(new Float64Array(16), cam.viewProjection, s.model)),
      draw: (g: WebGL2RenderingContext) => {
        g.bindVertexArray(vao);
        g.drawArrays(g.TRIANGLES, 0, count);
      },
    } satisfies Primitive;
    uploads.set(primitive, { vao, buffer });
    return primitive;
  });
}

/** Frees what {@link gpuPrimitives} uploaded. */
export function releasePrimitives(gl: WebGL2RenderingContext, primitives: readonly Primitive[]): void {
  for (const p of primitives) {
    const u = uploads.get(p);
    if (!u) continue;
    gl.deleteVertexArray(u.vao);
    gl.deleteBuffer(u.buffer);
    uploads.delete(p);
  }
}

function meshBounds(mesh: Mesh): { min: [number, number, number]; max: [number, number, number] } {
  const min: [number, number, number] = [Infinity, Infinity, Infinity],
    max: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < mesh.positions.length; i++) {
    min[i % 3] = Math.min(min[i % 3]!, mesh.positions[i]!);
    max[i % 3] = Math.max(max[i % 3]!, mesh.positions[i]!);
  }
  return { min, max };
}
