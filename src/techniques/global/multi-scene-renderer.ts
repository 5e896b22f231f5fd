/**
 * The MultiSceneRenderer: evaluates the scene as often as the global effects
 * need and combines the results. The effects form a chain in list order — the first
 * works on the rendered scene, each later one on the result of those before it — so
 * several global effects combine. Each effect renders
 * what lies before it into a target it gets from the pool, then draws its own pass:
 * a filter once, an accumulating effect (depth of field, supersampling, motion blur)
 * once per sub-frame with the camera or the scene's pose of that sub-frame, stereo
 * once per eye. So accumulating effects nest, and a filter after one sees its result.
 */
import type { GLDevice } from '../../gl/device.js';
import { RenderTarget, type DepthFormat } from '../../gl/framebuffer.js';
import type { TextureFormat } from '../../gl/texture.js';
import type { GpuTexture } from '../../gl/texture.js';
import { AccumulationEffect, DepthOfField, MotionBlur, Stereo } from '../../scene/accumulation-effects.js';
import type { Camera } from '../../scene/camera.js';
import type { SceneNode } from '../../scene/node.js';
import { ColorFilter, GreyscaleFilter, SepiaFilter, type GlobalEffect } from '../../scene/global-effects.js';
import { ToneMapping } from '../../scene/image-filters.js';
import { Accumulator } from './accumulator.js';
import type { DepthConvention } from '../core/depth-convention.js';
import { drawEffectPass } from './pass.js';
import { applyImageFilter, isImageFilter, readsDepth } from './image-filter-passes.js';
import { inspect } from '../core/inspection.js';
import { drawMotionTrails } from './motion-trails.js';
import { OffsetCamera } from './offset-camera.js';
import { PassPlanningError } from '../core/pass-planner.js';
import { drawPresentPass, type ColorMatrix } from './present-pass.js';
import type { RenderResources } from '../resources/render-resources.js';
import { subFramesOf } from './sub-frames.js';

/** One pass a global effect ran, for `explain()`. */
export interface GlobalPassReport {
  readonly name: string;
  readonly effect: string;
  readonly reads: string;
  readonly writes: string;
}

// W3C Filter Effects matrices (grayscale(1), sepia(1)), applied here in linear light.
const greyscaleMatrix: ColorMatrix = [0.2126, 0.2126, 0.2126, 0.7152, 0.7152, 0.7152, 0.0722, 0.0722, 0.0722];
const sepiaMatrix: ColorMatrix = [0.393, 0.349, 0.272, 0.769, 0.686, 0.534, 0.189, 0.168, 0.131];

/** The colour matrix of a filter, column-major. */
export function colorFilterMatrix(filter: ColorFilter): ColorMatrix {
  if (filter instanceof GreyscaleFilter) return greyscaleMatrix;
  if (filter instanceof SepiaFilter) return sepiaMatrix;
  throw new TypeError(`${filter.label()}: no technique evaluates this filter`);
}

/** Colour formats of the images of the chain: sRGB, or half float for radiance above 1 (tone mapping). */
export type ChainFormat = 'srgba8' | 'rgba16f';

/** Device-sized colour + depth targets, handed out and taken back within a frame. */
export class TargetPool {
  private readonly free: RenderTarget[] = [];
  private readonly all: RenderTarget[] = [];
  private readonly used = new Set<RenderTarget>();

  constructor(private readonly device: GLDevice) {}

  /**
   * A `width`×`height` target with the given depth format, or none for images that are
   * only copied; by default one sRGB colour texture and a depth renderbuffer, or the
   * colour formats and a sampleable depth texture that `options` ask for.
   */
  acquire(
    width: number,
    height: number,
    depthFormat: DepthFormat | null,
    options: { color?: readonly TextureFormat[]; sampledDepth?: boolean } = {},
  ): RenderTarget {
    const color = options.color ?? ['srgba8'];
    // Without a depth buffer there is no depth to sample.
    const sampled = (options.sampledDepth ?? false) && depthFormat !== null;
    const index = this.free.findIndex(
      (t) =>
        t.alive &&
        t.width === width &&
        t.height === height &&
        t.depthFormat === depthFormat &&
        (t.depthTexture !== null) === sampled &&
        t.colorTextures.length === color.length &&
        t.colorTextures.every((c, i) => c.format === color[i]),
    );
    const target =
      index >= 0
        ? this.free.splice(index, 1)[0]!
        : new RenderTarget(this.device, {
            width,
            height,
            color: [...color],
            depth: depthFormat ? { format: depthFormat, sampled } : null,
            label: `frame ${this.all.length}`,
          });
    if (index < 0) this.all.push(target);
    this.used.add(target);
    return target;
  }

