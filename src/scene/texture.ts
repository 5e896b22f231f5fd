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
/** Addressing outside [0, 1] along one axis. */
export type TextureWrap = 'repeat' | 'clamp' | 'mirror';
/** Addressing outside [0, 1]: one mode for both axes, or `[u, v]`, one per axis (glTF's wrapS and wrapT). */
export type TextureWrapping = TextureWrap | readonly [TextureWrap, TextureWrap];
/** Magnification and minification filter. */
export type TextureFilter = 'linear' | 'nearest';

/** Sampling options of a texture. */
export interface TextureOptions extends NodeOptions {
  /** Default `srgb`. */
  colorSpace?: TextureColorSpace;
  /** Default `repeat`; `[u, v]` wraps the two axes differently, e.g. `['repeat', 'clamp']`. */
  wrap?: TextureWrapping;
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
  #wrap: TextureWrapping;
  #filter: TextureFilter;
  #mipmaps: boolean;

  constructor(source: TextureSource, options: TextureOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'colorSpace', 'wrap', 'filter', 'mipmaps'], {
      flipY: 'images are uploaded upright; raw pixels are given bottom row first',
    });
    this.#source = this.#validate(source);
    this.#colorSpace = oneOf(this, 'colorSpace', options.colorSpace ?? 'srgb', COLOR_SPACES);
    this.#wrap = this.#wrapping(options.wrap ?? 'repeat');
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
    pixelChanges.set(this, (pixelChanges.get(this) ?? 0) + 1);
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

  /** Addressing outside [0, 1]: one mode, or `[u, v]` when the axes differ (a pair of equal modes reads as one). */
  get wrap(): TextureWrapping {
    return this.#wrap;
  }

  set wrap(value: TextureWrapping) {
    this.#wrap = this.#wrapping(value);
    this.touch();
  }

  /** Addressing along u (GL's S axis, the image's rows). */
  get wrapS(): TextureWrap {
    return typeof this.#wrap === 'string' ? this.#wrap : this.#wrap[0];
  }

  /** Addressing along v (GL's T axis, up the image). */
  get wrapT(): TextureWrap {
    return typeof this.#wrap === 'string' ? this.#wrap : this.#wrap[1];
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
    pixelChanges.set(this, (pixelChanges.get(this) ?? 0) + 1);
    this.touch();
  }

  #wrapping(value: unknown): TextureWrapping {
    if (!Array.isArray(value)) return oneOf(this, 'wrap', value, WRAPS);
    if (value.length !== 2)
      invalid(this, 'wrap', `one of ${WRAPS.map((w) => JSON.stringify(w)).join(', ')}, or [u, v] of two`, value);
    const u = oneOf(this, 'wrap[0]', value[0], WRAPS);
    const v = oneOf(this, 'wrap[1]', value[1], WRAPS);
    return u === v ? u : Object.freeze([u, v] as const);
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

/** How often each texture's pixels were replaced or marked changed (absent: never), apart from its other settings. */
const pixelChanges = new WeakMap<Texture, number>();

/** Counts the replacements of `texture`'s source and its `markChanged()` calls, so a saved file knows its image still stands. */
export function texturePixelChanges(texture: Texture): number {
  return pixelChanges.get(texture) ?? 0;
}
