/**
 * The three.js (r187) twin of the combo scene (bench/combo-scenes.ts), built from the
 * same arrays, lights and camera as bench/three-scene.ts builds grid-25's, with each
 * effect done the way three.js offers it:
 * - shadows: `PCFShadowMap` (5 hardware-compared samples) for the directional light
 *   (orthographic shadow camera fitted once to the casters, as effectgraph fits its
 *   frustum) and the point light (cube), with the same map sizes as effectgraph's;
 * - mirror: `Reflector` (examples/jsm/objects/Reflector.js), a frame-sized reflection
 *   texture rendered every frame, without multisampling;
 * - highlight: a stencil outline in the scene itself, the closest equivalent of
 *   effectgraph's Silhouette (mark the shape in a stencil bit, then draw it pushed
 *   outwards by the width in pixels where the bit is not set, over everything; also
 *   in the reflection). three.js's own answer, `OutlinePass`
 *   (examples/jsm/postprocessing), is a post-processing chain (an EffectComposer,
 *   a depth and a mask render of the scene, edge detection and blurs at half
 *   resolution, the frame in a half-float target, an OutputPass) drawing a soft band
 *   and none in the reflection; the `outline-pass` highlight times it beside;
 * - transparency: `transparent: true` materials, which three.js sorts back to front.
 */
import * as THREE from 'three';
import { Reflector } from 'three/examples/jsm/objects/Reflector.js';
import { EffectComposer } from 'three/examples/jsm/postprocessing/EffectComposer.js';
import { OutlinePass } from 'three/examples/jsm/postprocessing/OutlinePass.js';
import { OutputPass } from 'three/examples/jsm/postprocessing/OutputPass.js';
import { RenderPass } from 'three/examples/jsm/postprocessing/RenderPass.js';
import {
  castingLights,
  comboCameraPosition,
  comboMoverMatrix,
  type ComboBenchScene,
  type ComboEffects,
} from './combo-scenes.js';
import { threeScene } from './three-scene.js';

const srgb = (c: readonly number[]): THREE.Color => new THREE.Color().setRGB(c[0]!, c[1]!, c[2]!, THREE.SRGBColorSpace);

/** How the twin highlights: the stencil outline in the scene, or three.js's OutlinePass after it. */
export type ThreeHighlight = 'stencil' | 'outline-pass';

/** The twin of one subset, ready to draw frame `n`. */
export interface ThreeComboScene {
  readonly scene: THREE.Scene;
  readonly camera: THREE.PerspectiveCamera;
  /** Places the camera and the mover as in frame `n` and renders the frame. */
  render(renderer: THREE.WebGLRenderer, n: number): void;
  dispose(): void;
}

/** A WebGLRenderer as the twin needs it: a stencil buffer (the outline), sRGB output, PCF shadows when `effects.shadows`. */
export function threeComboRenderer(canvas: HTMLCanvasElement, effects: ComboEffects): THREE.WebGLRenderer {
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, stencil: true });
  renderer.setPixelRatio(1);
  renderer.setSize(canvas.width, canvas.height, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  renderer.shadowMap.enabled = effects.shadows;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  return renderer;
}

function geometryOf(mesh: ComboBenchScene['mirror']['mesh']): THREE.BufferGeometry {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
  if (mesh.normals) geometry.setAttribute('normal', new THREE.BufferAttribute(mesh.normals, 3));
  if (mesh.indices) geometry.setIndex(new THREE.BufferAttribute(mesh.indices, 1));
  return geometry;
}

function placed(mesh: THREE.Object3D, matrix: readonly number[]): void {
  mesh.matrixAutoUpdate = false;
  mesh.matrix.fromArray(matrix);
}

/** World-space corners of every mesh's bounding box. */
function corners(meshes: readonly THREE.Mesh[]): THREE.Vector3[] {
  const points: THREE.Vector3[] = [];
  for (const mesh of meshes) {
    mesh.geometry.computeBoundingBox();
    const { min, max } = mesh.geometry.boundingBox!;
    for (let i = 0; i < 8; i++) {
      points.push(
        new THREE.Vector3(i & 1 ? max.x : min.x, i & 2 ? max.y : min.y, i & 4 ? max.z : min.z).applyMatrix4(
          mesh.matrixWorld,
        ),
      );
    }
  }
  return points;
}

/**
 * Fits a directional light's orthographic shadow camera around the casters (with the
 * mover's whole path) and in depth to the receivers, and gives it a normal offset of
 * one texel, as effectgraph's default.
 */
