/**
 * The sub-frames of the accumulating effects: for sample `i`, the camera to
 * render with and, for motion blur, the time to pose the scene at. Samples follow
 * deterministic low-discrepancy sequences, so a frame is reproducible and progressive
 * refinement continues where the last frame stopped.
 */
import { DepthOfField, MotionBlur, Supersampling, type AccumulationEffect } from '../../scene/accumulation-effects.js';
import type { Camera } from '../../scene/camera.js';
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

/**
 * The mean of the first `n` samples (none for n = 0). A short prefix of a Halton sequence
 * is off-centre — 4 pixel samples average (−0.09, −0.11) px — which would shift the whole
 * image; a fixed count of pixel samples is therefore centred (4 samples: RMSE against
 * 4x4 downsampling 2.37 -> 1.11). Progressive refinement keeps the plain sequence, whose
 * mean tends to the centre as it grows. Lens samples are not centred: measured, that
 * made depth of field slightly worse (4 samples 4.52 -> 4.75 against 256).
 */
function centre(sample: (i: number) => [number, number], n: number): [number, number] {
  let x = 0,
    y = 0;
  for (let i = 0; i < n; i++) {
    const [sx, sy] = sample(i);
    x += sx / n;
    y += sy / n;
  }
  return [x, y];
}

/** The sub-frames of `effect` seen by `camera` on a `width`×`height` image. */
export function subFramesOf(effect: AccumulationEffect, camera: Camera, width: number, height: number): SubFrames {
  const none = () => {};
  if (effect instanceof DepthOfField) {
    const radius = effect.aperture / 2,
      focus = effect.focusDistance;
    return {
      count: effect.samples,
      pose: none,
      finish: none,
      camera: (i) => {
        const [u, v] = lensSample(i);
        return new OffsetCamera(camera, { eye: [u * radius, v * radius], focus });
      },
      description: `the eye moved over a lens of diameter ${effect.aperture} (Halton samples on a concentric disc), frusta sheared to keep the plane at distance ${focus} fixed`,
    };
  }
  if (effect instanceof Supersampling) {
    const n = effect.progressive ? 0 : effect.samples;
    const [cx, cy] = centre(pixelSample, n);
    return {
      count: effect.samples,
      pose: none,
      finish: none,
      camera: (i) => {
        const [x, y] = pixelSample(i);
        return new OffsetCamera(camera, { shift: [(2 * (x - cx)) / width, (2 * (y - cy)) / height] });
      },
      description: `the image shifted by sub-pixel offsets (Halton samples in the pixel${n > 0 ? ', centred' : ''})`,
    };
  }
  if (effect instanceof MotionBlur) {
    const at = effect.at;
    if (!at) {
      return {
        count: 1,
        pose: none,
        finish: none,
        camera: () => camera,
        description: 'once: no at(t) callback poses the scene, so it is the same at every time of the shutter',
      };
    }
    const n = effect.samples,
      shutter = effect.shutter;
    return {
      count: n,
      camera: () => camera,
      // Times at the centres of n equal slices of the open shutter.
      pose: (i) => at((shutter * (i + 0.5)) / n),
      finish: () => at(0),
      description: `the scene posed by at(t) at ${n} times spread over the shutter [0, ${shutter})`,
    };
  }
  throw new TypeError(`${effect.label()}: no technique makes the sub-frames of this effect`);
}
