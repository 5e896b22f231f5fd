import type { GLDevice } from '../gl/device.js';
import { GpuTexture } from '../gl/texture.js';
import { isTexturePixels, type Texture } from '../scene/texture.js';

interface Entry { texture: GpuTexture; version: number }

/** Scene textures on the GPU, uploaded on first use and when their version changes. */
export class TextureCache {
  private readonly entries = new Map<Texture, Entry>();

  constructor(private readonly device: GLDevice) {}

  /** The GPU texture for `texture`. sRGB textures decode to linear in the sampler. */
  get(texture: Texture): GpuTexture {
    const cached = this.entries.get(texture);
    if (cached && cached.version === texture.version && cached.texture.alive) return cached.texture;
    cached?.texture.dispose();
    const source = texture.source;
    const gpu = new GpuTexture(this.device, {
      width: source.width,
      height: source.height,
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
    this.entries.set(texture, { texture: gpu, version: texture.version });
    return gpu;
  }

  /** Frees every uploaded texture. */
  dispose(): void {
    for (const e of this.entries.values()) e.texture.dispose();
    this.entries.clear();
  }
}
