/**
 * Deforming subjects rendered the same way under Node (headless-gl) and in Chromium
 * (demos/test-harness): each case gives the scene drawn with GPU skinning and morph
 * targets, the same meshes posed on the CPU with `posedMesh` in the same places, and
 * the camera. Id buffers of these cross the puppeteer boundary as a coverage mask and
 * view depths, compared by `compareCoverage`.
 */
import { PerspectiveCamera } from '../../src/scene/camera.js';
import { posedMesh } from '../../src/scene/deformation.js';
import type { GLTFImport } from '../../src/scene/gltf-import.js';
import { plane } from '../../src/scene/generators.js';
import { Group } from '../../src/scene/group.js';
import { DirectionalLight } from '../../src/scene/light.js';
import type { SceneNode } from '../../src/scene/node.js';
import { AnimationPlayer } from '../../src/scene/animation-player.js';
import { Scene } from '../../src/scene/scene.js';
import { ShadowCasting, Shadowed } from '../../src/scene/shadow.js';
import { Shape } from '../../src/scene/shape.js';
import { Silhouette } from '../../src/scene/silhouette.js';
import { Transform } from '../../src/scene/transform.js';
import { inspect } from '../../src/techniques/core/inspection.js';
import type { IdBuffer } from '../../src/techniques/picking/id-pass.js';
import { barSkeleton, bendBar, skinnedBar } from './skinned-bar.js';

/** A deforming scene and its CPU-posed twin, seen by one camera. */
export interface DeformedCase {
  gpu: Scene;
  cpu: Scene;
  camera: PerspectiveCamera;
}

/** The bar cases: 4 influences with two morph targets (morph then skin, as glTF orders them), and 8 influences. */
export const barCaseNames = ['bar, 4 influences + 2 morph targets', 'bar, 8 influences'] as const;

const barCamera = () =>
  new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 40, position: [1.2, 2.4, 6.5], target: [-0.8, 2, 0] });

/** One of `barCaseNames`, posed. */
export function barCase(name: (typeof barCaseNames)[number]): DeformedCase {
  const morphed = name === barCaseNames[0];
  const mesh = skinnedBar(morphed ? 4 : 8, morphed);
  const { skeleton, joints } = barSkeleton();
  bendBar(joints, morphed ? -0.18 : 0.22);
  const weights = morphed ? [1, 0.5] : undefined;
  return {
    gpu: new Scene([new Shape(mesh, { skeleton, morphWeights: weights })]),
    cpu: new Scene([new Shape(posedMesh(mesh, skeleton, weights))]),
    camera: barCamera(),
  };
}

/** The Khronos animation samples, by file name, with a camera that sees them through their clips. */
export const sampleCameras: Readonly<Record<string, () => PerspectiveCamera>> = {
  'AnimatedMorphCube.gltf': () =>
    new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [3.5, 3, 6], target: [0, 0.4, 0] }),
  'simple_skin.gltf': () =>
    new PerspectiveCamera({ fovY: 0.8, near: 0.1, far: 50, position: [0.6, 1.4, 4.5], target: [0.2, 1.1, 0] }),
};

/** The scene's shapes posed on the CPU as they stand (or at rest), each in its world frame. */
export function cpuTwin(root: SceneNode, pose = true): Scene {
  return new Scene(
    inspect(root).shapes.map(
      ({ shape, worldMatrix }) =>
        new Group([
          new Transform(worldMatrix),
          new Shape(pose ? posedMesh(shape.geometry, shape.skeleton, shape.morphWeights) : shape.geometry),
        ]),
    ),
  );
}

/** An imported sample played to `time` by its first clip. */
export function sampleCase(file: string, model: GLTFImport, time: number): DeformedCase {
  const camera = sampleCameras[file];
  const [clip] = model.animations;
  if (!camera || !clip) throw new Error(`${file}: not a known animated sample`);
  const player = new AnimationPlayer();
  player.action(clip).play();
  player.time = time;
  const gpu = new Scene([model.root]);
  return { gpu, cpu: cpuTwin(gpu), camera: camera() };
}

/** An id buffer reduced to what both backends compare: covered or not, and the view depth, per pixel. */
export interface Coverage {
  width: number;
  height: number;
  covered: Uint8Array;
  viewDepth: Float32Array;
}

/** The coverage of an id buffer. */
export function coverageOf(ids: IdBuffer): Coverage {
  return {
    width: ids.width,
    height: ids.height,
    covered: Uint8Array.from(ids.ids, (id) => (id >= 0 ? 1 : 0)),
    viewDepth: ids.viewDepth,
  };
}

/**
 * Pixels either covers, pixels only one covers, the largest view-depth difference where
 * both do, and how many of those differ in depth by more than `depthTolerance`.
 */
export function compareCoverage(
  a: Coverage,
  b: Coverage,
  depthTolerance = 1e-3,
): { covered: number; differ: number; worstDepth: number; depthOff: number } {
  let covered = 0,
    differ = 0,
    worstDepth = 0,
    depthOff = 0;
  for (let p = 0; p < a.covered.length; p++) {
    const inA = a.covered[p] === 1,
      inB = b.covered[p] === 1;
    if (inA || inB) covered++;
    if (inA !== inB) differ++;
    else if (inA) {
      const d = Math.abs(a.viewDepth[p]! - b.viewDepth[p]!);
      worstDepth = Math.max(worstDepth, d);
      if (d > depthTolerance) depthOff++;
    }
  }
  return { covered, differ, worstDepth, depthOff };
}

/**
 * A finely divided 8-influence bar casting a sun's shadow map onto a floor, to draw over several
 * frames: `pose(angle)` bends it, `cpu()` is the scene of its current pose posed on the
 * CPU, `rest()` the bar in its rest pose (the control). With `outlined` the bar is under a
 * Silhouette in all three.
 */
export function shadowedBarCase(outlined = false): {
  scene: Scene;
  pose: (angle: number) => void;
  cpu: () => Scene;
  rest: () => Scene;
  camera: PerspectiveCamera;
} {
  // 4112 vertices: meshes of fewer than 4096 deform per draw however often they are drawn.
  const mesh = skinnedBar(8, false, 512);
  const { skeleton, joints } = barSkeleton();
  const light = new DirectionalLight({ direction: [0.8, -0.45, -0.4], shadow: { technique: 'shadow-map' } });
  const floor = () =>
    new Group([
      new Shadowed({ light }),
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shape(plane({ width: 12, height: 12 })),
    ]);
  const outline = outlined ? [new Silhouette({ color: [0.1, 1, 0.2], width: 3 })] : [];
  const bar = (shape: Shape) =>
    new Group([new ShadowCasting({ light }), ...outline, Transform.translate(0, 0.5, 0), shape]);
  return {
    scene: new Scene([light, floor(), bar(new Shape(mesh, { skeleton }))]),
    pose: (angle) => bendBar(joints, angle),
    cpu: () => new Scene([light, floor(), bar(new Shape(posedMesh(mesh, skeleton, undefined)))]),
    rest: () => new Scene([light, floor(), bar(new Shape(mesh))]),
    camera: new PerspectiveCamera({ fovY: 0.9, near: 0.5, far: 40, position: [3, 8, 7], target: [0, 0, 0] }),
  };
}
