/**
 * The MultiSceneRenderer (§6.2): evaluates the scene as often as the global effects
 * need and combines the results. The effects form a chain in list order — the first
 * works on the rendered scene, each later one on the result of those before it — so
 * several global effects combine, where VRS allowed only one. Each effect renders
 * what lies before it into a target it gets from the pool, then draws its own pass.
 */
import type { GLDevice } from '../gl/device.js';
import { RenderTarget, type DepthFormat } from '../gl/framebuffer.js';
import type { TextureFormat } from '../gl/texture.js';
import { ColorFilter, GreyscaleFilter, SepiaFilter, type GlobalEffect } from '../scene/global-effects.js';
import { drawPresentPass, type ColorMatrix } from './present-pass.js';
import type { RenderResources } from './render-resources.js';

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

/** Device-sized sRGB colour + depth targets, handed out and taken back within a frame. */
export class TargetPool {
  private readonly free: RenderTarget[] = [];
  private readonly all: RenderTarget[] = [];
  private readonly used = new Set<RenderTarget>();

  constructor(private readonly device: GLDevice) {}

  /** A `width`×`height` target with the given depth format (or none for images that are only copied) and colour format. */
  acquire(width: number, height: number, depthFormat: DepthFormat | null, colorFormat: TextureFormat = 'srgba8'): RenderTarget {
    const index = this.free.findIndex((t) => t.alive && t.width === width && t.height === height && t.depthFormat === depthFormat && t.colorTextures[0]?.format === colorFormat);
    const target = index >= 0
      ? this.free.splice(index, 1)[0]!
      : new RenderTarget(this.device, {
        width, height, color: [colorFormat], depth: depthFormat ? { format: depthFormat } : null, label: `frame ${this.all.length}`,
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

/** Runs a chain of global effects around the scene. */
export class MultiSceneRenderer {
  constructor(private readonly resources: RenderResources, private readonly pool: TargetPool) {}

  /**
   * Renders `effects` applied to the scene into `output`. `renderScene` draws the scene
   * into an sRGB target it is given; `depthFormat` is the depth the scene passes need.
   */
  evaluate(
    effects: readonly GlobalEffect[], output: ChainOutput, depthFormat: DepthFormat,
    renderScene: (into: RenderTarget) => void,
  ): GlobalPassReport[] {
    const reports: GlobalPassReport[] = [];
    const { device } = this.resources;
    const [width, height] = output.kind === 'target' ? [output.target.width, output.target.height] : [device.width, device.height];
    const run = (count: number, into: RenderTarget): void => {
      if (count === 0) return renderScene(into);
      const effect = effects[count - 1]!;
      if (!(effect instanceof ColorFilter)) throw new TypeError(`${effect.label()}: no technique evaluates this global effect`);
      // Only the scene needs depth and stencil; a filter's input is an image.
      const before = this.pool.acquire(width, height, count === 1 ? depthFormat : null);
      try {
        run(count - 1, before);
        this.bind({ kind: 'target', target: into });
        drawPresentPass(this.resources, before.colorTextures[0]!, { output: 'linear' }, colorFilterMatrix(effect), effect.amount);
        reports.push({ name: `filter:${effect.kind}`, effect: effect.label(), reads: 'the image before it', writes: 'colour' });
      } finally {
        this.pool.release(before);
      }
    };
    if (output.kind === 'target' && output.target.colorTextures[0]?.format === 'srgba8') {
      run(effects.length, output.target);
      return reports;
    }
    // The canvas, a plain RGBA8 target and a float target are made in an sRGB frame
    // first; the copy encodes sRGB for the first two and keeps linear light for floats.
    const frame = this.pool.acquire(width, height, effects.length === 0 ? depthFormat : null);
    const format = output.kind === 'target' ? output.target.colorTextures[0]?.format : undefined;
    const linear = format !== undefined && format !== 'rgba8';
    try {
      run(effects.length, frame);
      this.bind(output);
      drawPresentPass(this.resources, frame.colorTextures[0]!, { output: linear ? 'linear' : 'srgb' });
      reports.push({ name: 'present', effect: 'MultiSceneRenderer', reads: 'the sRGB frame', writes: output.kind === 'canvas' ? 'the canvas' : 'the target' });
    } finally {
      this.pool.release(frame);
    }
    return reports;
  }

  private bind(output: ChainOutput): void {
    const { gl } = this.resources.device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, output.kind === 'target' ? output.target.handle : null);
  }
}