function fitDirectionalShadow(
  light: THREE.DirectionalLight,
  casters: THREE.Vector3[],
  receivers: THREE.Vector3[],
  mapSize: number,
): void {
  const centre = new THREE.Box3().setFromPoints(casters).getCenter(new THREE.Vector3());
  const direction = light.position.clone().negate().normalize();
  light.position.copy(centre).addScaledVector(direction, -20);
  light.target.position.copy(centre);
  // The shadow camera's view, as three.js sets it: from the light's position, looking at its target.
  const eye = new THREE.PerspectiveCamera();
  eye.position.copy(light.position);
  eye.lookAt(centre);
  eye.updateMatrixWorld(true);
  const toLight = eye.matrixWorldInverse;
  const c = new THREE.Box3().setFromPoints(casters.map((p) => p.clone().applyMatrix4(toLight)));
  const r = new THREE.Box3().setFromPoints(receivers.map((p) => p.clone().applyMatrix4(toLight)));
  const pad = (Math.max(c.max.x - c.min.x, c.max.y - c.min.y) * 3) / mapSize;
  const camera = light.shadow.camera;
  camera.left = c.min.x - pad;
  camera.right = c.max.x + pad;
  camera.bottom = c.min.y - pad;
  camera.top = c.max.y + pad;
  camera.near = -c.max.z * 0.99;
  camera.far = -r.min.z * 1.01;
  camera.updateProjectionMatrix();
  light.shadow.mapSize.set(mapSize, mapSize);
  light.shadow.bias = -0.0005;
  light.shadow.normalBias = (camera.right - camera.left) / mapSize;
}

const outlineVertex = /* glsl */ `
uniform vec2 uViewport;
uniform float uWidth;
void main() {
  vec4 clip = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
  // The normal's direction on screen; the vertex moves that way by uWidth pixels.
  vec2 screen = (projectionMatrix * vec4(normalMatrix * normal, 0.0)).xy * uViewport;
  float len = length(screen);
  if (len > 1e-6) clip.xy += (screen / len) * (2.0 * uWidth / uViewport) * clip.w;
  gl_Position = clip;
}
`;

const outlineFragment = /* glsl */ `
uniform vec3 uColor;
void main() {
  gl_FragColor = vec4(uColor, 1.0);
  #include <colorspace_fragment>
}
`;

/**
 * The two stencil-outline meshes of `target`, as its children: a mark writing stencil
 * 1 without colour, then the pushed-out shape where the stencil is not 1, both
 * without depth test. Both are "transparent" with a high renderOrder, which puts them
 * after the sorted glass: effectgraph also draws highlighting last.
 */
function addOutline(target: THREE.Mesh, spec: ComboBenchScene, width: number, height: number): THREE.Material[] {
  const mark = new THREE.MeshBasicMaterial({
    colorWrite: false,
    depthTest: false,
    depthWrite: false,
    transparent: true,
    stencilWrite: true,
    stencilRef: 1,
    stencilFunc: THREE.AlwaysStencilFunc,
    stencilZPass: THREE.ReplaceStencilOp,
  });
  const outline = new THREE.ShaderMaterial({
    vertexShader: outlineVertex,
    fragmentShader: outlineFragment,
    uniforms: {
      uViewport: { value: new THREE.Vector2(width, height) },
      uWidth: { value: spec.outline.width },
      uColor: { value: srgb(spec.outline.color) },
    },
    depthTest: false,
    depthWrite: false,
    transparent: true,
    blending: THREE.NoBlending,
    stencilWrite: true,
    stencilRef: 1,
    stencilFunc: THREE.NotEqualStencilFunc,
    stencilWriteMask: 0,
  });
  const markMesh = new THREE.Mesh(target.geometry, mark);
  const outlineMesh = new THREE.Mesh(target.geometry, outline);
  markMesh.renderOrder = 1000;
  outlineMesh.renderOrder = 1001;
  target.add(markMesh, outlineMesh);
  return [mark, outline];
}

/**
 * An EffectComposer drawing `scene` and OutlinePass's band around `selected` (`spec`'s
 * colour for visible and hidden parts alike; width, strength, no glow or pulse at the
 * defaults), then the sRGB OutputPass.
 */
function outlineComposer(
  renderer: THREE.WebGLRenderer,
  scene: THREE.Scene,
  camera: THREE.Camera,
  selected: THREE.Object3D,
  spec: ComboBenchScene,
  width: number,
  height: number,
): EffectComposer {
  const composer = new EffectComposer(renderer);
  composer.setPixelRatio(1);
  composer.setSize(width, height);
  const outline = new OutlinePass(new THREE.Vector2(width, height), scene, camera, [selected]);
  outline.visibleEdgeColor = srgb(spec.outline.color);
  outline.hiddenEdgeColor = srgb(spec.outline.color);
  composer.addPass(new RenderPass(scene, camera));
  composer.addPass(outline);
  composer.addPass(new OutputPass());
  return composer;
}

