/**
 * Dynamic environment maps kept between frames: each reflector instance's cube
 * remembers what it was rendered for — the scene's deep version, the reflector's
 * centre and the cube's size and depth range — and is reused while that is unchanged,
 * so a camera moving through a static scene renders no cube map.
 */
import { CubeColorTarget } from '../../gl/cube-color-target.js';
import type { GLDevice } from '../../gl/device.js';
import type { DepthFormat } from '../../gl/framebuffer.js';
import type { Shape } from '../../scene/shape.js';

interface Entry {
  target: CubeColorTarget;
  signature: readonly unknown[] | null;
  lastUsed: number;
}

/** Cube maps by reflector instance (shape and world matrix). */
export class EnvironmentMapCache {
  private readonly entries = new Map<Shape, Map<string, Entry>>();
  /** Cube maps rendered since the renderer was made. */
  renders = 0;

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {}

  /** The cube of one reflector instance, and whether it already shows `signature`. */
  acquire(
    shape: Shape,
    instance: string,
    size: number,
    depthFormat: DepthFormat,
    signature: readonly unknown[],
  ): { target: CubeColorTarget; current: boolean } {
    let byInstance = this.entries.get(shape);
    if (!byInstance) this.entries.set(shape, (byInstance = new Map()));
    let entry = byInstance.get(instance);
    if (!entry?.target.alive || entry.target.size !== size) {
      entry?.target.dispose();
      entry = {
        target: new CubeColorTarget(this.device, size, depthFormat, `environment map of ${shape.label()}`),
        signature: null,
        lastUsed: this.clock.frame,
      };
      byInstance.set(instance, entry);
    }
    entry.lastUsed = this.clock.frame;
    const previous = entry.signature;
    const current =
      previous !== null && previous.length === signature.length && previous.every((v, i) => v === signature[i]);
    return { target: entry.target, current };
  }

  /** Records that the cube of this instance now shows `signature`. */
  rendered(shape: Shape, instance: string, signature: readonly unknown[]): void {
    const entry = this.entries.get(shape)?.get(instance);
    if (entry) entry.signature = signature;
    this.renders++;
  }

  /** Forgets what every cube shows, so each is rendered again when next used (its storage is kept). */
  invalidate(): void {
    for (const byInstance of this.entries.values()) for (const entry of byInstance.values()) entry.signature = null;
  }

  /** Frees cubes no frame has used since `frame`. */
  evictUnusedSince(frame: number): void {
    for (const [shape, byInstance] of this.entries) {
      for (const [key, entry] of byInstance) {
        if (entry.lastUsed < frame) {
          entry.target.dispose();
          byInstance.delete(key);
        }
      }
      if (byInstance.size === 0) this.entries.delete(shape);
    }
  }

  /** Frees every cube. */
  dispose(): void {
    for (const byInstance of this.entries.values()) for (const e of byInstance.values()) e.target.dispose();
    this.entries.clear();
  }
}
