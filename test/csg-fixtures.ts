/**
 * Shared scenes and the CPU reference for the CSG tests. The reference is this
 * project's own (test/reference had no CSG visibility function when these tests
 * were written): exact ray–triangle intersection over the very triangles the GPU
 * draws, and interval membership along the ray (front-to-back toggling of inside
 * flags) — a different method from the GPU's parity counting behind the surface.
 */
import { mat4, vec3, vec4 } from 'gl-matrix';
import type { GLDevice } from '../src/gl/device.js';
import type { Primitive, CSGOperation } from '../src/csg/primitive.js';
import { renderCSG, type CSGOptions, type CSGReport } from '../src/csg/render-csg.js';
import { shadeCSG } from '../src/csg/shading-pass.js';
import type { GpuProgram } from '../src/gl/program.js';

/** A closed triangle mesh in object space, counter-clockwise from outside. */
export interface Mesh { positions: Float32Array }

export function sphereMesh(segments = 32, rings = 16): Mesh {
  const p = (i: number, j: number): [number, number, number] => {
    const theta = (j / rings) * Math.PI;
    const phi = (i / segments) * 2 * Math.PI;
    return [Math.sin(theta) * Math.cos(phi), Math.cos(theta), -Math.sin(theta) * Math.sin(phi)];
  };
  const out: number[] = [];
  for (let j = 0; j < rings; j++) {
    for (let i = 0; i < segments; i++) {
      const a = p(i, j), b = p(i, j + 1), c = p(i + 1, j + 1), d = p(i + 1, j);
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
      const u = (a + 1) % 3, v = (a + 2) % 3;
      const corner = (cu: number, cv: number) => { const q = [0, 0, 0]; q[a] = s; q[u] = cu; q[v] = cv; return q; };
      const quad = s > 0 ? [corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)] : [corner(-1, -1), corner(-1, 1), corner(1, 1), corner(1, -1)];
      out.push(...quad[0]!, ...quad[1]!, ...quad[2]!, ...quad[0]!, ...quad[2]!, ...quad[3]!);
    }
  }
  return { positions: new Float32Array(out) };
}

/** Unit-radius cylinder along y from −1 to 1, with caps. */
export function cylinderMesh(segments = 32): Mesh {
  const out: number[] = [];
  const ring = (i: number): [number, number] => [Math.cos((i / segments) * 2 * Math.PI), -Math.sin((i / segments) * 2 * Math.PI)];
  for (let i = 0; i < segments; i++) {
    const [x0, z0] = ring(i), [x1, z1] = ring(i + 1);
    out.push(x0, -1, z0, x1, -1, z1, x1, 1, z1, x0, -1, z0, x1, 1, z1, x0, 1, z0);
    out.push(0, 1, 0, x0, 1, z0, x1, 1, z1);
    out.push(0, -1, 0, x1, -1, z1, x0, -1, z0);
  }
  return { positions: new Float32Array(out) };
}

/** A primitive of a test scene: mesh, model matrix, operation. */
export interface ScenePrimitive { name: string; mesh: Mesh; model: mat4; operation: CSGOperation; convexity?: number }

export function modelMatrix(translate: [number, number, number], scale: [number, number, number], rotate?: { axis: [number, number, number]; angle: number }): mat4 {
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
    { name: 'cylinder x', mesh: cylinder, model: modelMatrix([0, 0, 0], [0.5, 1.6, 0.5], { axis: [0, 0, 1], angle: Math.PI / 2 }), operation: 'subtraction' },
    { name: 'cylinder z', mesh: cylinder, model: modelMatrix([0, 0, 0], [0.5, 1.6, 0.5], { axis: [1, 0, 0], angle: Math.PI / 2 }), operation: 'subtraction' },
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
  const holes: ScenePrimitive[] = [[-0.6, -0.6], [0.6, -0.6], [-0.6, 0.6], [0.6, 0.6]].map(([x, y], i) => (
    { name: `hole ${i}`, mesh: sphere, model: modelMatrix([x!, y!, 0.4], [0.45, 0.45, 0.45]), operation: 'subtraction' }));
  return [{ name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.5]), operation: 'intersection' }, ...holes];
}

