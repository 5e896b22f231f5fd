/**
 * The accumulation buffer of the accumulating global effects: a running mean of
 * sub-frames in two float32 targets used in turn. Blending into one float target is
 * what the classic accumulation buffer did, but headless-gl cannot blend rgba32f and
 * rgba16f rounds every sum to 11 bits; a running mean computed in the shader keeps
 * float32 and equal sub-frames average to exactly themselves, so what is in focus stays
 * bit-identical however many lens samples there are. The mean also lets progressive
 * refinement go on over frames without knowing the final count.
 */
import type { GLDevice } from '../../gl/device.js';
import { RenderTarget } from '../../gl/framebuffer.js';
import type { GpuTexture } from '../../gl/texture.js';
import { drawEffectPass } from './pass.js';
import type { RenderResources } from '../resources/render-resources.js';

/** What the mean was accumulated for: restart when any of it changes. */
export type AccumulationKey = readonly unknown[];

/** A running mean of images of one size. */
export class Accumulator {
  private targets: [RenderTarget, RenderTarget] | null = null;
  private current = 0;
  private key: AccumulationKey | null = null;
  /** Sub-frames in the mean. */
  count = 0;

  constructor(
    private readonly device: GLDevice,
    private readonly label: string,
  ) {}

  /** Whether the mean holds sub-frames accumulated for `key`. */
  matches(key: AccumulationKey): boolean {
    const k = this.key;
    return (
      k !== null &&
      this.count > 0 &&
      this.targets?.[0].alive === true &&
      k.length === key.length &&
      k.every((v, i) => v === key[i])
    );
  }

  /** Empties the mean and sizes it for `width`×`height`; `key` says what it will hold. */
  reset(width: number, height: number, key: AccumulationKey): void {
    const t = this.targets;
    if (!t?.[0].alive || !t[1].alive || t[0].width !== width || t[0].height !== height) {
      this.dispose();
      const make = (i: number) =>
        new RenderTarget(this.device, { width, height, color: ['rgba32f'], depth: null, label: `${this.label} ${i}` });
      const first = make(0);
      try {
        this.targets = [first, make(1)];
      } catch (error) {
        first.dispose();
        throw error;
      }
    }
    this.key = key;
    this.count = 0;
  }

  /** Adds one sub-frame (a texture of the mean's size) to the mean. */
  add(resources: RenderResources, image: GpuTexture): void {
    if (!this.targets) throw new Error(`${this.label}: add() before reset()`);
    const from = this.targets[this.current]!,
      to = this.targets[1 - this.current]!;
    this.count++;
    drawEffectPass(
      resources,
      'accumulate',
      to,
      { uWeight: 1 / this.count, uFirst: this.count === 1 },
      { uMean: from.colorTextures[0]!, uSample: image },
    );
    this.current = 1 - this.current;
  }

  /** The mean so far. */
  get mean(): GpuTexture {
    if (!this.targets || this.count === 0) throw new Error(`${this.label}: no sub-frame accumulated`);
    return this.targets[this.current]!.colorTextures[0]!;
  }

  /** Frees the targets. */
  dispose(): void {
    if (this.targets) for (const t of this.targets) t.dispose();
    this.targets = null;
    this.key = null;
    this.count = 0;
  }
}
