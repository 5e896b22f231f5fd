/**
 * The headless-gl backend (Node, ANGLE on Mesa llvmpipe; needs an X display, which
 * bench/run.mjs provides). effectgraph runs interleaved with the raw WebGL2 loop
 * (bench/raw-scene.ts); three.js is not run here: its peer figures come from
 * Chromium, where all three share one session.
 */
import { createRequire } from 'node:module';
import { createHeadlessDevice } from '../src/node.js';
import type { BenchBackend } from './backend.js';
import { effectgraphFrame, timeKnobValue } from './effectgraph-frame.js';
import { timeInterleavedOn } from './frame-timer.js';
import { rawFrame } from './raw-scene.js';
import { benchScene } from './scenes.js';

/** The process's CPU time (user and system, every thread), ms. */
function processCpuMs(): number {
  const { user, system } = process.cpuUsage();
  return (user + system) / 1000;
}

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
    renderers: ['effectgraph', 'raw'],
    timeScene: async (request) => {
      const spec = benchScene(request.scene);
      const device = createHeadlessDevice(request.width, request.height);
      // The raw loop gets a context of its own, so neither sees the other's GL state.
      const rawDevice = createHeadlessDevice(request.width, request.height);
      const run = effectgraphFrame(device, spec);
      const raw = rawFrame(rawDevice.gl, spec, request.width, request.height);
      try {
        // Rotated, so neither renderer always follows the other; the CPU clock is steadier than the wall's under load.
        const samples = timeInterleavedOn(
          { effectgraph: run.frame, raw: raw.frame },
          { ...request, rotate: true },
          processCpuMs,
        );
        return [
          {
            renderer: 'effectgraph',
            samples: samples.effectgraph.wall,
            cpuSamples: samples.effectgraph.clock,
            figures: run.figures(),
            image: Buffer.from(run.image()).toString('base64'),
          },
          {
            renderer: 'raw',
            samples: samples.raw.wall,
            cpuSamples: samples.raw.clock,
            figures: raw.figures(),
            image: Buffer.from(raw.image()).toString('base64'),
          },
        ];
      } finally {
        run.dispose();
        raw.dispose();
        device.dispose();
        rawDevice.dispose();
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
