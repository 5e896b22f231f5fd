/**
 * The headless-gl backend (Node, ANGLE on Mesa llvmpipe; needs an X display, which
 * bench/run.mjs provides). three.js is not run here: its peer figures come from
 * Chromium, where both libraries share one session.
 */
import { createRequire } from 'node:module';
import { createHeadlessDevice } from '../src/node.js';
import type { BenchBackend } from './backend.js';
import { effectgraphFrame, timeKnobValue } from './effectgraph-frame.js';
import { timeInterleaved } from './frame-timer.js';
import { benchScene } from './scenes.js';

/** Opens the headless-gl backend. */
export function openNodeBackend(): Promise<BenchBackend> {
  // headless-gl's strings say only "ANGLE" and "WebGL 1.0 stack-gl"; its package version says more.
  const glVersion = (createRequire(import.meta.url)('gl/package.json') as { version: string }).version;
  const probe = createHeadlessDevice(1, 1, { antialias: true });
  const { gl } = probe;
  const info = {
    backend: 'node' as const,
    renderer: `${String(gl.getParameter(gl.RENDERER))} on Mesa (headless-gl ${glVersion}, Xvfb)`,
    version: String(gl.getParameter(gl.VERSION)),
    multisample: gl.getContextAttributes()?.antialias === true && (gl.getParameter(gl.SAMPLES) as number) > 1,
  };
  probe.dispose();
  return Promise.resolve({
    info,
    renderers: ['effectgraph'],
    timeScene: async (request) => {
      const device = createHeadlessDevice(request.width, request.height);
      const run = effectgraphFrame(device, benchScene(request.scene));
      try {
        const samples = timeInterleaved({ effectgraph: run.frame }, request);
        return [
          {
            renderer: 'effectgraph',
            samples: samples.effectgraph,
            figures: run.figures(),
            image: Buffer.from(run.image()).toString('base64'),
          },
        ];
      } finally {
        run.dispose();
        device.dispose();
      }
    },
    timeKnob: async (request) => {
      const { supersample, antialias } = request.setup;
      const device = createHeadlessDevice(request.width * supersample, request.height * supersample, { antialias });
      try {
        return timeKnobValue(device, benchScene(request.scene), supersample, request);
      } finally {
        device.dispose();
      }
    },
    close: async () => {},
  });
}
