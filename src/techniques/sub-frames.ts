/**
 * The sub-frames of the accumulating effects (§3.5): for sample `i`, the camera to
 * render with and, for motion blur, the time to pose the scene at. Samples follow
 * deterministic low-discrepancy sequences, so a frame is reproducible and progressive
 * refinement continues where the last frame stopped.
 */
import { DepthOfField, MotionBlur, Supersampling, type AccumulationEffect } from '../scene/accumulation-effects.js';
import type { Camera } from '../scene/camera.js';
import { OffsetCamera } from './offset-camera.js';
import { lensSample, pixelSample } from './sample-patterns.js';

/** How an accumulating effect makes its sub-frames. */
export interface SubFrames {
  /** Sub-frames of one frame (motion blur without a posing callback needs only one). */
  readonly count: number;
  /** The camera of sub-frame `i`. */
  camera(i: number): Camera;
  /** Poses the scene for sub-frame `i` (motion blur); nothing for the others. */
  pose(i: number): void;
  /** Restores the scene after the last sub-frame. */
  finish(): void;
  /** What the sub-frames are, for `explain()`. */
  readonly description: string;
}

/** The sub-frames of `effect` seen by `camera` on a `width`×`height` image. */
export function subFramesOf(effect: AccumulationEffect, camera: Camera, width: number, height: number): SubFrames {
  const none = () => {};
  if (effect instanceof DepthOfField) {
    const radius = effect.aperture / 2, focus = effect.focusDistance;
    return {
      count: effect.samples, pose: none, finish: none,
      camera: (i) => {
        const [u, v] = lensSample(i);
        return new OffsetCamera(camera, { eye: [u * radius, v * radius], focus });
      },
      description: `the eye moved over a lens of diameter ${effect.aperture} (Halton samples on a concentric disc), frusta sheared to keep the plane at distance ${focus} fixed`,
    };
  }
  if (effect instanceof Supersampling) {
    return {
      count: effect.samples, pose: none, finish: none,
      camera: (i) => {
        const [x, y] = pixelSample(i);
        return new OffsetCamera(camera, { shift: [(2 * x) / width, (2 * y) / height] });
      },
      description: 'the image shifted by sub-pixel offsets (Halton samples in the pixel)',
    };
  }
  if (effect instanceof MotionBlur) {
    const at = effect.at;
    if (!at) {
      return { count: 1, pose: none, finish: none, camera: () => camera, description: 'once: no at(t) callback poses the scene, so it is the same at every time of the shutter' };
    }
    const n = effect.samples, shutter = effect.shutter;
    return {
      count: n, camera: () => camera,
      // Times at the centres of n equal slices of the open shutter.
      pose: (i) => at((shutter * (i + 0.5)) / n),
      finish: () => at(0),
      description: `the scene posed by at(t) at ${n} times spread over the shutter [0, ${shutter})`,
    };
  }
  throw new TypeError(`${effect.label()}: no technique makes the sub-frames of this effect`);
}
