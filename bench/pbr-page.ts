/**
 * Browser side of the PBR benchmark: the grid of spheres of bench/pbr-scenes.ts drawn
 * by effectgraph with Blinn-Phong, by effectgraph with `PBRShading`, and by three.js
 * with `MeshStandardMaterial`, each on its own canvas, timed interleaved in one
 * Chromium session; with an environment, effectgraph's `EnvironmentLight` and
 * three.js's PMREM of the same sky as an equirectangular `DataTexture`
 * (`scene.environment`). A frame ends with a 1-pixel readback. Driven by
 * bench/pbr-bench.ts via `window.pbrBench`.
 */
import * as THREE from 'three';
import { createBrowserDevice, Renderer } from '../src/index.js';
import { type TimedFrame, timeInterleaved } from './frame-timer.js';
import { canvas, toBase64, webglRenderer } from './page-helpers.js';
import {
  checkStorageSwapped,
  instrumentShaderSource,
  pbrProfileVariants,
  type ShaderEdit,
  type TextureStorageEdit,
} from './pbr-profile-variants.js';
import {
  ballArrays,
  effectgraphPbrScene,
  pbrBalls,
  POINT,
  type PbrShadingKind,
  SKY_SIZE,
  SUN,
  threeSky,
  VIEW,
} from './pbr-scenes.js';

/** One measurement. */
export interface PbrRequest {
  readonly environment: boolean;
  readonly size: number;
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
}

/** The three renderers of a run. */
export type PbrRenderer = 'blinn-phong' | 'pbr' | 'three';

/** Frame times and the last frame of each renderer. */
export interface PbrResult {
  readonly samples: Record<PbrRenderer, number[]>;
  /** The last frame of each (base64 RGBA8, GL row order). */
  readonly frames: Record<PbrRenderer, string>;
}

/** A PBR profile run: the variants of bench/pbr-profile-variants.ts to time. */
export interface PbrProfileRequest extends PbrRequest {
  readonly variants: readonly string[];
}

/** The last frame per variant, and the fragment sources of the shipped PBR program and three.js's. */
export interface PbrProfileResult {
  readonly frames: Record<string, string>;
  readonly sources: { readonly effectgraph: string; readonly three: string };
}

declare global {
  interface Window {
    pbrBench: {
      info(): string;
      time(request: PbrRequest): PbrResult;
      /** Prepares the variants of `request` for batches timed from outside (the CPU time of Chromium's processes). */
      openBatches(request: PbrProfileRequest): readonly string[];
      /** Draws `frames` frames of one prepared variant; returns their wall time, ms. */
      batch(variant: string, frames: number): number;
      /** The last frames and fragment sources of the prepared variants, which it then disposes. */
      closeBatches(): PbrProfileResult;
    };
  }
}

interface Prepared {
  readonly frame: TimedFrame;
  /** Every shader source the renderer's context compiled. */
  readonly sources: readonly string[];
  /** How many textures a storage edit allocated in its format instead (0 without one). */
  storageSwaps(): number;
  pixels(): Uint8Array;
  dispose(): void;
}

function prepareEffectgraph(
  shading: PbrShadingKind,
  request: PbrRequest,
  edits: readonly ShaderEdit[] = [],
  variant: string = shading,
  storage?: TextureStorageEdit,
  srgbCanvas = false,
): Prepared {
  const device = createBrowserDevice(canvas(request.size, request.size), { antialias: false });
  const { sources, storageSwaps } = instrumentShaderSource(
    device.gl,
    edits,
    variant,
    storage,
    // Blinn-Phong's standard program has no PBR light term.
    shading === 'pbr' ? undefined : 'vec3 blinnPhongTerm(',
    srgbCanvas,
  );
  const renderer = new Renderer(device);
  const { scene, camera } = effectgraphPbrScene(shading, request.environment);
  const pixel = new Uint8Array(4);
  return {
    sources,
    storageSwaps,
    frame: () => {
      renderer.render(scene, camera);
      device.gl.readPixels(0, 0, 1, 1, device.gl.RGBA, device.gl.UNSIGNED_BYTE, pixel);
    },
    pixels: () => {
      renderer.render(scene, camera);
      return device.readPixels();
    },
    dispose: () => {
      renderer.dispose();
      device.dispose();
    },
  };
}