/** A slab minus a `columns` × `rows` grid of small low-poly spheres: more primitives than 8 stencil bits or 255 IDs of one byte. */
export function manyHolesScene(columns: number, rows: number): ScenePrimitive[] {
  const sphere = sphereMesh(8, 6);
  const holes: ScenePrimitive[] = [];
  for (let j = 0; j < rows; j++) {
    for (let i = 0; i < columns; i++) {
      const x = -1.2 + (2.4 * (i + 0.5)) / columns, y = -1.2 + (2.4 * (j + 0.5)) / rows;
      holes.push({ name: `hole ${i},${j}`, mesh: sphere, model: modelMatrix([x, y, 0.25], [0.05, 0.05, 0.05]), operation: 'subtraction' });
    }
  }
  return [{ name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.25]), operation: 'intersection' }, ...holes];
}

/** OpenCSG's "Grid2D": a slab minus a 5 × 5 grid of spheres that punch through it; neighbours overlap a little. */
export function grid2DScene(): ScenePrimitive[] {
  const sphere = sphereMesh(16, 10);
  const holes: ScenePrimitive[] = [];
  for (let j = 0; j < 5; j++) {
    for (let i = 0; i < 5; i++) {
      holes.push({ name: `hole ${i},${j}`, mesh: sphere, model: modelMatrix([-1 + 0.5 * i, -1 + 0.5 * j, 0], [0.3, 0.3, 0.3]), operation: 'subtraction' });
    }
  }
  return [{ name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.22]), operation: 'intersection' }, ...holes];
}

/**
 * A cube minus an m × m × m lattice of spheres on its corners, edges, faces and
 * inside: m = 3 is OpenCSG's "Grid3D" (27 spheres), m = 7 its "Cuberack" (343).
 * Neighbouring spheres overlap, so the holes open into each other.
 */
export function cubeLatticeScene(m: number): ScenePrimitive[] {
  const sphere = m > 3 ? sphereMesh(8, 6) : sphereMesh(16, 10);
  const spacing = 2 / (m - 1), radius = 0.6 * spacing;
  const holes: ScenePrimitive[] = [];
  for (let k = 0; k < m; k++) {
    for (let j = 0; j < m; j++) {
      for (let i = 0; i < m; i++) {
        holes.push({ name: `sphere ${i},${j},${k}`, mesh: sphere, model: modelMatrix([-1 + spacing * i, -1 + spacing * j, -1 + spacing * k], [radius, radius, radius]), operation: 'subtraction' });
      }
    }
  }
  return [{ name: 'cube', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1, 1, 1]), operation: 'intersection' }, ...holes];
}

/**
 * A pipe junction as a union of three partial products: tubes along x, y and z, each
 * an outer cylinder minus a longer inner one, so every tube is open at both ends and
 * the other tubes' walls show through the openings.
 */
export function pipeProducts(): ScenePrimitive[][] {
  const cylinder = cylinderMesh();
  const axes: { name: string; rotate?: { axis: [number, number, number]; angle: number } }[] = [
    { name: 'y' }, { name: 'x', rotate: { axis: [0, 0, 1], angle: Math.PI / 2 } }, { name: 'z', rotate: { axis: [1, 0, 0], angle: Math.PI / 2 } },
  ];
  return axes.map(({ name, rotate }, i) => {
    const length = 1.1 - 0.15 * i;
    return [
      { name: `tube ${name}`, mesh: cylinder, model: modelMatrix([0, 0, 0], [0.42, length, 0.42], rotate), operation: 'intersection' as const },
      { name: `bore ${name}`, mesh: cylinder, model: modelMatrix([0, 0, 0], [0.32, length + 0.2, 0.32], rotate), operation: 'subtraction' as const },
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
  const stacks = Math.ceil(n / depth), side = Math.ceil(Math.sqrt(stacks));
  const spacing = 2.4 / side, radius = 0.42 * spacing;
  const holes: ScenePrimitive[] = [];
  for (let s = 0; s < n; s++) {
    const stack = Math.floor(s / depth), layer = s % depth;
    const x = -1.2 + spacing * ((stack % side) + 0.5), y = -1.2 + spacing * (Math.floor(stack / side) + 0.5);
    // A chain into the slab: each sphere opens into the next one, as in chainScene.
    holes.push({ name: `hole ${s}`, mesh: sphere, model: modelMatrix([x, y, 0.3 - 0.8 * radius * layer], [radius, radius, radius]), operation: 'subtraction' });
  }
  return [{ name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.3]), operation: 'intersection' }, ...holes];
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
    rods.push({ name: `rod ${i}`, mesh: cylinder, model: modelMatrix([t / Math.SQRT2, t / Math.SQRT2, 0.3], [0.35 * spacing, 1.9, 0.35 * spacing], { axis: [0, 0, 1], angle: Math.PI / 4 }), operation: 'subtraction' });
  }
  return [{ name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.3, 1.3, 0.3]), operation: 'intersection' }, ...rods];
}

