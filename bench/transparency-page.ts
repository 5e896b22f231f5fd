/**
 * Browser side of the transparency benchmark: the same settings and frames as on
 * headless-gl (bench/transparency-frame.ts), on one canvas in Chromium, and the three.js
 * twin of sorted transparency (bench/transparency-three-scene.ts) on a canvas of its own,
 * timed interleaved with them. Driven by bench/transparency-bench.ts through
 * `window.transparencyBench`. Adaptive peeling runs on frame-lagged occlusion queries
 * here; the warm-up frames let them answer.
 */
import * as THREE from 'three';
import { createBrowserDevice } from '../src/gl/browser-context.js';
import { threeLabel, timeTransparencySettings, type PeerFrame, type TransparencyTiming } from './transparency-frame.js';
import { canvas as newCanvas, toBase64 } from './page-helpers.js';
import { threeTransparencyScene } from './transparency-three-scene.js';

declare global {
  interface Window {
    transparencyBench: {
      info(): string;
      /** Frame times per setting, and each setting's last image (base64 RGBA8, GL row order) and explanation. */
      time(request: TransparencyTiming & { width: number; height: number }): Promise<{
        samples: Record<string, number[]>;
        images: Record<string, string>;
        explanations: Record<string, string>;
        drawCalls: Record<string, number>;
      }>;
    };
  }
}

const canvas = document.createElement('canvas');
document.body.append(canvas);
const device = createBrowserDevice(canvas, { antialias: false });

/** three.js's sorted transparency on its own canvas of the same size, sRGB output, not antialiased. */
function threePeer(width: number, height: number): PeerFrame & { dispose(): void } {
  const renderer = new THREE.WebGLRenderer({ canvas: newCanvas(width, height), antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  const twin = threeTransparencyScene(width / height);
  const gl = renderer.getContext();
  const pixel = new Uint8Array(4);
  return {
    frame: () => {
      renderer.render(twin.scene, twin.camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    },
    image: () => {
      renderer.render(twin.scene, twin.camera);
      const pixels = new Uint8Array(width * height * 4);
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      return pixels;
    },
    drawCalls: () => renderer.info.render.calls,
    dispose: () => {
      twin.dispose();
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

window.transparencyBench = {
  info: () => device.capabilities.renderer,
  time: async (request) => {
    device.resize(request.width, request.height);
    const three = threePeer(request.width, request.height);
    try {
      const frames = await timeTransparencySettings(
        device,
        request,
        () => new Promise((resolve) => requestAnimationFrame(() => resolve())),
        { [threeLabel]: three },
      );
      return { ...frames, images: Object.fromEntries(Object.entries(frames.images).map(([k, v]) => [k, toBase64(v)])) };
    } finally {
      three.dispose();
    }
  },
};
