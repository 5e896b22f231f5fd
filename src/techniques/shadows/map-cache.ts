/**
 * Shadow maps kept between frames (reused while nothing
 * they depend on changed, which follows from node versions). Each map remembers the signature it was rendered for — the light's
 * frustum and every caster's mesh, mesh version and world matrix — and a frame whose
 * signature is equal samples the map without rendering it again.
 */
import { CubeDepthTarget } from '../../gl/cube-depth-target.js';
import type { GLDevice } from '../../gl/device.js';
import { RenderTarget } from '../../gl/framebuffer.js';
import type { Light } from '../../scene/light.js';
import { ShadowWidthMap } from './width-map.js';

/** A soft shadow's map: depth to compare plus caster distance, and its width map. */
export class SoftShadowStorage {
  constructor(
    readonly map: RenderTarget,
    readonly width: ShadowWidthMap,
  ) {}

  /** True while every part lives. */
  get alive(): boolean {
    return this.map.alive && this.width.alive;
  }

  /** Frees every part. */
  dispose(): void {
    this.map.dispose();
    this.width.dispose();
  }
}

/** A light's map on the GPU: 2D (directional, spot), cube (point) or soft (2D with a width map). */
export type ShadowMapStorage = RenderTarget | CubeDepthTarget | SoftShadowStorage;

/** Which storage a technique needs. */
export type ShadowMapKind = '2d' | 'cube' | 'soft';

function storageFits(storage: ShadowMapStorage, kind: ShadowMapKind, size: number, stencil: boolean): boolean {
  if (!storage.alive) return false;
  if (kind === 'cube')
    return storage instanceof CubeDepthTarget && storage.size === size && storage.stencil === stencil;
  if (kind === 'soft') return storage instanceof SoftShadowStorage && storage.map.width === size;
  return (
    storage instanceof RenderTarget &&
    storage.width === size &&
    (storage.depthFormat === 'depth24-stencil8') === stencil
  );
}

function makeStorage(
  device: GLDevice,
  kind: ShadowMapKind,
  size: number,
  label: string,
  stencil: boolean,
): ShadowMapStorage {
  if (kind === 'cube') return new CubeDepthTarget(device, size, label, stencil);
  // CSG casters are drawn into the map by the CSG library, which counts in the stencil.
  const depth = {
    format: stencil ? ('depth24-stencil8' as const) : ('depth24' as const),
    sampled: true,
    compare: true,
  };
  if (kind === '2d') return new RenderTarget(device, { width: size, height: size, color: [], depth, label });
  const map = new RenderTarget(device, { width: size, height: size, color: ['r32f'], depth, label });
  try {
    return new SoftShadowStorage(map, new ShadowWidthMap(device, size, label));
  } catch (error) {
    map.dispose();
    throw error;
  }
}

interface Entry {
  storage: ShadowMapStorage;
  /** What the map shows; null until it is rendered. */
  signature: readonly unknown[] | null;
  lastUsed: number;
}

function sameSignature(a: readonly unknown[] | null, b: readonly unknown[]): boolean {
  if (!a || a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

/** The shadow maps of one renderer, by light. */
export class ShadowMapCache {
  private readonly entries = new Map<Light, Entry>();
  /** Maps rendered since the renderer was made (a static walkthrough adds none). */
  renders = 0;

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {}

  /**
   * The map of `light` in the wanted kind and size (with a stencil when `stencil`), and whether its content is that of `signature` (then it need not be rendered).
   */
  acquire(
    light: Light,
    kind: ShadowMapKind,
    size: number,
    signature: readonly unknown[],
    stencil = false,
  ): { storage: ShadowMapStorage; current: boolean } {
    let entry = this.entries.get(light);
    if (!entry || !storageFits(entry.storage, kind, size, stencil)) {
      entry?.storage.dispose();
      const storage = makeStorage(this.device, kind, size, `shadow map of ${light.label()}`, stencil);
      entry = { storage, signature: null, lastUsed: this.clock.frame };
      this.entries.set(light, entry);
    }
    entry.lastUsed = this.clock.frame;
    return { storage: entry.storage, current: sameSignature(entry.signature, signature) };
  }

  /** Records that `light`'s map now shows `signature`. */
  rendered(light: Light, signature: readonly unknown[]): void {
    const entry = this.entries.get(light);
    if (entry) entry.signature = signature;
    this.renders++;
  }

  /** Forgets what every map shows, so each is rendered again when next used (its storage is kept). */
  invalidate(): void {
    for (const entry of this.entries.values()) entry.signature = null;
  }

  /** Frees maps no frame has used since `frame`. */
  evictUnusedSince(frame: number): void {
    for (const [light, entry] of this.entries) {
      if (entry.lastUsed < frame) {
        entry.storage.dispose();
        this.entries.delete(light);
      }
    }
  }

  /** Frees every map. */
  dispose(): void {
    for (const e of this.entries.values()) e.storage.dispose();
    this.entries.clear();
  }
}