/**
 * The reference of a union of partial products: per pixel the nearest of the
 * products' surfaces (the union's visible surface is the nearest one of any product).
 * Primitive indices run through the products in order, so seams between products
 * count as edges for {@link compare}'s band.
 */
export function unionReference(products: readonly (readonly ScenePrimitive[])[], cam: Camera, width: number, height: number): ReferenceImage {
  const images = products.map((p) => referenceDepth(p, cam, width, height));
  const depth = new Float64Array(width * height).fill(NaN);
  const primitive = new Int32Array(width * height).fill(-1);
  let offset = 0;
  images.forEach((image, p) => {
    for (let i = 0; i < depth.length; i++) {
      const d = image.depth[i]!;
      if (!Number.isNaN(d) && !(d >= depth[i]!)) { depth[i] = d; primitive[i] = offset + image.primitive[i]!; }
    }
    offset += products[p]!.length + 1;
  });
  return { depth, primitive, width, height, ms: images.reduce((sum, image) => sum + image.ms, 0) };
}

/** Torus ∩ slab − sphere: a concave primitive (convexity 2) for layered Goldfeather. */
export function concaveScene(): ScenePrimitive[] {
  return [
    { name: 'torus', mesh: torusMesh(), model: modelMatrix([0, 0, 0], [1, 1, 1], { axis: [1, 0, 0], angle: 0.5 }), operation: 'intersection', convexity: 2 },
    { name: 'slab', mesh: cubeMesh(), model: modelMatrix([0, 0, 0], [1.5, 0.25, 1.5]), operation: 'intersection' },
    { name: 'sphere', mesh: sphereMesh(), model: modelMatrix([0.9, 0, 0.3], [0.45, 0.45, 0.45]), operation: 'subtraction' },
  ];
}

/** A perspective camera; `viewProjection` maps world to clip space. */
export interface Camera { eye: vec3; viewProjection: mat4; near: number; far: number }

export function camera(eye: [number, number, number], aspect: number, near = 1, far = 20, target: [number, number, number] = [0, 0, 0]): Camera {
  const view = mat4.lookAt(mat4.create(), eye, target, [0, 1, 0]);
  const proj = mat4.perspective(mat4.create(), Math.PI / 4, aspect, near, far);
  return { eye: vec3.fromValues(...eye), viewProjection: mat4.multiply(mat4.create(), proj, view), near, far };
}

/** Uploads the scene and wraps it as library primitives (positions only, attribute 0). */
export function gpuPrimitives(device: Pick<GLDevice, 'gl'>, scene: readonly ScenePrimitive[], cam: Camera): Primitive[] {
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
    return {
      operation: s.operation,
      convexity: s.convexity ?? 1,
      bounds: meshBounds(s.mesh),
      transform: new Float32Array(mat4.multiply(mat4.create(), cam.viewProjection, s.model)),
      draw: (g: WebGL2RenderingContext) => { g.bindVertexArray(vao); g.drawArrays(g.TRIANGLES, 0, count); },
    } satisfies Primitive;
  });
}

