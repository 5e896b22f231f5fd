/**
 * The three.js (r187) twin of a shadow benchmark scene: the same vertex and index
 * arrays, MeshPhongMaterial, the same ambient and shadowing light, camera and sRGB
 * output, and a PCFShadowMap of the same size. Objects have castShadow (the floor
 * not) and receiveShadow. The light's shadow camera is fitted once to the casters at
 * rest, as effectgraph fits its frustum: the same texels cover the same footprint.
 * three.js renders its shadow map every frame (shadowMap.autoUpdate, the default).
 */
import * as THREE from 'three';
import { moverMatrix, type ShadowBenchLight, type ShadowBenchScene } from './shadow-scenes.js';

/** As in bench/three-scene.ts: three's Lambert divides by π, effectgraph's does not. */
const intensityScale = Math.PI;

const srgb = (c: readonly number[]): THREE.Color => new THREE.Color().setRGB(c[0]!, c[1]!, c[2]!, THREE.SRGBColorSpace);

/** Options of the three.js twin. */
export interface ThreeShadowOptions {
  readonly mapSize: number;
  /** receiveShadow on every object; off gives the mask's unshadowed frame. */
  readonly receive: boolean;
  /** Mask rendering: white light only, white diffuse without specular, black background. */
  readonly mask: boolean;
}

/** A three.js scene of `spec`, with the moving caster's mesh. */
export interface ThreeShadowScene {
  readonly scene: THREE.Scene;
  readonly camera: THREE.PerspectiveCamera;
  readonly mover: THREE.Mesh;
  /** Moves the mover to its place in frame `n`. */
  move(n: number): void;
}

/** World-space corners of a geometry's bounding box under `matrix`. */
function corners(geometry: THREE.BufferGeometry, matrix: THREE.Matrix4): THREE.Vector3[] {
  geometry.computeBoundingBox();
  const { min, max } = geometry.boundingBox!;
  const list: THREE.Vector3[] = [];
  for (let i = 0; i < 8; i++)
    list.push(
      new THREE.Vector3(i & 1 ? max.x : min.x, i & 2 ? max.y : min.y, i & 4 ? max.z : min.z).applyMatrix4(matrix),
    );
  return list;
}

/** Adds the shadowing light, with its shadow camera fitted around `casters` and `receivers` (world corners). */
function shadowLight(
  scene: THREE.Scene,
  l: ShadowBenchLight,
  mapSize: number,
  casters: THREE.Vector3[],
  receivers: THREE.Vector3[],
): void {
  const centre = new THREE.Box3().setFromPoints(casters).getCenter(new THREE.Vector3());
  const direction = new THREE.Vector3(...l.direction).normalize();
  // The shadow camera's view, as three.js sets it (from the light's position, looking at its target).
  const view = (position: THREE.Vector3, target: THREE.Vector3) => {
    const eye = new THREE.PerspectiveCamera();
    eye.position.copy(position);
    eye.lookAt(target);
    eye.updateMatrixWorld(true);
    return eye.matrixWorldInverse;
  };
  let light: THREE.DirectionalLight | THREE.SpotLight;
  if (l.type === 'directional') {
    const directional = new THREE.DirectionalLight(srgb(l.color), l.intensity * intensityScale);
    directional.position.copy(centre).addScaledVector(direction, -20);
    directional.target.position.copy(centre);
    const toLight = view(directional.position, centre);
    const c = casters.map((p) => p.clone().applyMatrix4(toLight)),
      r = receivers.map((p) => p.clone().applyMatrix4(toLight));
    const box = new THREE.Box3().setFromPoints(c);
    const pad = (Math.max(box.max.x - box.min.x, box.max.y - box.min.y) * 3) / mapSize;
    const camera = directional.shadow.camera;
    camera.left = box.min.x - pad;
    camera.right = box.max.x + pad;
    camera.bottom = box.min.y - pad;
    camera.top = box.max.y + pad;
    camera.near = -box.max.z * 0.99;
    camera.far = Math.max(...r.map((p) => -p.z)) * 1.01;
    // effectgraph's default normal offset: one texel.
    directional.shadow.normalBias = (camera.right - camera.left) / mapSize;
    light = directional;
  } else {
    const spot = new THREE.SpotLight(srgb(l.color), l.intensity * intensityScale, 0, l.angle, l.penumbra, 2);
    spot.position.set(...l.position);
    spot.target.position.copy(spot.position).add(direction);
    const toLight = view(spot.position, spot.target.position);
    const c = casters.map((p) => p.clone().applyMatrix4(toLight)),
      r = receivers.map((p) => p.clone().applyMatrix4(toLight));
    const spread = Math.max(...c.map((p) => Math.atan(Math.max(Math.abs(p.x), Math.abs(p.y)) / -p.z)));
    // three.js's shadow camera spans 2 · angle · focus: focus narrows it to the casters, as effectgraph fits it.
    spot.shadow.focus = Math.min(1, (spread * 1.02) / l.angle);
    spot.shadow.camera.near = Math.min(...c.map((p) => -p.z)) * 0.99;
    spot.shadow.camera.far = Math.max(...r.map((p) => -p.z)) * 1.01;
    spot.shadow.normalBias = (2 * Math.tan(spread) * 6) / mapSize;
    light = spot;
  }
  light.castShadow = true;
  light.shadow.mapSize.set(mapSize, mapSize);
  light.shadow.bias = -0.0005;
  scene.add(light, light.target);
}

