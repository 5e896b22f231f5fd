/** The records the benchmark produces and the messages between its Node side and the bench page. */
import type { TimeSummary } from './frame-timer.js';
import type { FrameSetup } from './knobs.js';

/** Where a run happened: headless-gl under Node, or Chromium (SwiftShader). */
export type Backend = 'node' | 'chromium';

/** Whose renderer drew the frames: the library, three.js, or the hand-written raw WebGL2 loop (bench/raw-scene.ts). */
export type RendererName = 'effectgraph' | 'three' | 'raw';

/** What one frame did, as the renderer reports it. */
export interface FrameFigures {
  readonly passes: number;
  readonly drawCalls: number;
  readonly programs: number;
  readonly triangles: number;
  /** effectgraph: `device.resources.byteSize()`; three: vertex and index bytes of the scene's geometries. */
  readonly gpuBytes: number;
  /** three: `renderer.info.memory.geometries`; effectgraph: `device.resources.count()`. */
  readonly gpuObjects: number;
}

/** One scene × backend × renderer. */
export interface SceneRun extends TimeSummary, FrameFigures {
  /** headless-gl: the median of the process's CPU time per frame, ms. */
  readonly cpuMedian?: number;
  readonly scene: string;
  readonly backend: Backend;
  readonly renderer: RendererName;
  readonly width: number;
  readonly height: number;
}

/** One knob value × backend: its time and its error against the reference image. */
export interface KnobRun extends TimeSummary {
  readonly technique: string;
  readonly knob: string;
  readonly value: string;
  readonly setup: FrameSetup;
  readonly backend: Backend;
  readonly scene: string;
  readonly width: number;
  readonly height: number;
  /** RMSE over RGB, 0..255, against the reference. */
  readonly rmse: number;
  /** Mean CIE76 ΔE over all pixels (1 ≈ just noticeable). */
  readonly meanDeltaE: number;
  /** Fraction of pixels pixelmatch (t = 0.1) counts as different; it excuses pixels it classifies as anti-aliasing. */
  readonly mismatchFraction: number;
}

/** What the bench page is asked to time: some renderers on one scene, side by side. */
export interface SceneRequest {
  readonly scene: string;
  readonly width: number;
  readonly height: number;
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
  readonly renderers: readonly RendererName[];
}

/** The frame times and figures of one renderer, and its last frame (RGBA8, GL row order, base64 on the wire). */
export interface RendererTiming {
  readonly renderer: RendererName;
  readonly samples: readonly number[];
  /** headless-gl: the process's CPU time of each timed frame, ms (its rasteriser's threads included). */
  readonly cpuSamples?: readonly number[];
  readonly figures: FrameFigures;
  readonly image: string;
}

/** What the bench page is asked to do for one knob value (effectgraph only). */
export interface KnobRequest {
  readonly scene: string;
  readonly width: number;
  readonly height: number;
  readonly setup: FrameSetup;
  readonly warmup: number;
  readonly frames: number;
}

/** Frame times of a knob value and its image at output size (RGBA8, GL row order). */
export interface KnobTiming {
  readonly samples: readonly number[];
  readonly pixels: Uint8Array;
}

/** The same, as it crosses the puppeteer boundary. */
export interface KnobTimingWire {
  readonly samples: readonly number[];
  /** Base64 of the RGBA8 bytes. */
  readonly pixels: string;
}

/** Which GL stack a backend ran on. */
export interface BackendInfo {
  readonly backend: Backend;
  readonly renderer: string;
  readonly version: string;
  /** Whether a context asked for `antialias: true` gets a multisampled drawing buffer. */
  readonly multisample: boolean;
}

/** A knob value a backend cannot render, and why. */
export interface SkippedKnobValue {
  readonly technique: string;
  readonly knob: string;
  readonly value: string;
  readonly backend: Backend;
  readonly reason: string;
}