function prepareThree(request: PbrRequest, edits: readonly ShaderEdit[] = [], variant = 'three'): Prepared {
  const renderer = new THREE.WebGLRenderer({ canvas: canvas(request.size, request.size), antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(request.size, request.size, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  renderer.setClearColor(new THREE.Color().setRGB(0.05, 0.05, 0.05, THREE.SRGBColorSpace), 1);
  const { sources } = instrumentShaderSource(
    renderer.getContext() as WebGL2RenderingContext,
    edits,
    variant,
    undefined,
    'BRDF_GGX',
  );
  const scene = new THREE.Scene();
  // effectgraph's light units are three.js's divided by π.
  const sun = new THREE.DirectionalLight(0xffffff, SUN.intensity * Math.PI);
  sun.position.set(-SUN.direction[0], -SUN.direction[1], -SUN.direction[2]);
  const point = new THREE.PointLight(0xffffff, POINT.intensity * Math.PI, 0, 2);
  point.position.set(...POINT.position);
  scene.add(sun, sun.target, point);
  let environment: THREE.Texture | undefined;
  if (request.environment) {
    const sky = new THREE.DataTexture(threeSky(), SKY_SIZE.width, SKY_SIZE.height, THREE.RGBAFormat, THREE.FloatType);
    sky.mapping = THREE.EquirectangularReflectionMapping;
    sky.magFilter = THREE.LinearFilter;
    sky.minFilter = THREE.LinearFilter;
    sky.needsUpdate = true;
    const pmrem = new THREE.PMREMGenerator(renderer);
    environment = pmrem.fromEquirectangular(sky).texture;
    pmrem.dispose();
    sky.dispose();
    scene.environment = environment;
  }
  const arrays = ballArrays();
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(arrays.positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(arrays.normals, 3));
  geometry.setIndex(new THREE.BufferAttribute(arrays.indices, 1));
  for (const b of pbrBalls()) {
    const material = new THREE.MeshStandardMaterial({
      color: new THREE.Color().setRGB(...b.color, THREE.SRGBColorSpace),
      metalness: b.metallic,
      roughness: b.roughness,
    });
    const mesh = new THREE.Mesh(geometry, material);
    mesh.position.set(b.x, b.y, 0);
    scene.add(mesh);
  }
  const camera = new THREE.PerspectiveCamera((VIEW.fovY * 180) / Math.PI, 1, VIEW.near, VIEW.far);
  camera.position.set(...VIEW.position);
  camera.lookAt(0, 0, 0);
  const gl = renderer.getContext();
  const pixel = new Uint8Array(4);
  return {
    sources,
    storageSwaps: () => 0,
    frame: () => {
      renderer.render(scene, camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    },
    pixels: () => {
      renderer.render(scene, camera);
      const all = new Uint8Array(request.size * request.size * 4);
      gl.readPixels(0, 0, request.size, request.size, gl.RGBA, gl.UNSIGNED_BYTE, all);
      return all;
    },
    dispose: () => {
      environment?.dispose();
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

window.pbrBench = {
  info: webglRenderer,
  time(request) {
    const prepared = {
      'blinn-phong': prepareEffectgraph('blinn-phong', request),
      pbr: prepareEffectgraph('pbr', request),
      three: prepareThree(request),
    };
    try {
      const samples = timeInterleaved(
        { 'blinn-phong': prepared['blinn-phong'].frame, pbr: prepared.pbr.frame, three: prepared.three.frame },
        { warmup: request.warmup, rounds: request.rounds, framesPerRound: request.framesPerRound, rotate: true },
      );
      return {
        samples,
        frames: {
          'blinn-phong': toBase64(prepared['blinn-phong'].pixels()),
          pbr: toBase64(prepared.pbr.pixels()),
          three: toBase64(prepared.three.pixels()),
        },
      };
    } finally {
      for (const p of Object.values(prepared)) p.dispose();
    }
  },
  openBatches(request) {
    for (const p of Object.values(batches)) p.dispose();
    batches = {};
    prepareVariants(request, batches);
    return Object.keys(batches);
  },
  batch(variant, frames) {
    const p = batches[variant];
    if (!p) throw new Error(`PBR profile: no prepared variant "${variant}"`);
    const start = performance.now();
    for (let i = 0; i < frames; i++) p.frame();
    return performance.now() - start;
  },
  closeBatches() {
    try {
      return framesAndSources(batches);
    } finally {
      for (const p of Object.values(batches)) p.dispose();
      batches = {};
    }
  },
};

/** The variants prepared by openBatches(). */
let batches: Record<string, Prepared> = {};

function prepareVariants(request: PbrProfileRequest, into: Record<string, Prepared>): void {
  for (const v of pbrProfileVariants.filter((p) => request.variants.includes(p.name))) {
    const wanted = v.environment === 'both' || (v.environment === 'with') === request.environment;
    if (!wanted) continue;
    into[v.name] =
      v.renderer === 'three'
        ? prepareThree(request, v.edits, v.name)
        : prepareEffectgraph(v.renderer, request, v.edits, v.name, v.storage, v.srgbCanvas);
  }
}

function framesAndSources(prepared: Record<string, Prepared>): PbrProfileResult {
  const frames = Object.fromEntries(Object.entries(prepared).map(([name, p]) => [name, toBase64(p.pixels())]));
  for (const v of pbrProfileVariants) if (prepared[v.name]) checkStorageSwapped(v, prepared[v.name]!.storageSwaps());
  // The fragment stages: the PBR program's (it defines surfaceLightTerm) and three.js's standard material's.
  const fragment = (p: Prepared | undefined, marker: string) =>
    p?.sources.find((s) => s.includes(marker) && !s.includes('gl_Position')) ?? '';
  return {
    frames,
    sources: {
      effectgraph: fragment(prepared.pbr, 'vec3 surfaceLightTerm('),
      three: fragment(prepared.three, 'BRDF_GGX'),
    },
  };
}
