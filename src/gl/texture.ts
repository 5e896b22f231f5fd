import { GLError } from './errors.js';
import { GpuResource, type ResourceOwner } from './resources.js';

/** Texel formats the layer creates. `srgba8` decodes sRGB to linear on sampling. */
export type TextureFormat =
  | 'rgba8'
  | 'srgba8'
  | 'rgba16f'
  | 'rgba32f'
  | 'r32f'
  | 'depth24'
  | 'depth24-stencil8'
  | 'depth32f'
  | 'depth32f-stencil8';

/** Addressing outside [0, 1] along one axis. */
export type WrapMode = 'repeat' | 'clamp' | 'mirror';

/** How a texture is created. */
export interface TextureOptions {
  /** Width in texels. */
  width: number;
  /** Height in texels. */
  height: number;
  /** Texel format. */
  format: TextureFormat;
  /** Initial texels (tightly packed rows, bottom row first as GL expects), or an image source in a browser. */
  data?: ArrayBufferView | TexImageSource | null;
  /** Magnification and minification filter; default linear. */
  filter?: 'linear' | 'nearest';
  /** Addressing outside [0, 1], for both axes or `[s, t]` per axis; default clamp. */
  wrap?: WrapMode | readonly [WrapMode, WrapMode];
  /** Build mipmaps and sample them; default false. */
  mipmaps?: boolean;
  /** Anisotropic filtering of mipmapped textures (1 = off); give at most `capabilities.maxAnisotropy`. */
  anisotropy?: number;
  /** Depth formats: sample with hardware comparison (`sampler2DShadow`). */
  compare?: boolean;
  /** Names the texture in errors and resource listings. */
  label?: string;
}

interface FormatInfo {
  internal: GLenum;
  format: GLenum;
  type: GLenum;
  bytes: number;
}

function formatInfo(gl: WebGL2RenderingContext, f: TextureFormat): FormatInfo {
  switch (f) {
    case 'rgba8':
      return { internal: gl.RGBA8, format: gl.RGBA, type: gl.UNSIGNED_BYTE, bytes: 4 };
    case 'srgba8':
      return { internal: gl.SRGB8_ALPHA8, format: gl.RGBA, type: gl.UNSIGNED_BYTE, bytes: 4 };
    case 'rgba16f':
      return { internal: gl.RGBA16F, format: gl.RGBA, type: gl.HALF_FLOAT, bytes: 8 };
    case 'rgba32f':
      return { internal: gl.RGBA32F, format: gl.RGBA, type: gl.FLOAT, bytes: 16 };
    case 'r32f':
      return { internal: gl.R32F, format: gl.RED, type: gl.FLOAT, bytes: 4 };
    case 'depth24':
      return { internal: gl.DEPTH_COMPONENT24, format: gl.DEPTH_COMPONENT, type: gl.UNSIGNED_INT, bytes: 4 };
    case 'depth24-stencil8':
      return { internal: gl.DEPTH24_STENCIL8, format: gl.DEPTH_STENCIL, type: gl.UNSIGNED_INT_24_8, bytes: 4 };
    case 'depth32f':
      return { internal: gl.DEPTH_COMPONENT32F, format: gl.DEPTH_COMPONENT, type: gl.FLOAT, bytes: 4 };
    case 'depth32f-stencil8':
      return {
        internal: gl.DEPTH32F_STENCIL8,
        format: gl.DEPTH_STENCIL,
        type: gl.FLOAT_32_UNSIGNED_INT_24_8_REV,
        bytes: 8,
      };
  }
}

/** True for the formats that can be a depth attachment. */
export function isDepthFormat(f: TextureFormat): boolean {
  return f === 'depth24' || f === 'depth24-stencil8' || f === 'depth32f' || f === 'depth32f-stencil8';
}

/** A 2D texture. */
export class GpuTexture extends GpuResource {
  /** The GL texture. */
  readonly handle: WebGLTexture;
  /** Width in texels. */
  readonly width: number;
  /** Height in texels. */
  readonly height: number;
  /** The texel format. */
  readonly format: TextureFormat;

  constructor(owner: ResourceOwner, options: TextureOptions) {
    super(owner, 'texture', options.label ?? `texture ${options.width}x${options.height}`);
    const { gl } = owner;
    const { width, height, format } = options;
    const validSize = width >= 1 && height >= 1 && Number.isInteger(width) && Number.isInteger(height);
    const handle = validSize ? gl.createTexture() : null;
    if (!handle) {
      this.abandon();
      throw new GLError(
        validSize
          ? `could not create texture "${this.label}"`
          : `texture "${this.label}": size must be positive integers, got ${width}x${height}`,
      );
    }
    this.handle = handle;
    this.width = width;
    this.height = height;
    this.format = format;
    const info = formatInfo(gl, format);
    gl.bindTexture(gl.TEXTURE_2D, handle);
    const data = options.data ?? null;
    // Unpack state is global: set for this upload, then back to the WebGL defaults.
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    if (data === null || ArrayBuffer.isView(data)) {
      gl.texImage2D(
        gl.TEXTURE_2D,
        0,
        info.internal,
        width,
        height,
        0,
        info.format,
        info.type,
        data as ArrayBufferView | null,
      );
    } else {
      // Images list their top row first, GL's v = 0 is the bottom row: flip so pictures
      // stand upright (three.js's flipY default), and keep the bytes exactly as stored.
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, true);
      gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
      gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
      gl.texImage2D(gl.TEXTURE_2D, 0, info.internal, info.format, info.type, data);
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
      gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.BROWSER_DEFAULT_WEBGL);
    }
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    const mipmaps = options.mipmaps ?? false;
    const linear = (options.filter ?? 'linear') === 'linear';
    if (mipmaps) gl.generateMipmap(gl.TEXTURE_2D);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, linear ? gl.LINEAR : gl.NEAREST);
    gl.texParameteri(
      gl.TEXTURE_2D,
      gl.TEXTURE_MIN_FILTER,
      mipmaps ? (linear ? gl.LINEAR_MIPMAP_LINEAR : gl.NEAREST_MIPMAP_NEAREST) : linear ? gl.LINEAR : gl.NEAREST,
    );
    const mode = (w: WrapMode | undefined): GLenum =>
      w === 'repeat' ? gl.REPEAT : w === 'mirror' ? gl.MIRRORED_REPEAT : gl.CLAMP_TO_EDGE;
    const [wrapS, wrapT] = typeof options.wrap === 'object' ? options.wrap : [options.wrap, options.wrap];
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, mode(wrapS));
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, mode(wrapT));
    if (mipmaps && (options.anisotropy ?? 1) > 1) {
      const ext = gl.getExtension('EXT_texture_filter_anisotropic');
      if (ext) gl.texParameterf(gl.TEXTURE_2D, ext.TEXTURE_MAX_ANISOTROPY_EXT, options.anisotropy!);
    }
    if (options.compare) {
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_COMPARE_MODE, gl.COMPARE_REF_TO_TEXTURE);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_COMPARE_FUNC, gl.LEQUAL);
    }
    gl.bindTexture(gl.TEXTURE_2D, null);
    this.byteSize = Math.round(width * height * info.bytes * (mipmaps ? 4 / 3 : 1));
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteTexture(this.handle);
  }
}
