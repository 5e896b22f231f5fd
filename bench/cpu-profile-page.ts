/**
 * Browser side of the CPU profile (bench/cpu-profile-bench.ts): effectgraph and
 * three.js draw one bench scene on their own canvases; each `render()` call is timed
 * with `performance.now()` (the JavaScript and GL calls that issue the frame, not the
 * GPU work behind them), and a 1-pixel readback ends every frame outside the timing.
 * Driven through `window.cpuProfile`.
 */
import * as THREE from 'three';
import { Renderer, createBrowserDevice } from '../src/index.js';
import { canvas } from './page-helpers.js';
import { benchScene, effectgraphScene } from './scenes.js';
import { threeScene } from './three-scene.js';

/** One renderer's CPU times per `render()` call, in ms. */
export interface RenderCpuTiming {
  readonly renderer: 'effectgraph' | 'three';
  readonly samples: readonly number[];
}

declare global {
  interface Window {
    cpuProfile: {
      /** Draws `warmup` then `frames` frames of `scene` with `renderer` and returns its render() times. */
      time(scene: string, renderer: 'effectgraph' | 'three', warmup: number, frames: number): RenderCpuTiming;
    };
  }
}

function effectgraphFrames(scene: string): { render(): void; finish(): void; dispose(): void } {
  const device = createBrowserDevice(canvas(512, 512), { antialias: false });
  const renderer = new Renderer(device);
  const built = effectgraphScene(benchScene(scene));
  return {
    render: () => renderer.render(built.scene, built.camera),
    finish: () => device.readPixels(0, 0, 1, 1),
    dispose: () => {
      renderer.dispose();
      device.dispose();
    },
  };
}

function threeFrames(scene: string): { render(): void; finish(): void; dispose(): void } {
  const renderer = new THREE.WebGLRenderer({ canvas: canvas(512, 512), antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(512, 512, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  const built = threeScene(benchScene(scene), 1);
  const gl = renderer.getContext();
  const pixel = new Uint8Array(4);
  return {
    render: () => renderer.render(built.scene, built.camera),
    finish: () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel),
    dispose: () => {
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

window.cpuProfile = {
  time(scene, renderer, warmup, frames) {
    const run = renderer === 'effectgraph' ? effectgraphFrames(scene) : threeFrames(scene);
    try {
      const samples: number[] = [];
      for (let i = 0; i < warmup + frames; i++) {
        const start = performance.now();
        run.render();
        const end = performance.now();
        run.finish();
        if (i >= warmup) samples.push(end - start);
      }
      return { renderer, samples };
    } finally {
      run.dispose();
    }
  },
};
