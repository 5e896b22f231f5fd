/**
 * Browser side of the transparency benchmark: the same settings and frames as on
 * headless-gl (bench/transparency-frame.ts), on one canvas in Chromium. Driven by
 * bench/transparency-bench.ts through `window.transparencyBench`. Adaptive peeling runs
 * on frame-lagged occlusion queries here; the warm-up frames let them answer.
 */
import { createBrowserDevice } from '../src/gl/browser-context.js';
import { timeTransparencySettings, type TransparencyTiming } from './transparency-frame.js';
import { toBase64 } from './page-helpers.js';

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

window.transparencyBench = {
  info: () => device.capabilities.renderer,
  time: async (request) => {
    device.resize(request.width, request.height);
    const frames = await timeTransparencySettings(
      device,
      request,
      () => new Promise((resolve) => requestAnimationFrame(() => resolve())),
    );
    return { ...frames, images: Object.fromEntries(Object.entries(frames.images).map(([k, v]) => [k, toBase64(v)])) };
  },
};