  /** Returns a target for reuse. */
  release(target: RenderTarget): void {
    this.free.push(target);
  }

  /** Frees targets of a lost context and those not handed out since the last trim. */
  trim(): void {
    for (const t of [...this.all]) {
      if (!t.alive || !this.used.has(t)) {
        t.dispose();
        this.all.splice(this.all.indexOf(t), 1);
        const f = this.free.indexOf(t);
        if (f >= 0) this.free.splice(f, 1);
      }
    }
    this.used.clear();
  }

  /** Frees every target. */
  dispose(): void {
    for (const t of this.all) t.dispose();
    this.all.length = 0;
    this.free.length = 0;
  }
}

/** Where a chain step writes: a render target, or the canvas (default framebuffer). */
export type ChainOutput = { readonly kind: 'target'; readonly target: RenderTarget } | { readonly kind: 'canvas' };

/** What the chain needs from the renderer to evaluate the scene. */
export interface SceneEvaluation {
  /** The depth the scene passes need. */
  readonly depthFormat: DepthFormat;
  readonly convention: DepthConvention;
  /** The camera of the frame; effects derive their sub-frames' cameras from it. */
  readonly camera: Camera;
  /** The scene's deep version now: progressive accumulation restarts when it changes. */
  readonly stamp: () => number;
  /** The scene: motion blur's geometry mode inspects its poses. */
  readonly scene: SceneNode;
  /** Draws the scene as `camera` sees it into `into` (linear light). */
  readonly renderScene: (into: RenderTarget, camera: Camera) => void;
}

/** The scene's depth behind an image of the chain, held until the reader releases it. */
interface ChainImage {
  readonly depth: GpuTexture | null;
  release(): void;
}

/** One evaluation of the chain. */
interface ChainFrame {
  readonly effects: readonly GlobalEffect[];
  readonly evaluation: SceneEvaluation;
  readonly format: ChainFormat;
  /** Whether the scene's depth must be a texture (a depth-reading filter sees it). */
  readonly sampledDepth: boolean;
  /** Reports by chain level, with how often the level ran. */
  readonly reports: Map<number, { report: GlobalPassReport; runs: number }>;
}

const noImage: ChainImage = { depth: null, release: () => {} };

/** Whether `effect` averages sub-frames (depth of field from the depth buffer is a filter). */
function accumulates(effect: GlobalEffect): effect is AccumulationEffect {
  return (
    effect instanceof AccumulationEffect &&
    !(effect instanceof DepthOfField && effect.mode === 'image') &&
    !(effect instanceof MotionBlur && effect.mode === 'geometry')
  );
}

/** Filters that leave the scene's depth valid for the filters after them. */
function passesDepth(effect: GlobalEffect): boolean {
  return effect instanceof ColorFilter || isImageFilter(effect);
}

/** Runs a chain of global effects around the scene. */
export class MultiSceneRenderer {
  /** Running means by chain level, kept across frames for progressive refinement. */
  private readonly accumulators = new Map<number, Accumulator>();
  /** Sub-frames in the outermost accumulation of the last frame (0 without one). */
  accumulatedSamples = 0;

  constructor(
    private readonly resources: RenderResources,
    private readonly pool: TargetPool,
  ) {}

