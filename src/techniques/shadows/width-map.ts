/**
 * The GPU side of the shadow-width map: two half-float targets the size of
 * the shadow map, ping-ponged through the passes of `shadow-width-program`. The
 * result is read by the soft-shadow lookup; nothing goes through the CPU.
 */
import type { GLDevice } from '../../gl/device.js';
import { RenderTarget } from '../../gl/framebuffer.js';
import type { GpuTexture } from '../../gl/texture.js';
import { composeShadowWidthProgram, shadowWidthProgramKey } from '../../shaders/shadow-width-program.js';
import type { ProgramCache } from '../../shaders/program-cache.js';

/** What the width map draws with: the renderer's device, program cache and draw counter. */
export interface WidthMapResources {
  readonly device: GLDevice;
  readonly programs: ProgramCache;
  countDraw(draws: number): void;
}

/** Largest penumbra, in width-map texels, that the width map can tell apart: 2⁷. */
export const SHADOW_WIDTH_MAX_TEXELS = 128;

/**
 * Width maps are at most this many texels per side: the passes cost per texel, and a
 * penumbra needs no finer steps than a 512² map gives (measured: a 4096² soft map took
 * seconds per re-render at full resolution).
 */
export const SHADOW_WIDTH_MAP_LIMIT = 512;

/** The coverage pass and one pass per step 1, 2, 4, …, SHADOW_WIDTH_MAX_TEXELS. */
const PASSES = 2 + Math.log2(SHADOW_WIDTH_MAX_TEXELS);

/** Ping-pong targets of one light's width map. */
export class ShadowWidthMap {
  private readonly targets: readonly [RenderTarget, RenderTarget];
  /** Texels per side. */
  readonly size: number;

  /** Shadow-map texels per width-map texel. */
  readonly scale: number;

  /** The width map of a `mapSize`² shadow map. */
  constructor(device: GLDevice, mapSize: number, label: string) {
    const size = Math.min(mapSize, SHADOW_WIDTH_MAP_LIMIT);
    this.size = size;
    this.scale = mapSize / size;
    const make = (i: number) =>
      new RenderTarget(device, {
        width: size,
        height: size,
        color: ['rgba16f'],
        depth: null,
        label: `${label} width ${i}`,
      });
    const first = make(0);
    try {
      this.targets = [first, make(1)];
    } catch (error) {
      first.dispose();
      throw error;
    }
  }

  /** True while both targets live. */
  get alive(): boolean {
    return this.targets[0].alive && this.targets[1].alive;
  }

  /** The texture `compute` leaves the result in. */
  get result(): GpuTexture {
    return this.targets[(PASSES - 1) % 2]!.colorTextures[0]!;
  }

  /** Computes the width map of `distances` (the caster-distance map) into `result`. */
  compute(resources: WidthMapResources, distances: GpuTexture): void {
    const { device } = resources;
    const { gl } = device;
    const previous = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    device.state.push({
      viewport: [0, 0, this.size, this.size],
      scissor: { enabled: false },
      depth: { test: false, write: false },
      stencil: { test: false },
      blend: { enabled: false },
      cull: { enabled: false },
      colorMask: [true, true, true, true],
    });
    try {
      let source = distances;
      for (let pass = 0; pass < PASSES; pass++) {
        const step = pass === 0 ? 0 : 2 ** (pass - 1);
        const target = this.targets[pass % 2]!;
        const program = resources.programs.get(shadowWidthProgramKey(step === 0), () =>
          composeShadowWidthProgram(step === 0),
        );
        program.use();
        program.set({ uStep: step, uMaxWidth: SHADOW_WIDTH_MAX_TEXELS, uScale: this.scale });
        program.setTexture('uSource', source.handle);
        gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
        gl.bindVertexArray(null);
        gl.drawArrays(gl.TRIANGLES, 0, 3);
        resources.countDraw(1);
        source = target.colorTextures[0]!;
      }
    } finally {
      device.state.pop();
      gl.bindFramebuffer(gl.FRAMEBUFFER, previous);
    }
  }

  /** Frees both targets. */
  dispose(): void {
    for (const t of this.targets) t.dispose();
  }
}
