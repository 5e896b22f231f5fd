/**
 * One effectgraph frame as the harness times it, on either backend: render, then a
 * 1-pixel readback so the time covers the GPU work. Also renders a knob value's image
 * at output size.
 */
import { Renderer } from '../src/index.js';
import type { GLDevice } from '../src/extend.js';
import { boxDownsample } from './downsample.js';
import { timeFrames, type TimedFrame } from './frame-timer.js';
import type { FrameFigures } from './records.js';
import { effectgraphScene, type BenchScene } from './scenes.js';

/** A renderer bound to one scene on one device. */
export interface EffectgraphFrame {
  readonly frame: TimedFrame;
  /** Figures of the last frame. */
  figures(): FrameFigures;
  /** The last frame's pixels. */
  image(): Uint8Array;
  dispose(): void;
}

/** Prepares `spec` for timing on `device`. */
export function effectgraphFrame(device: GLDevice, spec: BenchScene): EffectgraphFrame {
  const renderer = new Renderer(device);
  const { scene, camera } = effectgraphScene(spec);
  return {
    frame: () => {
      renderer.render(scene, camera);
      device.readPixels(0, 0, 1, 1);
    },
    figures: () => ({ ...renderer.stats, gpuBytes: device.resources.byteSize(), gpuObjects: device.resources.count() }),
    image: () => device.readPixels(),
    dispose: () => renderer.dispose(),
  };
}

/**
 * Times `frames` frames after `warmup` on a device `supersample ×` the output size,
 * then reads the whole image and filters it down to output size.
 */
export function timeKnobValue(
  device: GLDevice,
  spec: BenchScene,
  supersample: number,
  options: { warmup: number; frames: number },
): { samples: number[]; pixels: Uint8Array } {
  const run = effectgraphFrame(device, spec);
  try {
    timeFrames(run.frame, options.warmup);
    const samples = timeFrames(run.frame, options.frames);
    const pixels = boxDownsample(
      device.readPixels(0, 0, device.width, device.height),
      device.width,
      device.height,
      supersample,
    );
    return { samples, pixels };
  } finally {
    run.dispose();
  }
}