function meshBounds(mesh: Mesh): { min: [number, number, number]; max: [number, number, number] } {
  const min: [number, number, number] = [Infinity, Infinity, Infinity], max: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < mesh.positions.length; i++) {
    min[i % 3] = Math.min(min[i % 3]!, mesh.positions[i]!);
    max[i % 3] = Math.max(max[i % 3]!, mesh.positions[i]!);
  }
  return { min, max };
}

/** Per pixel (rows bottom to top, as GL): window depth of the product's visible surface, or NaN; and the primitive index seen. */
export interface ReferenceImage { depth: Float64Array; primitive: Int32Array; width: number; height: number; ms: number }

/**
 * Ray-casts the partial product through every pixel centre. Rays start at the near
 * plane, so a solid the near plane cuts shows its near-plane cap at depth 0.
 */
export function referenceDepth(scene: readonly ScenePrimitive[], cam: Camera, width: number, height: number): ReferenceImage {
  const start = performance.now();
  const worldTriangles = scene.map((s) => {
    const t = new Float64Array(s.mesh.positions.length);
    const v = vec3.create();
    for (let i = 0; i < t.length; i += 3) {
      vec3.transformMat4(v, [s.mesh.positions[i]!, s.mesh.positions[i + 1]!, s.mesh.positions[i + 2]!], s.model);
      t[i] = v[0]; t[i + 1] = v[1]; t[i + 2] = v[2];
    }
    return t;
  });
  // Bounding spheres let a ray skip primitives it cannot hit (scenes with hundreds of primitives).
  const spheres = worldTriangles.map((t) => {
    let cx = 0, cy = 0, cz = 0;
    const n = t.length / 3;
    for (let i = 0; i < t.length; i += 3) { cx += t[i]!; cy += t[i + 1]!; cz += t[i + 2]!; }
    cx /= n; cy /= n; cz /= n;
    let r2 = 0;
    for (let i = 0; i < t.length; i += 3) r2 = Math.max(r2, (t[i]! - cx) ** 2 + (t[i + 1]! - cy) ** 2 + (t[i + 2]! - cz) ** 2);
    return { c: [cx, cy, cz] as const, r2: r2 * (1 + 1e-9) };
  });
  const missesSphere = (prim: number, o: vec3, d: vec3) => {
    const { c, r2 } = spheres[prim]!;
    const ox = o[0] - c[0], oy = o[1] - c[1], oz = o[2] - c[2];
    const a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const b = ox * d[0] + oy * d[1] + oz * d[2];
    const cc = ox * ox + oy * oy + oz * oz - r2;
    return b * b - a * cc < 0;
  };
  const inv = mat4.invert(mat4.create(), cam.viewProjection)!;
  const depth = new Float64Array(width * height).fill(NaN);
  const primitive = new Int32Array(width * height).fill(-1);
  const unproject = (x: number, y: number, z: number) => {
    const p = vec4.transformMat4(vec4.create(), [x, y, z, 1], inv);
    return vec3.fromValues(p[0] / p[3], p[1] / p[3], p[2] / p[3]);
  };
  const hits: { t: number; prim: number }[] = [];
  for (let py = 0; py < height; py++) {
    for (let px = 0; px < width; px++) {
      const nx = ((px + 0.5) / width) * 2 - 1, ny = ((py + 0.5) / height) * 2 - 1;
      const origin = unproject(nx, ny, -1);
      const dir = vec3.sub(vec3.create(), unproject(nx, ny, 1), origin);
      hits.length = 0;
      worldTriangles.forEach((tris, prim) => { if (!missesSphere(prim, origin, dir)) intersectAll(tris, origin, dir, prim, hits); });
      hits.sort((a, b) => a.t - b.t);
      // Membership at the ray start: the near-plane point is inside a solid when its later hits are odd in number.
      const inside = scene.map((_, q) => hits.filter((h) => h.prim === q).length % 2 === 1);
      const member = () => scene.every((s, q) => (s.operation === 'intersection') === inside[q]);
      const i = py * width + px;
      if (member()) { depth[i] = 0; primitive[i] = scene.length; continue; }
      for (const h of hits) {
        inside[h.prim] = !inside[h.prim];
        if (member()) {
          const p = vec3.scaleAndAdd(vec3.create(), origin, dir, h.t);
          const clip = vec4.transformMat4(vec4.create(), [p[0], p[1], p[2], 1], cam.viewProjection);
          depth[i] = 0.5 * (clip[2] / clip[3]) + 0.5;
          primitive[i] = h.prim;
          break;
        }
      }
    }
  }
  return { depth, primitive, width, height, ms: performance.now() - start };
}

