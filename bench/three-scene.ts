/**
 * The three.js (r187) twin of a benchmark scene: the same index and vertex arrays
 * (one BufferGeometry per effectgraph mesh, shared where the scene shares it),
 * MeshPhongMaterial, the same lights, camera and sRGB output.
 */
import * as THREE from 'three';
import type { BenchScene } from './scenes.js';

/**
 * three's Phong divides diffuse by π (`BRDF_Lambert`) and takes light intensities
 * unscaled (physically based units since r155); effectgraph's Blinn-Phong does not
 * divide, so π × our intensity gives the same diffuse term. Specular normalisations
 * differ and are left so: the work per pixel is the same, highlights look different.
 */
const intensityScale = Math.PI;

const srgb = (c: readonly number[]): THREE.Color => new THREE.Color().setRGB(c[0]!, c[1]!, c[2]!, THREE.SRGBColorSpace);

/** A three.js scene and camera equivalent to `spec`, for a viewport of aspect `aspect`. */
export function threeScene(spec: BenchScene, aspect: number): { scene: THREE.Scene; camera: THREE.PerspectiveCamera } {
  const scene = new THREE.Scene();
  scene.background = srgb(spec.background);
  for (const l of spec.lights) {
    const color = srgb(l.color);
    const intensity = l.intensity * intensityScale;
    if (l.type === 'ambient') {
      scene.add(new THREE.AmbientLight(color, intensity));
    } else if (l.type === 'directional') {
      // three's directional light shines from its position towards its target (the origin).
      const light = new THREE.DirectionalLight(color, intensity);
      light.position.set(-l.direction[0], -l.direction[1], -l.direction[2]);
      scene.add(light);
    } else {
      const light = new THREE.PointLight(color, intensity, 0, 2);
      light.position.set(...l.position);
      scene.add(light);
    }
  }
  const geometries = new Map<BenchScene['objects'][number]['mesh'], THREE.BufferGeometry>();
  for (const o of spec.objects) {
    let geometry = geometries.get(o.mesh);
    if (!geometry) {
      geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(o.mesh.positions, 3));
      if (o.mesh.normals) geometry.setAttribute('normal', new THREE.BufferAttribute(o.mesh.normals, 3));
      if (o.mesh.indices) geometry.setIndex(new THREE.BufferAttribute(o.mesh.indices, 1));
      geometries.set(o.mesh, geometry);
    }
    const material = new THREE.MeshPhongMaterial({
      color: srgb(o.diffuse),
      specular: srgb(o.specular),
      shininess: o.shininess,
    });
    const mesh = new THREE.Mesh(geometry, material);
    mesh.matrixAutoUpdate = false;
    mesh.matrix.fromArray(o.matrix);
    scene.add(mesh);
  }
  scene.updateMatrixWorld(true);
  const { position, target, fovY, near, far } = spec.camera;
  const camera = new THREE.PerspectiveCamera((fovY * 180) / Math.PI, aspect, near, far);
  camera.position.set(...position);
  camera.lookAt(...target);
  return { scene, camera };
}

/** Bytes of vertex and index data the scene uploads (three's `renderer.info` counts geometries, not bytes). */
export function threeGeometryBytes(spec: BenchScene): number {
  const meshes = new Set(spec.objects.map((o) => o.mesh));
  let bytes = 0;
  for (const m of meshes) bytes += m.positions.byteLength + (m.normals?.byteLength ?? 0) + (m.indices?.byteLength ?? 0);
  return bytes;
}
