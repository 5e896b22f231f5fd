/**
 * The three.js (r187) twin of the transparency benchmark scene: the same index and
 * vertex arrays and world matrices (bench/transparency-scenes.ts), unlit
 * MeshPhongMaterial (black colour and specular, the shape's emissive colour, no lights)
 * as effectgraph's Blinn-Phong material with the same values, and the glass
 * `transparent` with `depthWrite: false` and double-sided. three.js draws what is
 * opaque first, then the transparent meshes back to front by the depth of their
 * bounding sphere's centre (effectgraph: of their bounding box's centre, which is the
 * same point), each double-sided one as back faces, then front faces: the draws of
 * effectgraph's sorted transparency. It blends in sRGB values in the canvas, where
 * effectgraph blends in linear light.
 */
import * as THREE from 'three';
import { transparencyBenchCamera, transparencyBenchObjects } from './transparency-scenes.js';

/** The twin's scene and camera, ready to render, and what to free afterwards. */
export interface ThreeTransparencyScene {
  readonly scene: THREE.Scene;
  readonly camera: THREE.PerspectiveCamera;
  dispose(): void;
}

/** The transparency benchmark scene in three.js for a viewport of aspect `aspect`. */
export function threeTransparencyScene(aspect: number): ThreeTransparencyScene {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0, 0, 0);
  const geometries = new Map<object, THREE.BufferGeometry>();
  const disposables: { dispose(): void }[] = [];
  for (const o of transparencyBenchObjects()) {
    let geometry = geometries.get(o.mesh);
    if (!geometry) {
      geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(o.mesh.positions, 3));
      if (o.mesh.normals) geometry.setAttribute('normal', new THREE.BufferAttribute(o.mesh.normals, 3));
      if (o.mesh.indices) geometry.setIndex(new THREE.BufferAttribute(o.mesh.indices, 1));
      geometries.set(o.mesh, geometry);
      disposables.push(geometry);
    }
    const glass = o.alpha < 1;
    const material = new THREE.MeshPhongMaterial({
      color: 0x000000,
      specular: 0x000000,
      // sRGB values, as effectgraph's Material takes its colours.
      emissive: new THREE.Color().setRGB(...o.emissive, THREE.SRGBColorSpace),
      side: o.doubleSided ? THREE.DoubleSide : THREE.FrontSide,
      ...(glass ? { transparent: true, opacity: o.alpha, depthWrite: false } : {}),
    });
    disposables.push(material);
    const mesh = new THREE.Mesh(geometry, material);
    mesh.matrixAutoUpdate = false;
    mesh.matrix.fromArray(o.matrix);
    scene.add(mesh);
  }
  scene.updateMatrixWorld(true);
  const { fovY, near, far, position, target } = transparencyBenchCamera;
  const camera = new THREE.PerspectiveCamera((fovY * 180) / Math.PI, aspect, near, far);
  camera.position.set(...position);
  camera.lookAt(...target);
  return {
    scene,
    camera,
    dispose: () => {
      for (const d of disposables) d.dispose();
    },
  };
}
