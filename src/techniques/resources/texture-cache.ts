import type { GLDevice } from '../../gl/device.js';
import { DeviceLimitError } from '../../gl/errors.js';
import { GpuTexture } from '../../gl/texture.js';
import { isTexturePixels, type Texture } from '../../scene/texture.js';

interface Entry {
  texture: GpuTexture;
  version: number;
  lastUsed: number;
}

/**
 * Scene textures on the GPU, uploaded on first use and when their version changes,
 * and freed when no frame has used them for a while.
 */
export class TextureCache {
  private readonly entries = new Map<Texture, Entry>();

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
  ) {}

  /**
   * The GPU texture for `texture` (sRGB textures decode to linear in the sampler), or
   * null while its image has not loaded: the shape is drawn without it meanwhile.
   */
  get(texture: Texture): GpuTexture | null {
    const cached = this.entries.get(texture);
    if (cached && cached.version === texture.version && cached.texture.alive) {
      cached.lastUsed = this.clock.frame;
      return cached.texture;
    }
    if (texture.width === 0 || texture.height === 0) return null;
    const max = this.device.capabilities.maxTextureSize;
    if (texture.width > max || texture.height > max) {
      throw new DeviceLimitError(
        texture.label(),
        'MAX_TEXTURE_SIZE',
        `${texture.width}×${texture.height} texels, and this GPU's textures have at most ${max} per side; scale the image down`,
      );
    }
    cached?.texture.dispose();
    const source = texture.source;
    const gpu = new GpuTexture(this.device, {
      width: texture.width,
      height: texture.height,
      format: texture.colorSpace === 'srgb' ? 'srgba8' : 'rgba8',
      data: isTexturePixels(source)
        ? new Uint8Array(source.data.buffer, source.data.byteOffset, source.data.byteLength)
        : source,
      filter: texture.filter,
      wrap: texture.wrap,
      mipmaps: texture.mipmaps,
      // Oblique views of mipmapped textures stay sharp; 8 taps is where the gain levels off.
      anisotropy: Math.min(8, this.device.capabilities.maxAnisotropy),
      label: texture.name || 'texture',
    });
    this.entries.set(texture, { texture: gpu, version: texture.version, lastUsed: this.clock.frame });
    return gpu;
  }

  /** Frees textures no frame has used since `frame`. */
  evictUnusedSince(frame: number): void {
    for (const [texture, entry] of this.entries) {
      if (entry.lastUsed < frame) {
        entry.texture.dispose();
        this.entries.delete(texture);
      }
    }
  }

  /** Frees every uploaded texture. */
  dispose(): void {
    for (const e of this.entries.values()) e.texture.dispose();
    this.entries.clear();
  }
}