  /** Renders `effects` applied to the scene into `output`. */
  evaluate(effects: readonly GlobalEffect[], output: ChainOutput, evaluation: SceneEvaluation): GlobalPassReport[] {
    const { device } = this.resources;
    const { depthFormat } = evaluation;
    const [width, height] =
      output.kind === 'target' ? [output.target.width, output.target.height] : [device.width, device.height];
    this.validate(effects, evaluation.convention);
    const firstReader = effects.findIndex(readsDepth);
    const frame: ChainFrame = {
      effects,
      evaluation,
      reports: new Map(),
      format: effects.some((e) => e instanceof ToneMapping) ? 'rgba16f' : 'srgba8',
      sampledDepth: firstReader >= 0 && effects.slice(0, firstReader).every(passesDepth),
    };
    this.accumulatedSamples = 0;
    // Accumulators of levels this chain no longer has would hold stale sub-frames.
    for (const [level, acc] of this.accumulators) {
      const effect = effects[level - 1];
      if (!effect || !accumulates(effect)) {
        acc.dispose();
        this.accumulators.delete(level);
      }
    }
    const { camera } = evaluation;
    if (output.kind === 'target' && output.target.colorTextures[0]?.format === 'srgba8') {
      this.run(effects.length, output.target, camera, frame).release();
      return this.reports(frame);
    }
    // The canvas, a plain RGBA8 target and a float target are made in an sRGB frame
    // first; the copy encodes sRGB for the first two and keeps linear light for floats.
    const image = this.pool.acquire(width, height, effects.length === 0 ? depthFormat : null, {
      color: [frame.format],
    });
    const format = output.kind === 'target' ? output.target.colorTextures[0]?.format : undefined;
    const linear = format !== undefined && format !== 'rgba8';
    try {
      this.run(effects.length, image, camera, frame).release();
      this.bind(output);
      drawPresentPass(this.resources, image.colorTextures[0]!, { output: linear ? 'linear' : 'srgb' });
    } finally {
      this.pool.release(image);
    }
    const reports = this.reports(frame);
    reports.push({
      name: 'present',
      effect: 'MultiSceneRenderer',
      reads: 'the sRGB frame',
      writes: output.kind === 'canvas' ? 'the canvas' : 'the target',
    });
    return reports;
  }

  /** Frees the accumulation buffers (they are made again when an accumulating effect needs them). */
  releaseAccumulators(): void {
    for (const acc of this.accumulators.values()) acc.dispose();
    this.accumulators.clear();
  }

  /** Refuses chains no technique can evaluate, or that mean nothing, before anything is drawn. */
  private validate(effects: readonly GlobalEffect[], convention: DepthConvention): void {
    // One lens has one focus: a depth of field of a depth-of-field image has no meaning (Abb. 14).
    const lenses = effects.filter((e) => e instanceof DepthOfField);
    if (lenses.length > 1) {
      throw new PassPlanningError(
        `${lenses[0]!.label()} and ${lenses[1]!.label()} are both in scene.effects: a camera has one lens with one focus, so depth of field inside depth of field means nothing; keep one DepthOfField`,
      );
    }
    effects.forEach((effect, i) => {
      if (effect instanceof MotionBlur && effect.mode === 'geometry' && i > 0) {
        throw new PassPlanningError(
          `${effect.label()} in geometry mode draws its trails into the scene's image and depth, but ${effects[i - 1]!.label()} stands before it; put the MotionBlur first in scene.effects`,
        );
      }
      if (!readsDepth(effect)) return;
      if (convention.name === 'logarithmic') {
        throw new PassPlanningError(
          `${effect.label()} reads the depth buffer, which the logarithmic depth convention stores in a form it cannot read; use another depth convention`,
        );
      }
      const blocker = effects
        .slice(0, i)
        .reverse()
        .find((e) => !passesDepth(e));
      if (blocker) {
        throw new PassPlanningError(
          `${effect.label()} reads the scene's depth, but ${blocker.label()} before it combines several views, which have no single depth; put the ${effect.kind} before the ${blocker.kind} in scene.effects`,
        );
      }
    });
  }

