/**
 * Browser side of the skinning benchmark: the same skinned bars, animated and
 * shadowed, drawn by effectgraph (Skeleton + AnimationPlayer, GPU skinning in the
 * main and shadow-map passes) and by three.js (SkinnedMesh + AnimationMixer, PCF
 * shadow map), each on its own canvas, timed interleaved in one Chromium session.
 * Every timed frame advances the animation by 1/60 s and renders, and waits for the
 * frame with a 1-pixel readback. Driven by bench/skinning-bench.ts via `window.skinningBench`.
 */
import * as THREE from 'three';
import {
  AmbientLight,
  AnimationClip,
  AnimationPlayer,
  createBrowserDevice,
  DirectionalLight,
  Group,
  Mesh,
  PerspectiveCamera,
  plane,
  Renderer,
  Scene,
  ShadowCasting,
  Shadowed,
  Shape,
  Skeleton,
  Transform,
} from '../src/index.js';
import { type TimedFrame, timeInterleaved } from './frame-timer.js';
import { canvas, toBase64, webglRenderer } from './page-helpers.js';
import { barArrays, barPlacement, cameraFor, JOINTS, SWING_TIMES, swingRotations } from './skinning-scenes.js';

/** One measurement: `count` bars at `size`², the shadow map at `mapSize`². */
export interface SkinningRequest {
  readonly count: number;
  readonly size: number;
  readonly mapSize: number;
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
  /** Profiling only (bench/skinning-profile.ts): the bars drawn rigid, without their skins, the clips still playing. */
  readonly rigid?: boolean;
}

/** Frame times and the last frame's draw calls, per renderer. */
export interface SkinningResult {
  readonly samples: Record<'effectgraph' | 'three', number[]>;
  readonly drawCalls: Record<'effectgraph' | 'three', number>;
  /** The last frame of each (base64 RGBA8, GL row order), to look at. */
  readonly frames: Record<'effectgraph' | 'three', string>;
}

declare global {
  interface Window {
    skinningBench: { info(): string; time(request: SkinningRequest): SkinningResult };
  }
}

const DT = 1 / 60;
const SUN = { direction: [-0.5, -1, -0.3] as [number, number, number], intensity: 0.8 };
const AMBIENT = 0.2;
const COLOR: [number, number, number] = [0.8, 0.45, 0.2];

/** One library's prepared scene: a timed frame, a full frame, its draw calls. */
export interface Prepared {
  readonly frame: TimedFrame;
  /** The frame's three phases alone, for profiling: animate, issue the draws, wait with a 1-pixel readback. */
  readonly phases: { update(): void; render(): void; wait(): void };
  /** The frame in words (effectgraph's explain), or '' */
  explain(): string;
  /** Draws one more frame and reads all of it (GL row order). */
  pixels(): Uint8Array;
  drawCalls(): number;
  dispose(): void;
}

/** effectgraph's scene for `request`. */
export function prepareEffectgraph(request: SkinningRequest): Prepared {
  const device = createBrowserDevice(canvas(request.size, request.size), { antialias: false });
  const renderer = new Renderer(device);
  const bar = barArrays();
  const mesh = new Mesh({
    positions: bar.positions,
    normals: bar.normals,
    indices: bar.indices,
    skin: { joints: bar.joints, weights: bar.weights },
  });
  const rigidMesh = new Mesh({ positions: bar.positions, normals: bar.normals, indices: bar.indices });
  const sun = new DirectionalLight({ direction: SUN.direction, intensity: SUN.intensity });
  sun.shadow = { technique: 'shadow-map', mapSize: request.mapSize };
  const player = new AnimationPlayer();
  const bars: Group[] = [];
  for (let i = 0; i < request.count; i++) {
    const { x, z, phase } = barPlacement(i, request.count);
    const joints = Array.from({ length: JOINTS.count }, (_, j) =>
      Transform.translate(0, j === 0 ? 0 : JOINTS.spacing, 0),
    );
    const inverseBindMatrices = joints.flatMap((_, j) => [
      1,
      0,
      0,
      0,
      0,
      1,
      0,
      0,
      0,
      0,
      1,
      0,
      0,
      -j * JOINTS.spacing,
      0,
      1,
    ]);
    const skeleton = new Skeleton({ joints, parents: joints.map((_, j) => j - 1), inverseBindMatrices });
    const rotations = swingRotations(phase);
    const clip = new AnimationClip(
      joints.map((target) => ({
        target,
        path: 'rotation' as const,
        sampler: { times: SWING_TIMES, values: rotations },
      })),
    );
    player.action(clip).play();
    bars.push(
      new Group([
        Transform.translate(x, 0, z),
        new Shape(request.rigid ? rigidMesh : mesh, {
          ...(request.rigid ? {} : { skeleton }),
          material: { diffuse: COLOR },
        }),
      ]),
    );
  }
  const side = Math.ceil(Math.sqrt(request.count));
  const scene = new Scene([
    new AmbientLight({ intensity: AMBIENT }),
    sun,
    new Group([
      Transform.rotate(-Math.PI / 2, [1, 0, 0]),
      new Shadowed({ light: sun }),
      new Shape(plane({ width: side * 2 + 4, height: side * 2 + 4 }), { material: { diffuse: [1, 1, 1] } }),
    ]),
    new Group([new ShadowCasting({ light: sun }), new Shadowed({ light: sun }), ...bars]),
  ]);
  const camera = new PerspectiveCamera({ fovY: 0.8, near: 0.5, far: 200, ...cameraFor(request.count) });
  const pixel = new Uint8Array(4);
  return {
    frame: () => {
      player.update(DT);
      renderer.render(scene, camera);
      device.gl.readPixels(0, 0, 1, 1, device.gl.RGBA, device.gl.UNSIGNED_BYTE, pixel);
    },
    phases: {
      update: () => player.update(DT),
      render: () => renderer.render(scene, camera),
      wait: () => device.gl.readPixels(0, 0, 1, 1, device.gl.RGBA, device.gl.UNSIGNED_BYTE, pixel),
    },
    explain: () => renderer.explain(),
    pixels: () => {
      player.update(DT);
      renderer.render(scene, camera);
      return device.readPixels();
    },
    drawCalls: () => renderer.stats.drawCalls,
    dispose: () => {
      renderer.dispose();
      device.dispose();
    },
  };
}

