/**
 * The scene description flattened to world-space triangles for the reference ray
 * tracer (DESIGN §5). It walks the graph itself, independently of the Engine, so a
 * traversal bug there cannot hide here: group children in order, a Transform or
 * Material affects the siblings after it inside its group (§6.1), a Switch visits
 * its active child, a shape's own attributes apply to it alone, and a shared
 * subgraph yields one instance per path. Instances are numbered 0, 1, 2, … in
 * depth-first order: the contract with the GL id pass.
 */
import { mat4 } from 'gl-matrix';
import { Group } from '../../src/scene/group.js';
import { Material } from '../../src/scene/material.js';
import type { SceneNode } from '../../src/scene/node.js';
import { Shape } from '../../src/scene/shape.js';
import { Switch } from '../../src/scene/switch.js';
import { Transform } from '../../src/scene/transform.js';

/** One place where a shape is reached. */
export interface ReferenceInstance {
  /** Depth-first number of this instance. */
  readonly id: number;
  readonly shape: Shape;
  /** Object to world, column-major, float64. */
  readonly worldMatrix: Float64Array;
  /** Whether back faces are seen (the renderer culls them otherwise). */
  readonly doubleSided: boolean;
  /** Nodes from the root to the shape. */
  readonly path: readonly SceneNode[];
  /** Index of the instance's first triangle in {@link SceneTriangles}. */
  readonly firstTriangle: number;
  readonly triangleCount: number;
}

/** Every instance's triangles in world space, as float64 arrays. */
export interface SceneTriangles {
  readonly instances: readonly ReferenceInstance[];
  /** 9 numbers per triangle; counter-clockwise seen from the front, also under mirroring transforms. */
  readonly positions: Float64Array;
  /** 9 numbers per triangle: world shading normals at the corners (the face normal where the mesh has none). */
  readonly cornerNormals: Float64Array;
  /** 3 numbers per triangle: unit geometric normal on the front side (0 for zero-area triangles). */
  readonly faceNormals: Float64Array;
  /** The instance each triangle belongs to. */
  readonly instanceOf: Int32Array;
}

interface State {
  readonly world: Float64Array;
  readonly material: Material | undefined;
}

/** Flattens the graph below `root`. */
export function collectSceneTriangles(root: SceneNode): SceneTriangles {
  const reached: { shape: Shape; state: State; path: SceneNode[] }[] = [];
  const visit = (node: SceneNode, state: State, path: SceneNode[]): State => {
    const here = [...path, node];
    if (node instanceof Switch) {
      const child = node.activeChild;
      if (child) visit(child, state, here);
      return state;
    }
    if (node instanceof Group) {
      let inner = state;
      for (const child of node.children) inner = visit(child, inner, here);
      return state;
    }
    if (node instanceof Transform) {
      return { ...state, world: mat4.multiply(new Float64Array(16), state.world, node.matrix) as Float64Array };
    }
    if (node instanceof Material) return { ...state, material: node };
    if (node instanceof Shape) {
      let local = state;
      for (const attribute of node.attributes) if (attribute instanceof Material) local = { ...local, material: attribute };
      reached.push({ shape: node, state: local, path: here });
    }
    return state;
  };
  visit(root, { world: mat4.identity(new Float64Array(16)) as Float64Array, material: undefined }, []);

  const total = reached.reduce((n, r) => n + r.shape.geometry.triangleCount, 0);
  const positions = new Float64Array(total * 9);
  const cornerNormals = new Float64Array(total * 9);
  const faceNormals = new Float64Array(total * 3);
  const instanceOf = new Int32Array(total);
  const instances: ReferenceInstance[] = [];
  let triangle = 0;
  reached.forEach(({ shape, state, path }, id) => {
    const mesh = shape.geometry;
    const m = state.world;
    const normalMatrix = normalTransform(m);
    // A mirroring transform turns counter-clockwise into clockwise; swapping two
    // corners keeps "counter-clockwise = front" in world space, as the renderer's
    // frontFace switch does.
    const mirrored = mat4.determinant(m) < 0;
    const p = mesh.positions, n = mesh.normals;
    instances.push({
      id, shape, worldMatrix: m, doubleSided: state.material?.doubleSided ?? false, path,
      firstTriangle: triangle, triangleCount: mesh.triangleCount,
    });
    for (let t = 0; t < mesh.triangleCount; t++, triangle++) {
      instanceOf[triangle] = id;
      const corners = mirrored ? [0, 2, 1] : [0, 1, 2];
      corners.forEach((corner, k) => {
        const v = mesh.vertexIndex(t * 3 + corner);
        const x = p[v * 3]!, y = p[v * 3 + 1]!, z = p[v * 3 + 2]!;
        const o = triangle * 9 + k * 3;
        positions[o] = m[0]! * x + m[4]! * y + m[8]! * z + m[12]!;
        positions[o + 1] = m[1]! * x + m[5]! * y + m[9]! * z + m[13]!;
        positions[o + 2] = m[2]! * x + m[6]! * y + m[10]! * z + m[14]!;
        if (n) {
          const a = n[v * 3]!, b = n[v * 3 + 1]!, c = n[v * 3 + 2]!;
          const w = normalMatrix;
          setUnit(cornerNormals, o, w[0]! * a + w[3]! * b + w[6]! * c, w[1]! * a + w[4]! * b + w[7]! * c, w[2]! * a + w[5]! * b + w[8]! * c);
        }
      });
      const o = triangle * 9;
      const e1 = [positions[o + 3]! - positions[o]!, positions[o + 4]! - positions[o + 1]!, positions[o + 5]! - positions[o + 2]!];
      const e2 = [positions[o + 6]! - positions[o]!, positions[o + 7]! - positions[o + 1]!, positions[o + 8]! - positions[o + 2]!];
      setUnit(faceNormals, triangle * 3,
        e1[1]! * e2[2]! - e1[2]! * e2[1]!, e1[2]! * e2[0]! - e1[0]! * e2[2]!, e1[0]! * e2[1]! - e1[1]! * e2[0]!);
      if (!n) for (let k = 0; k < 3; k++) cornerNormals.set(faceNormals.subarray(triangle * 3, triangle * 3 + 3), o + k * 3);
    }
  });
  return { instances, positions, cornerNormals, faceNormals, instanceOf };
}

/** Cofactors of the upper 3×3 signed by its determinant: the inverse transpose up to a positive scale, defined when singular. */
function normalTransform(m: Float64Array): Float64Array {
  const c0 = [m[0]!, m[1]!, m[2]!], c1 = [m[4]!, m[5]!, m[6]!], c2 = [m[8]!, m[9]!, m[10]!];
  const cross = (a: number[], b: number[]) => [a[1]! * b[2]! - a[2]! * b[1]!, a[2]! * b[0]! - a[0]! * b[2]!, a[0]! * b[1]! - a[1]! * b[0]!];
  const a = cross(c1, c2), b = cross(c2, c0), c = cross(c0, c1);
  const det = c0[0]! * a[0]! + c0[1]! * a[1]! + c0[2]! * a[2]!;
  const s = det < 0 ? -1 : 1;
  return Float64Array.from([...a, ...b, ...c].map((v) => v * s));
}

function setUnit(out: Float64Array, offset: number, x: number, y: number, z: number): void {
  const length = Math.hypot(x, y, z);
  if (length === 0) return;
  out[offset] = x / length;
  out[offset + 1] = y / length;
  out[offset + 2] = z / length;
}
