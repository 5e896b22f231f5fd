/**
 * The frames the transparency benchmark times, the same on both backends: one renderer
 * per setting on one device, timed interleaved (bench/frame-timer.ts), each frame ended
 * by a 1-pixel readback; then each setting's last image and explanation.
 */
import type { GLDevice } from '../src/gl/device.js';
import { Renderer } from '../src/renderer.js';
import { timeInterleaved, type TimedFrame } from './frame-timer.js';
import {
  transparencyBenchCamera,
  transparencyBenchScene,
  transparencySettingsMeasured,
} from './transparency-scenes.js';

/** How many frames to time. */
export interface TransparencyTiming {
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
}

/** What one backend measured per setting label. */
export interface TransparencyFrames {
  readonly samples: Record<string, number[]>;
  /** RGBA8 in GL row order. */
  readonly images: Record<string, Uint8Array>;
  readonly explanations: Record<string, string>;
  readonly drawCalls: Record<string, number>;
}

/** The label the three.js twin of sorted transparency is timed and reported under. */
export const threeLabel = 'three.js';

/** Another renderer's frame timed among the settings (the three.js twin in Chromium). */
export interface PeerFrame {
  /** Draws a frame and reads one pixel back. */
  readonly frame: TimedFrame;
  /** Its last frame, RGBA8 in GL row order. */
  image(): Uint8Array;
  drawCalls(): number;
}

/**
 * Times every measured setting on `device` (its size is the image size), and `peers`
 * interleaved with them under their own labels. In a browser,
 * `nextFrame` waits for an animation frame: adaptive peeling's queries answer only in a
 * later task, so it is rendered frame by frame until they have (at most 60 frames)
 * before the timed frames, which then show its steady state.
 */
export async function timeTransparencySettings(
  device: GLDevice,
  timing: TransparencyTiming,
  nextFrame?: () => Promise<void>,
  peers: Readonly<Record<string, PeerFrame>> = {},
): Promise<TransparencyFrames> {
  const runs = transparencySettingsMeasured.map((m) => ({
    ...m,
    renderer: new Renderer(device),
    scene: transparencyBenchScene(m.settings),
  }));
  const pixel = new Uint8Array(4);
  try {
    if (nextFrame) {
      for (const r of runs.filter((x) => x.settings.layers === 'adaptive')) {
        for (let i = 0; i < 60; i++) {
          r.renderer.render(r.scene, transparencyBenchCamera);
          if (/the last answer had/.test(r.renderer.explain())) break;
          await nextFrame();
        }
      }
    }
    const frames: Record<string, TimedFrame> = Object.fromEntries(
      runs.map((r) => [
        r.label,
        () => {
          r.renderer.render(r.scene, transparencyBenchCamera);
          device.gl.readPixels(0, 0, 1, 1, device.gl.RGBA, device.gl.UNSIGNED_BYTE, pixel);
        },
      ]),
    );
    for (const [label, peer] of Object.entries(peers)) frames[label] = peer.frame;
    // Rotated, so that the three.js twin (timed last) does not always follow the heaviest settings.
    const samples = timeInterleaved(frames, { ...timing, rotate: true });
    const images: Record<string, Uint8Array> = {},
      explanations: Record<string, string> = {},
      drawCalls: Record<string, number> = {};
    for (const r of runs) {
      r.renderer.render(r.scene, transparencyBenchCamera);
      images[r.label] = device.readPixels();
      explanations[r.label] = r.renderer.explain();
      drawCalls[r.label] = r.renderer.stats.drawCalls;
    }
    for (const [label, peer] of Object.entries(peers)) {
      images[label] = peer.image();
      explanations[label] = '';
      drawCalls[label] = peer.drawCalls();
    }
    return { samples, images, explanations, drawCalls };
  } finally {
    for (const r of runs) r.renderer.dispose();
  }
}