/** three.js's scene for `request`. */
export function prepareThree(request: SkinningRequest): Prepared {
  const renderer = new THREE.WebGLRenderer({ canvas: canvas(request.size, request.size), antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(request.size, request.size, false);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  const bar = barArrays();
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(bar.positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(bar.normals, 3));
  geometry.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(bar.joints, 4));
  geometry.setAttribute('skinWeight', new THREE.Float32BufferAttribute(bar.weights, 4));
  geometry.setIndex(new THREE.BufferAttribute(bar.indices, 1));
  const material = new THREE.MeshPhongMaterial({ color: new THREE.Color().setRGB(...COLOR, THREE.SRGBColorSpace) });
  const scene = new THREE.Scene();
  // effectgraph's light units are three.js's divided by π.
  scene.add(new THREE.AmbientLight(0xffffff, AMBIENT * Math.PI));
  const side = Math.ceil(Math.sqrt(request.count));
  const sun = new THREE.DirectionalLight(0xffffff, SUN.intensity * Math.PI);
  sun.position.set(-SUN.direction[0] * 30, -SUN.direction[1] * 30, -SUN.direction[2] * 30);
  sun.castShadow = true;
  sun.shadow.mapSize.set(request.mapSize, request.mapSize);
  const reach = side + 3;
  Object.assign(sun.shadow.camera, { left: -reach, right: reach, bottom: -reach, top: reach, near: 1, far: 80 });
  sun.shadow.bias = -0.0005;
  scene.add(sun, sun.target);
  const floor = new THREE.Mesh(
    new THREE.PlaneGeometry(side * 2 + 4, side * 2 + 4).rotateX(-Math.PI / 2),
    new THREE.MeshPhongMaterial({ color: 0xffffff }),
  );
  floor.receiveShadow = true;
  scene.add(floor);
  const mixers: THREE.AnimationMixer[] = [];
  for (let i = 0; i < request.count; i++) {
    const { x, z, phase } = barPlacement(i, request.count);
    const bones = Array.from({ length: JOINTS.count }, (_, j) => {
      const bone = new THREE.Bone();
      bone.name = `j${j}`;
      bone.position.y = j === 0 ? 0 : JOINTS.spacing;
      return bone;
    });
    for (let j = 1; j < bones.length; j++) bones[j - 1]!.add(bones[j]!);
    const skinned = request.rigid ? new THREE.Mesh(geometry, material) : new THREE.SkinnedMesh(geometry, material);
    skinned.position.set(x, 0, z);
    skinned.castShadow = true;
    skinned.receiveShadow = true;
    skinned.add(bones[0]!);
    skinned.updateMatrixWorld(true);
    if (skinned instanceof THREE.SkinnedMesh) skinned.bind(new THREE.Skeleton(bones));
    scene.add(skinned);
    const rotations = swingRotations(phase);
    const clip = new THREE.AnimationClip(
      'swing',
      2,
      bones.map((b) => new THREE.QuaternionKeyframeTrack(`${b.name}.quaternion`, SWING_TIMES, rotations)),
    );
    const mixer = new THREE.AnimationMixer(skinned);
    mixer.clipAction(clip).play();
    mixers.push(mixer);
  }
  const view = cameraFor(request.count);
  const camera = new THREE.PerspectiveCamera((0.8 * 180) / Math.PI, 1, 0.5, 200);
  camera.position.set(...view.position);
  camera.lookAt(...view.target);
  const gl = renderer.getContext();
  const pixel = new Uint8Array(4);
  return {
    frame: () => {
      for (const mixer of mixers) mixer.update(DT);
      renderer.render(scene, camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    },
    phases: {
      update: () => {
        for (const mixer of mixers) mixer.update(DT);
      },
      render: () => renderer.render(scene, camera),
      wait: () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel),
    },
    explain: () => '',
    pixels: () => {
      for (const mixer of mixers) mixer.update(DT);
      renderer.render(scene, camera);
      const all = new Uint8Array(request.size * request.size * 4);
      gl.readPixels(0, 0, request.size, request.size, gl.RGBA, gl.UNSIGNED_BYTE, all);
      return all;
    },
    drawCalls: () => renderer.info.render.calls,
    dispose: () => {
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

window.skinningBench = {
  info: webglRenderer,
  time(request) {
    const effectgraph = prepareEffectgraph(request);
    const three = prepareThree(request);
    try {
      const samples = timeInterleaved(
        { effectgraph: effectgraph.frame, three: three.frame },
        { warmup: request.warmup, rounds: request.rounds, framesPerRound: request.framesPerRound, rotate: true },
      );
      return {
        samples,
        drawCalls: { effectgraph: effectgraph.drawCalls(), three: three.drawCalls() },
        frames: { effectgraph: toBase64(effectgraph.pixels()), three: toBase64(three.pixels()) },
      };
    } finally {
      effectgraph.dispose();
      three.dispose();
    }
  },
};
