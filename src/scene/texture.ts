/**
 * Texture (concrete): an image that modulates the diffuse colour of the
 * shapes that follow.
 */
import { Attribute } from './attribute.js';
import { InvalidValueError } from './errors.js';
import type { NodeOptions } from './node.js';
import { booleanValue, integerInRange, invalid, knownOptions, oneOf } from './validation.js';

/** Raw RGBA8 pixels, row by row from the first row of the image (uv v = 0). */
export interface TexturePixels {
  /** Width in pixels. */
  readonly width: number;
  /** Height in pixels. */
  readonly height: number;
  /** `width × height × 4` bytes. */
  readonly data: Uint8Array | Uint8ClampedArray;
}

/** Browser image sources with a size (a `VideoFrame` must be drawn to a canvas first). */
export type TextureImage =
  | ImageBitmap
  | ImageData
  | HTMLImageElement
  | HTMLCanvasElement
  | HTMLVideoElement
  | OffscreenCanvas;

/** What a texture can be made from. */
export type TextureSource = TexturePixels | TextureImage;

/** How colour values are encoded: `srgb` for pictures, `linear` for data (normal maps, masks). */
export type TextureColorSpace = 'srgb' | 'linear';
/** Addressing outside [0, 1]. */
export type TextureWrap = 'repeat' | 'clamp' | 'mirror';
/** Magnification and minification filter. */
export type TextureFilter = 'linear' | 'nearest';

/** Sampling options of a texture. */
export interface TextureOptions extends NodeOptions {
  /** Default `srgb`. */
  colorSpace?: TextureColorSpace;
  /** Default `repeat`. */
  wrap?: TextureWrap;
  /** Default `linear`. */
  filter?: TextureFilter;
  /** Build and use mipmaps; default true. */
  mipmaps?: boolean;
}

const COLOR_SPACES: readonly TextureColorSpace[] = ['srgb', 'linear'];
const WRAPS: readonly TextureWrap[] = ['repeat', 'clamp', 'mirror'];
const FILTERS: readonly TextureFilter[] = ['linear', 'nearest'];

/** Whether a source is raw pixels rather than a browser image (ImageData counts as pixels). */
export function isTexturePixels(source: TextureSource): source is TexturePixels {
  return (
    typeof source === 'object' &&
    source !== null &&
    'data' in source &&
    (source.data instanceof Uint8Array || source.data instanceof Uint8ClampedArray)
  );
}

/** A colour texture (mono, concrete, type `texture`). */
export class Texture extends Attribute {
  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'concrete';
  /** @inheritdoc */
  readonly attributeType = 'texture';
  #source: TextureSource;
  #colorSpace: TextureColorSpace;
  #wrap: TextureWrap;
  #filter: TextureFilter;
  #mipmaps: boolean;

  constructor(source: TextureSource, options: TextureOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'colorSpace', 'wrap', 'filter', 'mipmaps'], {
      flipY: 'images are uploaded upright; raw pixels are given bottom row first',
    });
    this.#source = this.#validate(source);
    this.#colorSpace = oneOf(this, 'colorSpace', options.colorSpace ?? 'srgb', COLOR_SPACES);
    this.#wrap = oneOf(this, 'wrap', options.wrap ?? 'repeat', WRAPS);
    this.#filter = oneOf(this, 'filter', options.filter ?? 'linear', FILTERS);
    this.#mipmaps = booleanValue(this, 'mipmaps', options.mipmaps ?? true);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Texture';
  }

  /** The image. After changing pixels in place, call `markChanged()`. */
  get source(): TextureSource {
    return this.#source;
  }

  set source(value: TextureSource) {
    this.#source = this.#validate(value);
    this.touch();
  }

  /** Width in texels: a video's or image's intrinsic width (0 until it has loaded). */
  get width(): number {
    const s = this.#source;
    if (typeof HTMLVideoElement !== 'undefined' && s instanceof HTMLVideoElement) return s.videoWidth;
    if (typeof HTMLImageElement !== 'undefined' && s instanceof HTMLImageElement) return s.naturalWidth;
    return s.width;
  }

  /** Height in texels: a video's or image's intrinsic height (0 until it has loaded). */
  get height(): number {
    const s = this.#source;
    if (typeof HTMLVideoElement !== 'undefined' && s instanceof HTMLVideoElement) return s.videoHeight;
    if (typeof HTMLImageElement !== 'undefined' && s instanceof HTMLImageElement) return s.naturalHeight;
    return s.height;
  }

  /** How the texels are encoded. */
  get colorSpace(): TextureColorSpace {
    return this.#colorSpace;
  }

  set colorSpace(value: TextureColorSpace) {
    this.#colorSpace = oneOf(this, 'colorSpace', value, COLOR_SPACES);
    this.touch();
  }

  /** Addressing outside [0, 1]. */
  get wrap(): TextureWrap {
    return this.#wrap;
  }

  set wrap(value: TextureWrap) {
    this.#wrap = oneOf(this, 'wrap', value, WRAPS);
    this.touch();
  }

  /** Texel filter. */
  get filter(): TextureFilter {
    return this.#filter;
  }

  set filter(value: TextureFilter) {
    this.#filter = oneOf(this, 'filter', value, FILTERS);
    this.touch();
  }

  /** Whether mipmaps are built and sampled. */
  get mipmaps(): boolean {
    return this.#mipmaps;
  }

  set mipmaps(value: boolean) {
    this.#mipmaps = booleanValue(this, 'mipmaps', value);
    this.touch();
  }

  /** Records an in-place change of the pixels (or a new video frame) so it is uploaded again. */
  markChanged(): void {
    this.#validate(this.#source);
    this.touch();
  }

  #validate(source: TextureSource): TextureSource {
    if (typeof source !== 'object' || source === null)
      invalid(this, 'source', 'pixels {width, height, data} or an image', source);
    if (isTexturePixels(source)) {
      integerInRange(this, 'width', source.width, 1, Number.MAX_SAFE_INTEGER);
      integerInRange(this, 'height', source.height, 1, Number.MAX_SAFE_INTEGER);
      const expected = source.width * source.height * 4;
      if (source.data.length !== expected) {
        throw new InvalidValueError(
          this.label(),
          'data',
          `expected ${expected} bytes (${source.width} × ${source.height} RGBA8), got ${source.data.length}`,
        );
      }
    }
    return source;
  }
}