/** The three.js twin of `spec` with `effects`, for a `width` × `height` frame; `highlight` says how it outlines when `effects.highlight`. */
export function threeComboScene(
  spec: ComboBenchScene,
  effects: ComboEffects,
  width: number,
  height: number,
  highlight: ThreeHighlight = 'stencil',
): ThreeComboScene {
  const { scene, camera } = threeScene(spec.base, width / height);
  const meshes = scene.children.filter((c): c is THREE.Mesh => c instanceof THREE.Mesh);
  const lights = scene.children.filter(
    (c): c is THREE.Light => c instanceof THREE.Light && !(c instanceof THREE.AmbientLight),
  );
  const disposables: { dispose(): void }[] = [];
  for (const g of spec.glass) {
    const geometry = geometryOf(g.mesh);
    const material = new THREE.MeshPhongMaterial({
      color: srgb(g.diffuse),
      specular: srgb(g.specular),
      shininess: g.shininess,
      ...(effects.transparency ? { transparent: true, opacity: g.alpha } : {}),
    });
    const mesh = new THREE.Mesh(geometry, material);
    placed(mesh, g.matrix);
    scene.add(mesh);
    meshes.push(mesh);
    disposables.push(geometry, material);
  }
  const mirrorGeometry = geometryOf(spec.mirror.mesh);
  disposables.push(mirrorGeometry);
  if (effects.mirror) {
    // The Reflector shows only the reflection, overlay-blended with `color`: 0.5 (linear) leaves it unchanged.
    const reflector = new Reflector(mirrorGeometry, {
      textureWidth: width,
      textureHeight: height,
      color: new THREE.Color().setRGB(0.5, 0.5, 0.5),
      multisample: 0,
    });
    // A stencil buffer in the reflection's target, so that the outline is drawn there as in the frame.
    reflector.getRenderTarget().stencilBuffer = true;
    placed(reflector, spec.mirror.matrix);
    scene.add(reflector);
    disposables.push(reflector);
  } else {
    const material = new THREE.MeshPhongMaterial({
      color: srgb(spec.mirror.diffuse),
      specular: srgb(spec.mirror.specular),
      shininess: spec.mirror.shininess,
    });
    const wall = new THREE.Mesh(mirrorGeometry, material);
    placed(wall, spec.mirror.matrix);
    scene.add(wall);
    meshes.push(wall);
    disposables.push(material);
  }
  scene.updateMatrixWorld(true);
  // The grid's 25 objects cast; every mesh receives.
  const casters = meshes.slice(1, spec.base.objects.length);
  if (effects.shadows) {
    for (const m of meshes) m.receiveShadow = true;
    for (const m of casters) m.castShadow = true;
    const mover = meshes[spec.mover]!;
    // The mover's highest place too: the fitted camera covers its whole path.
    const high = mover.clone();
    placed(high, comboMoverMatrix(spec, 6));
    high.updateMatrixWorld(true);
    const casterCorners = corners([...casters, high]);
    const receiverCorners = corners(meshes);
    const casting = castingLights(spec, effects);
    spec.shadowLights.forEach((index, s) => {
      if (!casting.includes(index)) return;
      const light = lights[index - 1]!;
      light.castShadow = true;
      if (light instanceof THREE.DirectionalLight) {
        fitDirectionalShadow(light, casterCorners, receiverCorners, spec.mapSizes[s]!);
        scene.add(light.target);
      } else if (light instanceof THREE.PointLight) {
        light.shadow.mapSize.set(spec.mapSizes[s]!, spec.mapSizes[s]!);
        light.shadow.camera.near = 0.1;
        light.shadow.camera.far = 30;
        light.shadow.bias = -0.0005;
        light.shadow.normalBias = 0.02;
      }
    });
  }
  if (effects.highlight && highlight === 'stencil')
    disposables.push(...addOutline(meshes[spec.highlighted]!, spec, width, height));
  let composer: EffectComposer | undefined;
  scene.updateMatrixWorld(true);
  const mover = meshes[spec.mover]!;
  const target = new THREE.Vector3(...spec.base.camera.target);
  const setFrame = (n: number) => {
    camera.position.set(...comboCameraPosition(spec, n));
    camera.lookAt(target);
    mover.matrix.fromArray(comboMoverMatrix(spec, n));
    mover.matrixWorldNeedsUpdate = true;
  };
  setFrame(0);
  return {
    scene,
    camera,
    render: (renderer, n) => {
      setFrame(n);
      if (effects.highlight && highlight === 'outline-pass') {
        composer ??= outlineComposer(renderer, scene, camera, meshes[spec.highlighted]!, spec, width, height);
        composer.render();
      } else {
        renderer.render(scene, camera);
      }
    },
    dispose: () => {
      composer?.dispose();
      for (const d of disposables) d.dispose();
      for (const m of meshes) {
        m.geometry.dispose();
        (m.material as THREE.Material).dispose();
      }
    },
  };
}
