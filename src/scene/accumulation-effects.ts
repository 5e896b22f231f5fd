/**
 * Global effects that evaluate the scene several times and combine the images: depth of field, supersampling, stereo and motion blur. Each renders what
 * stands before it in the scene's effect list once per sub-frame — with a jittered
 * camera, an eye offset or the scene posed at another time — so they nest: a
 * `DepthOfField` before a `Supersampling` is blurred per supersample.
 */
import { GlobalEffect } from './global-effects.js';
import type { NodeOptions } from './node.js';
import {
  booleanValue,
  integerInRange,
  invalid,
  knownOptions,
  nonNegativeNumber,
  oneOf,
  positiveNumber,
} from './validation.js';

/** Most sub-frames one effect may ask for in a frame. */
export const MAX_SAMPLES = 4096;

/** Options shared by the accumulating effects. */
export interface AccumulationOptions extends NodeOptions {
  /** Sub-frames per frame, an integer in [1, 4096]. */
  samples?: number;
  /**
   * Refine over several frames while nothing changes: each frame adds `samples` more
   * sub-frames to the image, up to `maxSamples`, and starts again when the scene (its
   * deep version), the camera or the image size changes. Default false.
   */
  progressive?: boolean;
  /** In progressive mode, the sub-frames after which refinement stops; default 256. */
  maxSamples?: number;
}

/** An effect that averages sub-frames, optionally refining over frames. */
export abstract class AccumulationEffect extends GlobalEffect {
  #samples: number;
  readonly #progressive: boolean;
  readonly #maxSamples: number;

  constructor(options: AccumulationOptions, defaultSamples: number) {
    super(options);
    this.#samples = integerInRange(this, 'samples', options.samples ?? defaultSamples, 1, MAX_SAMPLES);
    this.#progressive = booleanValue(this, 'progressive', options.progressive ?? false);
    this.#maxSamples = integerInRange(this, 'maxSamples', options.maxSamples ?? 256, 1, 1 << 20);
  }

  /** Sub-frames per frame. */
  get samples(): number {
    return this.#samples;
  }

  set samples(value: number) {
    this.#samples = integerInRange(this, 'samples', value, 1, MAX_SAMPLES);
    this.touch();
  }

  /** Whether the image refines over frames. */
  get progressive(): boolean {
    return this.#progressive;
  }

  /** Sub-frames after which progressive refinement stops. */
  get maxSamples(): number {
    return this.#maxSamples;
  }
}

const accumulationKeys = ['name', 'samples', 'progressive', 'maxSamples'];

/** How depth of field is made. */
export type DepthOfFieldMode = 'accumulation' | 'image';

/** Options of `DepthOfField`. */
export interface DepthOfFieldOptions extends AccumulationOptions {
  /** Lens diameter in world units (0 = pinhole, all in focus); default 0.1. */
  aperture?: number;
  /** Distance from the eye, along the view direction, of the plane in focus; default 5. */
  focusDistance?: number;
  /**
   * `accumulation` (default) renders the scene once per lens sample with the eye moved
   * over the lens and the frustum sheared so the focus plane stays put (exact);
   * `image` renders it once and blurs each pixel by its circle of confusion, computed
   * from the depth buffer (fast, approximate at depth edges).
   */
  mode?: DepthOfFieldMode;
}

/** Depth of field of a thin lens: only the plane at `focusDistance` is sharp. */
export class DepthOfField extends AccumulationEffect {
  #aperture: number;
  #focusDistance: number;
  readonly #mode: DepthOfFieldMode;

  constructor(options: DepthOfFieldOptions = {}) {
    super(options, 16);
    knownOptions(this, options, [...accumulationKeys, 'aperture', 'focusDistance', 'mode'], {
      radius: 'give the lens diameter as aperture',
    });
    this.#aperture = nonNegativeNumber(this, 'aperture', options.aperture ?? 0.1);
    this.#focusDistance = positiveNumber(this, 'focusDistance', options.focusDistance ?? 5);
    this.#mode = oneOf(this, 'mode', options.mode ?? 'accumulation', ['accumulation', 'image']);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'DepthOfField';
  }

  /** Lens diameter in world units. */
  get aperture(): number {
    return this.#aperture;
  }

  set aperture(value: number) {
    this.#aperture = nonNegativeNumber(this, 'aperture', value);
    this.touch();
  }

  /** Distance of the plane in focus. */
  get focusDistance(): number {
    return this.#focusDistance;
  }

  set focusDistance(value: number) {
    this.#focusDistance = positiveNumber(this, 'focusDistance', value);
    this.touch();
  }

  /** How the blur is made. */
  get mode(): DepthOfFieldMode {
    return this.#mode;
  }
}

/** Options of `Supersampling`. */
export type SupersamplingOptions = AccumulationOptions;

