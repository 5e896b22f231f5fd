/**
 * The three.js (r187) twin of a mirror benchmark scene: grid-25's twin
 * (bench/three-scene.ts: the same arrays, MeshPhongMaterial, lights, camera) plus the
 * mirror — for the wall, `Reflector` (examples/jsm/objects/Reflector.js) with a
 * frame-sized reflection texture and no multisampling, as effectgraph's texture
 * mirror; for the ball, a `CubeCamera` with a `WebGLCubeRenderTarget` of the same
 * size per face, updated every frame (the ball hidden meanwhile), the ball a chrome
 * MeshPhongMaterial with the cube as envMap. Both render their reflection every frame.
 * The id variant (for the error) flat-colours every mesh by its index as effectgraph's
 * id frame does (MeshBasicMaterial), and its mirrors show the reflection unchanged.
 */
import * as THREE from 'three';
import { Reflector } from 'three/examples/jsm/objects/Reflector.js';
import { idBackground, paletteColor } from './mirror-frame.js';
import { moverMatrix, type MirrorBenchScene, type MirrorSetting } from './mirror-scenes.js';
import { threeScene } from './three-scene.js';

/** A three.js scene of `spec` with its mirror, ready to draw frame `n`. */
export interface ThreeMirrorScene {
  readonly scene: THREE.Scene;
  readonly camera: THREE.PerspectiveCamera;
  /** Moves the mover to its place in frame `n` and renders the frame (cube faces first). */
  render(renderer: THREE.WebGLRenderer, n: number): void;
  dispose(): void;
}

function geometryOf(mesh: MirrorBenchScene['mirror']['mesh']): THREE.BufferGeometry {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
  if (mesh.normals) geometry.setAttribute('normal', new THREE.BufferAttribute(mesh.normals, 3));
  if (mesh.indices) geometry.setIndex(new THREE.BufferAttribute(mesh.indices, 1));
  return geometry;
}

/** The twin of `spec` with `setting`'s mirror (the technique of a wall setting does not apply: three.js has one). */
export function threeMirrorScene(
  spec: MirrorBenchScene,
  setting: MirrorSetting,
  width: number,
  height: number,
  ids = false,
): ThreeMirrorScene {
  const { scene, camera } = threeScene(spec.base, width / height);
  const meshes = scene.children.filter((c): c is THREE.Mesh => c instanceof THREE.Mesh);
  const idColor = (i: number) =>
    new THREE.Color().setRGB(
      ...(paletteColor(i).map((v) => v / 255) as [number, number, number]),
      THREE.SRGBColorSpace,
    );
  if (ids) {
    scene.children
      .filter((c) => c instanceof THREE.Light)
      .forEach((l) => {
        scene.remove(l);
      });
    meshes.forEach((m, i) => {
      m.material = new THREE.MeshBasicMaterial({ color: idColor(i) });
    });
    scene.background = new THREE.Color().setRGB(...idBackground, THREE.SRGBColorSpace);
  }
  const mover = meshes[spec.mover]!;
  const geometry = geometryOf(spec.mirror.mesh);
  const move = (n: number) => {
    mover.matrix.fromArray(moverMatrix(spec, n));
    mover.matrixWorldNeedsUpdate = true;
  };
  if (setting.kind === 'wall') {
    // The Reflector shows only the reflection, overlay-blended with `color`: 0.5 (linear) leaves it unchanged.
    // multisample 0: effectgraph's frame is not antialiased either.
    const reflector = new Reflector(geometry, {
      textureWidth: width,
      textureHeight: height,
      color: new THREE.Color().setRGB(0.5, 0.5, 0.5),
      multisample: 0,
    });
    reflector.matrixAutoUpdate = false;
    reflector.matrix.fromArray(spec.mirror.matrix);
    scene.add(reflector);
    scene.updateMatrixWorld(true);
    return {
      scene,
      camera,
      render: (renderer, n) => {
        move(n);
        renderer.render(scene, camera);
      },
      dispose: () => {
        reflector.dispose();
        geometry.dispose();
      },
    };
  }
  const target = new THREE.WebGLCubeRenderTarget(setting.size);
  const cubeCamera = new THREE.CubeCamera(spec.base.camera.near, spec.base.camera.far, target);
  cubeCamera.position.set(...spec.mirror.centre);
  const ball = new THREE.Mesh(
    geometry,
    ids
      ? new THREE.MeshBasicMaterial({ envMap: target.texture, reflectivity: 1 })
      : new THREE.MeshPhongMaterial({
          color: new THREE.Color().setRGB(0.8, 0.8, 0.82, THREE.SRGBColorSpace),
          specular: 0xe6e6e6,
          shininess: 96,
          envMap: target.texture,
          reflectivity: 0.85,
        }),
  );
  ball.matrixAutoUpdate = false;
  ball.matrix.fromArray(spec.mirror.matrix);
  scene.add(ball, cubeCamera);
  scene.updateMatrixWorld(true);
  return {
    scene,
    camera,
    render: (renderer, n) => {
      move(n);
      ball.visible = false;
      cubeCamera.update(renderer, scene);
      ball.visible = true;
      renderer.render(scene, camera);
    },
    dispose: () => {
      target.dispose();
      geometry.dispose();
    },
  };
}