  /** Renders levels 1…`level` of the chain (level 0 is the scene) into `into`. */
  private run(level: number, into: RenderTarget, camera: Camera, frame: ChainFrame): ChainImage {
    const { evaluation, effects } = frame;
    if (level === 0) {
      evaluation.renderScene(into, camera);
      return { depth: into.depthTexture, release: () => {} };
    }
    const effect = effects[level - 1]!;
    if (accumulates(effect)) {
      this.accumulate(level, effect, into, camera, frame);
      return noImage;
    }
    if (effect instanceof Stereo) {
      this.stereo(level, effect, into, camera, frame);
      return noImage;
    }
    if (effect instanceof MotionBlur) {
      this.motionTrails(level, effect, into, camera, frame);
      return noImage;
    }
    if (!(effect instanceof ColorFilter) && !isImageFilter(effect))
      throw new TypeError(`${effect.label()}: no technique evaluates this global effect`);
    // Only the scene needs depth and stencil; a filter's input is an image.
    const before = this.acquireInput(level, into, frame, frame.sampledDepth);
    let input: ChainImage = noImage;
    try {
      input = this.run(level - 1, before, camera, frame);
      let what: string;
      if (effect instanceof ColorFilter) {
        this.bind({ kind: 'target', target: into });
        drawPresentPass(
          this.resources,
          before.colorTextures[0]!,
          { output: 'linear' },
          colorFilterMatrix(effect),
          effect.amount,
        );
        what = `colour matrix, amount ${effect.amount}`;
      } else {
        what = applyImageFilter(effect, before, input.depth, into, {
          resources: this.resources,
          camera,
          convention: evaluation.convention,
          scratch: () => {
            const target = this.pool.acquire(into.width, into.height, null, { color: [frame.format] });
            return { target, release: () => this.pool.release(target) };
          },
        });
      }
      this.record(frame, level, {
        name: `filter:${effect.kind}`,
        effect: effect.label(),
        reads: `the image before it${readsDepth(effect) ? " and the scene's depth" : ''}`,
        writes: `colour (${what})`,
      });
    } catch (error) {
      input.release();
      this.pool.release(before);
      throw error;
    }
    const { depth } = input;
    return {
      depth,
      release: () => {
        input.release();
        this.pool.release(before);
      },
    };
  }

  /** The target level `level` reads what precedes it from: the scene's (with depth) at level 1. */
  private acquireInput(
    level: number,
    like: { width: number; height: number },
    frame: ChainFrame,
    sampledDepth: boolean,
  ): RenderTarget {
    const scene = level === 1;
    return this.pool.acquire(like.width, like.height, scene ? frame.evaluation.depthFormat : null, {
      color: [frame.format],
      sampledDepth: scene && sampledDepth,
    });
  }

  /** Averages the sub-frames of an accumulating effect into `into`. */
  private accumulate(
    level: number,
    effect: AccumulationEffect,
    into: RenderTarget,
    camera: Camera,
    frame: ChainFrame,
  ): void {
    const { width, height } = into;
    const subFrames = subFramesOf(effect, camera, width, height);
    let acc = this.accumulators.get(level);
    if (!acc)
      this.accumulators.set(level, (acc = new Accumulator(this.resources.device, `${effect.label()} accumulation`)));
    const key = [effect, camera, camera.version, frame.evaluation.stamp(), width, height];
    const progressive = effect.progressive && subFrames.count > 1;
    if (!(progressive && acc.matches(key))) acc.reset(width, height, key);
    const end = progressive
      ? Math.min(acc.count + effect.samples, Math.max(effect.maxSamples, effect.samples))
      : subFrames.count;
    const start = acc.count;
    try {
      for (let i = start; i < end; i++) {
        subFrames.pose(i);
        const sample = this.acquireInput(level, into, frame, false);
        try {
          this.run(level - 1, sample, subFrames.camera(i), frame).release();
          acc.add(this.resources, sample.colorTextures[0]!);
        } finally {
          this.pool.release(sample);
        }
      }
    } finally {
      if (end > start) subFrames.finish();
    }
    drawEffectPass(this.resources, 'copy', into, { uOffset: [0, 0] }, { uSource: acc.mean });
    // The outermost accumulation finishes last, so its count is what the frame shows.
    this.accumulatedSamples = acc.count;
    const progress = progressive
      ? `; progressive: ${acc.count} of ${Math.max(effect.maxSamples, effect.samples)} sub-frames so far, ${end - start} this frame`
      : '';
    this.record(frame, level, {
      name: `accumulate:${effect.kind}`,
      effect: effect.label(),
      reads: `what is before it ${subFrames.count === 1 ? 'once' : `${progressive ? end - start : subFrames.count} times`}: ${subFrames.description}${progress}`,
      writes: 'colour (running mean in two rgba32f targets, then copied)',
    });
  }