/** Antialiasing by accumulation: the scene rendered with sub-pixel offsets and averaged. */
export class Supersampling extends AccumulationEffect {
  constructor(options: SupersamplingOptions = {}) {
    super(options, 8);
    knownOptions(this, options, accumulationKeys);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Supersampling';
  }
}

/**
 * What `MotionBlur` calls to pose the scene: `t` runs over the shutter interval in
 * [0, 1) of one frame. The application moves its nodes as they stand at that time;
 * after the last sub-frame the effect calls `at(0)`, so the scene is left as it was
 * posed for the frame.
 */
export type PoseAtTime = (t: number) => void;

/** How motion blur is made. */
export type MotionBlurMode = 'accumulation' | 'geometry';

/** Options of `MotionBlur`. */
export interface MotionBlurOptions extends AccumulationOptions {
  /**
   * `accumulation` (default): the scene rendered at `samples` times over the shutter and
   * averaged (exact). `geometry`: the two-pass variant — the scene
   * rendered once at t = 0, then each moving shape drawn again as translucent geometry
   * stretched by a vertex program from its pose at t = 0 to its pose at t = shutter,
   * carrying its own colour and fading along the motion (one scene evaluation;
   * `samples` is not used). It must be the first effect of the list.
   */
  mode?: MotionBlurMode;
  /** Fraction of the frame the shutter is open, in (0, 1]; default 0.5. */
  shutter?: number;
  /**
   * Poses the scene for time `t`. Without it (a scene file) every sub-frame shows the
   * same scene, so the effect renders it once and `explain()` says why.
   */
  at?: PoseAtTime;
}

/** Motion blur by accumulation over time: sub-frames at times spread over the shutter. */
export class MotionBlur extends AccumulationEffect {
  readonly #shutter: number;
  readonly #mode: MotionBlurMode;
  readonly #at: PoseAtTime | undefined;

  constructor(options: MotionBlurOptions = {}) {
    super(options, 8);
    knownOptions(this, options, [...accumulationKeys, 'shutter', 'at', 'mode']);
    this.#mode = oneOf(this, 'mode', options.mode ?? 'accumulation', ['accumulation', 'geometry']);
    if (this.progressive)
      invalid(this, 'progressive', 'false: posing the scene changes it, so refinement would restart every frame', true);
    const shutter = options.shutter ?? 0.5;
    if (typeof shutter !== 'number' || !(shutter > 0 && shutter <= 1))
      invalid(this, 'shutter', 'number in (0,1]', shutter);
    this.#shutter = shutter;
    if (options.at !== undefined && typeof options.at !== 'function')
      invalid(this, 'at', 'a function (t) => void', options.at);
    this.#at = options.at;
  }

  /** @inheritdoc */
  get kind(): string {
    return 'MotionBlur';
  }

  /** Fraction of the frame the shutter is open. */
  get shutter(): number {
    return this.#shutter;
  }

  /** How the blur is made. */
  get mode(): MotionBlurMode {
    return this.#mode;
  }

  /** The application's posing callback, if any. */
  get at(): PoseAtTime | undefined {
    return this.#at;
  }
}

/** How the two eyes' images are shown. */
export type StereoMode = 'anaglyph' | 'side-by-side';

/** Options of `Stereo`. */
export interface StereoOptions extends NodeOptions {
  /**
   * `anaglyph` (default): red/cyan, the left eye's red with the right eye's green and
   * blue; `side-by-side`: the left eye in the left half, the right in the right half.
   */
  mode?: StereoMode;
  /** Distance between the eyes in world units; default 0.065. */
  eyeSeparation?: number;
  /** Distance of the zero-parallax plane (where the views coincide); default 5. */
  convergence?: number;
}

/** Stereo pairs with off-axis frusta converging at `convergence` (no toe-in). */
export class Stereo extends GlobalEffect {
  readonly #mode: StereoMode;
  #eyeSeparation: number;
  #convergence: number;

  constructor(options: StereoOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'mode', 'eyeSeparation', 'convergence']);
    this.#mode = oneOf(this, 'mode', options.mode ?? 'anaglyph', ['anaglyph', 'side-by-side']);
    this.#eyeSeparation = nonNegativeNumber(this, 'eyeSeparation', options.eyeSeparation ?? 0.065);
    this.#convergence = positiveNumber(this, 'convergence', options.convergence ?? 5);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Stereo';
  }

  /** How the pair is shown. */
  get mode(): StereoMode {
    return this.#mode;
  }

  /** Distance between the eyes. */
  get eyeSeparation(): number {
    return this.#eyeSeparation;
  }

  set eyeSeparation(value: number) {
    this.#eyeSeparation = nonNegativeNumber(this, 'eyeSeparation', value);
    this.touch();
  }

  /** Distance of the zero-parallax plane. */
  get convergence(): number {
    return this.#convergence;
  }

  set convergence(value: number) {
    this.#convergence = positiveNumber(this, 'convergence', value);
    this.touch();
  }
}
