/**
 * OpenCSG's example scenes exactly as its example program renders them (every
 * primitive's matrix and mesh, the cameras), read from the data of
 * ../shared/benchmarks/opencsg-scenes/ (scenes.json and meshes/*.f32) or from the
 * extract of it in test/opencsg-scenes/ (all seven scenes and the cameras), as
 * the fixtures' scene primitives and cameras. Node only (reads files).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { mat4 } from 'gl-matrix';
import { PerspectiveCamera } from '../src/scene/camera.js';
import type { Camera, DataScene, Mesh, ScenePrimitive } from './csg-fixtures.js';

/** The extract of the scene data kept in the repository. */
export const sceneExtract = join(import.meta.dirname, 'opencsg-scenes', 'scenes.json');

interface CameraData {
  readonly name: string;
  readonly gluPerspective: { fovy_deg: number; aspect: number; zNear: number; zFar: number };
  readonly gluLookAt: { eye: number[]; center: number[]; up: number[] };
  readonly then_glRotatef: [number, number, number, number];
  readonly projection_colmajor: number[];
  readonly view_modelview_colmajor: number[];
}

interface SceneData {
  readonly name: string;
  readonly primitives: readonly {
    readonly mesh: string;
    readonly render_group: number;
    readonly matrix_colmajor: number[];
    readonly operation: 'intersection' | 'subtraction';
    readonly convexity: number;
  }[];
}

interface ScenesFile {
  readonly cameras: readonly CameraData[];
  readonly meshes: Readonly<Record<string, { file: string }>>;
  readonly scenes: readonly SceneData[];
  readonly failure_cases?: readonly { camera: CameraData }[];
}

/** The scenes and cameras of one scenes file. */
export interface OpenCSGSceneData {
  /** Scene name → its partial products (OpenCSG's render groups, a union). */
  readonly scenes: ReadonlyMap<string, ScenePrimitive[][]>;
  /** Camera name → camera (`outside_rot0`, `outside_rot30`, and the failure cases' `outside_rot0_near4.9`, `inside`). */
  readonly cameras: ReadonlyMap<string, Camera>;
}

/** Reads `file` (scenes.json or the extract) and the meshes beside it. */
export function loadOpenCSGScenes(file: string): OpenCSGSceneData {
  const data = JSON.parse(readFileSync(file, 'utf8')) as ScenesFile;
  const meshes = new Map<string, Mesh>();
  const mesh = (key: string): Mesh => {
    let m = meshes.get(key);
    if (!m) {
      const entry = data.meshes[key];
      if (!entry) throw new Error(`${file}: no mesh ${key}`);
      // 6 floats per vertex (position, normal): keep the positions.
      const raw = new Float32Array(new Uint8Array(readFileSync(join(file, '..', entry.file))).buffer);
      const positions = new Float32Array((raw.length / 6) * 3);
      for (let v = 0; v < raw.length / 6; v++) positions.set(raw.subarray(v * 6, v * 6 + 3), v * 3);
      meshes.set(key, (m = { positions }));
    }
    return m;
  };
  const scenes = new Map<string, ScenePrimitive[][]>();
  for (const scene of data.scenes) {
    const products: ScenePrimitive[][] = [];
    scene.primitives.forEach((p, i) => {
      (products[p.render_group] ??= []).push({
        name: `${scene.name} ${i}`,
        mesh: mesh(p.mesh),
        model: mat4.clone(p.matrix_colmajor as unknown as mat4),
        operation: p.operation,
        convexity: p.convexity,
      });
    });
    scenes.set(scene.name, products);
  }
  const cameras = new Map<string, Camera>();
  for (const c of [...data.cameras, ...(data.failure_cases ?? []).map((f) => f.camera)]) {
    if (!cameras.has(c.name)) cameras.set(c.name, cameraOf(c, file));
  }
  return { scenes, cameras };
}

/**
 * gluLookAt then glRotatef(angle, 0, 1, 0) turns the world by `angle` about y before
 * the view: the same as the eye turned by −angle. The recorded matrices are used for
 * drawing; the scene-graph camera (for the ray tracer) must agree with them.
 */
function cameraOf(c: CameraData, file: string): Camera {
  const [angle, ax, ay, az] = c.then_glRotatef;
  if (ax !== 0 || ay !== 1 || az !== 0) throw new Error(`${file}: camera ${c.name} rotates about another axis than y`);
  const turn = mat4.fromYRotation(new Float64Array(16), (-angle * Math.PI) / 180);
  const rotated = (v: number[]) => {
    const [x, y, z] = v as [number, number, number];
    return [turn[0]! * x + turn[8]! * z, y, turn[2]! * x + turn[10]! * z] as [number, number, number];
  };
  const { zNear: near, zFar: far, fovy_deg } = c.gluPerspective;
  const view = new PerspectiveCamera({
    position: rotated(c.gluLookAt.eye),
    target: rotated(c.gluLookAt.center),
    up: c.gluLookAt.up as [number, number, number],
    near,
    far,
    fovY: (fovy_deg * Math.PI) / 180,
  });
  const viewProjection = mat4.multiply(
    new Float64Array(16),
    new Float64Array(c.projection_colmajor),
    new Float64Array(c.view_modelview_colmajor),
  ) as Float64Array;
  const ours = mat4.multiply(new Float64Array(16), view.projectionMatrix(1), view.viewMatrix());
  const off = Math.max(...Array.from(ours, (v, i) => Math.abs(v - viewProjection[i]!) / (1 + Math.abs(v))));
  if (off > 1e-5) throw new Error(`${file}: camera ${c.name} differs from its recorded matrices by ${off}`);
  return { view, viewProjection, near, far };
}

/** `products` seen by `camera` as data for a browser page (each mesh encoded once). */
export function toDataScene(
  name: string,
  products: readonly (readonly ScenePrimitive[])[],
  camera: Pick<Camera, 'viewProjection'>,
  nearCut: boolean,
): DataScene {
  const base64 = new Map<Float32Array, string>();
  const encode = (positions: Float32Array) =>
    base64.get(positions) ??
    base64
      .set(positions, Buffer.from(positions.buffer, positions.byteOffset, positions.byteLength).toString('base64'))
      .get(positions)!;
  return {
    name,
    nearCut,
    products: products.map((product) =>
      product.map((p) => ({
        name: p.name,
        positions: encode(p.mesh.positions),
        model: Array.from(p.model),
        operation: p.operation,
        convexity: p.convexity ?? 1,
      })),
    ),
    viewProjection: Array.from(camera.viewProjection),
  };
}