// Möller–Trumbore in float64; t is the ray parameter from the near plane (0) to the far plane (1).
function intersectAll(tris: Float64Array, o: vec3, d: vec3, prim: number, out: { t: number; prim: number }[]): void {
  for (let i = 0; i < tris.length; i += 9) {
    const ax = tris[i]!, ay = tris[i + 1]!, az = tris[i + 2]!;
    const e1x = tris[i + 3]! - ax, e1y = tris[i + 4]! - ay, e1z = tris[i + 5]! - az;
    const e2x = tris[i + 6]! - ax, e2y = tris[i + 7]! - ay, e2z = tris[i + 8]! - az;
    const px = d[1] * e2z - d[2] * e2y, py = d[2] * e2x - d[0] * e2z, pz = d[0] * e2y - d[1] * e2x;
    const det = e1x * px + e1y * py + e1z * pz;
    if (Math.abs(det) < 1e-14) continue;
    const invDet = 1 / det;
    const tx = o[0] - ax, ty = o[1] - ay, tz = o[2] - az;
    const u = (tx * px + ty * py + tz * pz) * invDet;
    if (u < 0 || u > 1) continue;
    const qx = ty * e1z - tz * e1y, qy = tz * e1x - tx * e1z, qz = tx * e1y - ty * e1x;
    const v = (d[0] * qx + d[1] * qy + d[2] * qz) * invDet;
    if (v < 0 || u + v > 1) continue;
    const t = (e2x * qx + e2y * qy + e2z * qz) * invDet;
    if (t >= 0 && t <= 1) out.push({ t, prim });
  }
}

/** Shading pass of the tests: writes the fragment's window depth as 24 bits in RGB, alpha 1. */
export const depthEncodingShaders = {
  vertex: `#version 300 es
layout(location = 0) in vec4 position;
uniform mat4 uTransform;
void main() { gl_Position = uTransform * vec4(position.xyz, 1.0); }`,
  fragment: `#version 300 es
precision highp float;
out vec4 fragColor;
void main() {
  uint d = uint(gl_FragCoord.z * 16777215.0 + 0.5);
  fragColor = vec4(float((d >> 16) & 255u), float((d >> 8) & 255u), float(d & 255u), 255.0) / 255.0;
}`,
};

/** Coverage and depth of a read-back depth-encoded image against the reference. */
export interface Comparison {
  /** Pixels whose coverage differs outside a 1-pixel band around reference edges, as a fraction of all pixels. */
  mismatch: number;
  mismatchPixels: number;
  /** Max and RMS window-depth error over pixels covered in both, outside the band. */
  maxDepthError: number;
  rmsDepthError: number;
  /**
   * Max depth error in pixels of the local depth slope (the error divided by the
   * largest depth step to a 4-neighbour in the reference): a rasteriser that snaps
   * vertices to a coarser subpixel grid errs by a fraction of a pixel, which at
   * grazing faces is a large depth error.
   */
  maxSlopeError: number;
  covered: number;
}