/** The three.js scene and camera of `spec` for a viewport of aspect `aspect`. */
export function threeShadowScene(
  spec: ShadowBenchScene,
  aspect: number,
  options: ThreeShadowOptions,
): ThreeShadowScene {
  const scene = new THREE.Scene();
  scene.background = srgb(options.mask ? [0, 0, 0] : spec.background);
  if (!options.mask)
    scene.add(new THREE.AmbientLight(srgb(spec.ambient.color), spec.ambient.intensity * intensityScale));
  const geometries = new Map<ShadowBenchScene['objects'][number]['mesh'], THREE.BufferGeometry>();
  const casters: THREE.Vector3[] = [],
    receivers: THREE.Vector3[] = [];
  let mover: THREE.Mesh | undefined;
  spec.objects.forEach((o, i) => {
    let geometry = geometries.get(o.mesh);
    if (!geometry) {
      geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(o.mesh.positions, 3));
      if (o.mesh.normals) geometry.setAttribute('normal', new THREE.BufferAttribute(o.mesh.normals, 3));
      if (o.mesh.indices) geometry.setIndex(new THREE.BufferAttribute(o.mesh.indices, 1));
      geometries.set(o.mesh, geometry);
    }
    const material = options.mask
      ? new THREE.MeshPhongMaterial({ color: 0xffffff, specular: 0x000000, shininess: 1 })
      : new THREE.MeshPhongMaterial({ color: srgb(o.diffuse), specular: srgb(o.specular), shininess: o.shininess });
    const mesh = new THREE.Mesh(geometry, material);
    mesh.matrixAutoUpdate = false;
    mesh.matrix.fromArray(o.matrix);
    mesh.castShadow = i > 0;
    mesh.receiveShadow = options.receive;
    (i > 0 ? casters : receivers).push(...corners(geometry, mesh.matrix));
    if (i > 0) receivers.push(...corners(geometry, mesh.matrix));
    if (i === spec.mover) mover = mesh;
    scene.add(mesh);
  });
  shadowLight(scene, options.mask ? spec.maskLight : spec.light, options.mapSize, casters, receivers);
  scene.updateMatrixWorld(true);
  const { position, target, fovY, near, far } = spec.camera;
  const camera = new THREE.PerspectiveCamera((fovY * 180) / Math.PI, aspect, near, far);
  camera.position.set(...position);
  camera.lookAt(...target);
  const moving = mover!;
  return {
    scene,
    camera,
    mover: moving,
    move: (n) => {
      moving.matrix.fromArray(moverMatrix(spec, n));
      moving.matrixWorldNeedsUpdate = true;
    },
  };
}

/** Sets up a WebGLRenderer for the twin: PCF shadow maps, sRGB output. */
export function enableThreeShadows(renderer: THREE.WebGLRenderer): void {
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  renderer.outputColorSpace = THREE.SRGBColorSpace;
}