  /** The two-pass motion blur: the scene at t = 0, then trails of what moves by t = shutter. */
  private motionTrails(level: number, effect: MotionBlur, into: RenderTarget, camera: Camera, frame: ChainFrame): void {
    const { at, shutter } = effect;
    const root = frame.evaluation.scene;
    let end: ReturnType<typeof inspect>['shapes'] = [];
    if (at) {
      at(shutter);
      try {
        end = inspect(root).shapes;
      } finally {
        at(0);
      }
    }
    const start = inspect(root).shapes;
    const image = this.acquireInput(level, into, frame, true);
    let moved = 0;
    try {
      this.run(level - 1, image, camera, frame).release();
      moved = drawMotionTrails(
        this.resources,
        { image, camera, convention: frame.evaluation.convention, start, end: at ? end : start },
        into,
      );
    } finally {
      this.pool.release(image);
    }
    this.record(frame, level, {
      name: 'motion-trails:MotionBlur',
      effect: effect.label(),
      reads: at
        ? `the scene once at t = 0 and the poses at t = ${shutter}: ${moved} shape instance${moved === 1 ? '' : 's'} moved`
        : 'the scene once: no at(t) callback poses it, so nothing moves',
      writes:
        'colour (the image, then each moving shape stretched along its motion, translucent, fading to the leading edge)',
    });
  }

  /** Renders the two eyes of a stereo pair and combines them into `into`. */
  private stereo(level: number, effect: Stereo, into: RenderTarget, camera: Camera, frame: ChainFrame): void {
    const half = effect.eyeSeparation / 2,
      focus = effect.convergence;
    const eyes = [
      new OffsetCamera(camera, { eye: [-half, 0], focus }),
      new OffsetCamera(camera, { eye: [half, 0], focus }),
    ] as const;
    const { width, height } = into;
    const leftWidth = effect.mode === 'side-by-side' ? Math.max(1, Math.floor(width / 2)) : width;
    const widths = effect.mode === 'side-by-side' ? [leftWidth, Math.max(1, width - leftWidth)] : [width, width];
    const images: RenderTarget[] = [];
    try {
      eyes.forEach((eye, i) => {
        const image = this.acquireInput(level, { width: widths[i]!, height }, frame, false);
        images.push(image);
        this.run(level - 1, image, eye, frame).release();
      });
      const [left, right] = images as [RenderTarget, RenderTarget];
      if (effect.mode === 'anaglyph') {
        drawEffectPass(
          this.resources,
          'anaglyph',
          into,
          {},
          { uLeft: left.colorTextures[0]!, uRight: right.colorTextures[0]! },
        );
      } else {
        drawEffectPass(this.resources, 'copy', into, { uOffset: [0, 0] }, { uSource: left.colorTextures[0]! }, [
          0,
          0,
          leftWidth,
          height,
        ]);
        drawEffectPass(
          this.resources,
          'copy',
          into,
          { uOffset: [leftWidth, 0] },
          { uSource: right.colorTextures[0]! },
          [leftWidth, 0, width - leftWidth, height],
        );
      }
    } finally {
      for (const image of images) this.pool.release(image);
    }
    this.record(frame, level, {
      name: `stereo:${effect.mode}`,
      effect: effect.label(),
      reads: `what is before it twice, eyes ${effect.eyeSeparation} apart with off-axis frusta converging at distance ${focus}`,
      writes:
        effect.mode === 'anaglyph'
          ? 'colour (red from the left eye, green and blue from the right)'
          : 'colour (left eye in the left half, right eye in the right half)',
    });
  }

  private record(frame: ChainFrame, level: number, report: GlobalPassReport): void {
    const known = frame.reports.get(level);
    if (known) known.runs++;
    else frame.reports.set(level, { report, runs: 1 });
  }

  private reports(frame: ChainFrame): GlobalPassReport[] {
    return [...frame.reports.entries()]
      .sort(([a], [b]) => a - b)
      .map(([, { report, runs }]) =>
        runs > 1
          ? { ...report, writes: `${report.writes}; ran ${runs} times, once per sub-frame of the effects after it` }
          : report,
      );
  }

  private bind(output: ChainOutput): void {
    const { gl } = this.resources.device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, output.kind === 'target' ? output.target.handle : null);
  }
}