export function compare(pixels: Uint8Array, ref: ReferenceImage): Comparison {
  const { width, height } = ref;
  let mismatchPixels = 0, maxErr = 0, sumSq = 0, n = 0, covered = 0, maxSlopeError = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const i = y * width + x;
      const refCovered = !Number.isNaN(ref.depth[i]!);
      if (refCovered) covered++;
      // The band: any neighbour seeing a different primitive (silhouettes and CSG seams).
      let band = false;
      for (let dy = -1; dy <= 1 && !band; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
          if (ref.primitive[yy * width + xx] !== ref.primitive[i]) { band = true; break; }
        }
      }
      if (band) continue;
      const gpuCovered = pixels[i * 4 + 3]! > 0;
      if (gpuCovered !== refCovered) { mismatchPixels++; continue; }
      if (!gpuCovered) continue;
      const d = ((pixels[i * 4]! << 16) | (pixels[i * 4 + 1]! << 8) | pixels[i * 4 + 2]!) / 16777215;
      const err = Math.abs(d - ref.depth[i]!);
      maxErr = Math.max(maxErr, err);
      let slope = 0;
      for (const [dx, dy] of [[1, 0], [-1, 0], [0, 1], [0, -1]] as const) {
        const xx = x + dx, yy = y + dy;
        if (xx >= 0 && yy >= 0 && xx < width && yy < height) slope = Math.max(slope, Math.abs(ref.depth[yy * width + xx]! - ref.depth[i]!));
      }
      // Flat regions (slope below the 24-bit quantum) count in quanta instead.
      maxSlopeError = Math.max(maxSlopeError, err / Math.max(slope, 2 ** -24));
      sumSq += err * err;
      n++;
    }
  }
  return { mismatch: mismatchPixels / (width * height), mismatchPixels, maxDepthError: maxErr, rmsDepthError: Math.sqrt(sumSq / Math.max(1, n)), maxSlopeError, covered };
}

/** Torus about the y axis: ring radius 1, tube radius `tube`; convexity 2 (a ray meets up to 2 front faces). */
export function torusMesh(tube = 0.35, segments = 48, sides = 24): Mesh {
  const out: number[] = [];
  const p = (i: number, j: number): [number, number, number] => {
    const u = (i / segments) * 2 * Math.PI, v = (j / sides) * 2 * Math.PI;
    const r = 1 + tube * Math.cos(v);
    return [r * Math.cos(u), tube * Math.sin(v), -r * Math.sin(u)];
  };
  for (let i = 0; i < segments; i++) {
    for (let j = 0; j < sides; j++) {
      const a = p(i, j), b = p(i + 1, j), c = p(i + 1, j + 1), d = p(i, j + 1);
      out.push(...a, ...b, ...c, ...a, ...c, ...d);
    }
  }
  return { positions: new Float32Array(out) };
}

/**
 * Clears colour and depth, runs renderCSG, then the EQUAL shading pass writing each
 * fragment's depth as colour; returns the read-back, the time of renderCSG alone
 * (finished) and its report.
 */
export function renderProduct(device: GLDevice, depthProgram: GpuProgram, primitives: readonly Primitive[], options: CSGOptions, prepare?: () => void): { pixels: Uint8Array; ms: number; report: CSGReport } {
  const { pixels, ms, reports } = renderUnion(device, depthProgram, [primitives], options, prepare);
  return { pixels, ms, report: reports[0]! };
}

/**
 * {@link renderProduct} for a union: one renderCSG call per partial product into the
 * same depth buffer (each honours the depth of the ones before), one shading pass
 * over all primitives.
 */
export function renderUnion(device: GLDevice, depthProgram: GpuProgram, products: readonly (readonly Primitive[])[], options: CSGOptions, prepare?: () => void): { pixels: Uint8Array; ms: number; reports: CSGReport[] } {
  const { gl } = device;
  gl.clearColor(0, 0, 0, 0);
  gl.clearDepth(1);
  device.state.push({ depth: { write: true }, colorMask: [true, true, true, true], stencil: { writeMask: 0xff } });
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
  device.state.pop();
  prepare?.();
  const start = performance.now();
  const reports = products.map((primitives) => renderCSG(device, primitives, options));
  gl.finish();
  const ms = performance.now() - start;
  shadeCSG(device, () => {
    depthProgram.use();
    for (const p of products.flat()) { depthProgram.set({ uTransform: p.transform }); p.draw(gl); }
  });
  return { pixels: device.readPixels(), ms, reports };
}
