/**
 * Image-based lighting: light arriving from every direction as an environment image
 * gives it. It is a light (poly, scoped like any light) because it lights the shapes
 * after it in its group and adds to the other lights; physically based shading
 * integrates it over each surface's BRDF (split-sum prefiltering on the GPU), every
 * other shading takes it as an ambient light of the image's mean radiance.
 */
import { Light, type LightOptions } from './light.js';
import { InvalidValueError } from './errors.js';
import { integerInRange, invalid, knownOptions, type Vector3, vector3 } from './validation.js';

/**
 * A latitude-longitude (equirectangular) image of linear radiance, float data.
 * The top row looks straight up (+Y), the bottom row straight down; the centre column
 * looks along −Z and columns to its right turn toward +X (a panorama seen from inside).
 */
export interface EquirectangularImage {
  /** Texels per row (360° of longitude). */
  readonly width: number;
  /** Rows (180° of latitude), top row first. */
  readonly height: number;
  /** Linear radiance, RGB or RGBA per texel (alpha is ignored), rows top to bottom; values finite and ≥ 0. */
  readonly data: Float32Array;
}

/**
 * An environment captured from the scene: what the shapes it does not light show,
 * seen from one point, rendered into a cube as an `EnvironmentMirror` renders its own.
 */
export interface EnvironmentCapture {
  /**
   * The point it is seen from, in the frame where the light stands (as a point light's
   * position is): under a Transform the capture point follows it.
   */
  readonly position: Vector3;
}

/** Options of an environment light: an image, or a capture of the scene. */
export interface EnvironmentLightOptions extends LightOptions {
  /** The environment's radiance; `color` (sRGB) tints it and `intensity` scales it. Not with `capture`. */
  equirectangular?: EquirectangularImage;
  /**
   * The environment is the scene seen from `position`, captured on the GPU into a cube
   * of `cubeSize` (linear half float), re-captured when the scene changes. Shapes
   * this light lights are left out of its capture. Not with `equirectangular`.
   */
  capture?: EnvironmentCapture;
  /**
   * Texels per side of the prefiltered cube map's largest face, a power of two 32–1024
   * (its mip chain holds six roughness levels, 32 down to 1 texel); default 128.
   */
  cubeSize?: number;
}

/**
 * Light from an environment image, for physically based shading: its specular part is
 * the environment prefiltered by roughness, its diffuse part the irradiance, both
 * computed on the GPU when the image first lights a frame and again after it changes.
 * Under shadings other than `PBRShading` it lights as an `AmbientLight` of the
 * image's mean radiance. One environment light may reach a shape.
 *
 * @example
 * ```ts
 * const sky = new EnvironmentLight({ equirectangular: { width: 64, height: 32, data } });
 * const scene = new Scene([sky, new PBRShading({ metallic: 1, roughness: 0.3 }), ball]);
 * ```
 */
export class EnvironmentLight extends Light {
  #image: EquirectangularImage | undefined;
  #capture: EnvironmentCapture | undefined;
  #mean: [number, number, number];
  #cubeSize: number;

  constructor(options: EnvironmentLightOptions) {
    super(options);
    knownOptions(this, options, ['name', 'color', 'intensity', 'equirectangular', 'capture', 'cubeSize'], {
      envMap: 'give the image as "equirectangular": { width, height, data }',
      environment: 'give the image as "equirectangular": { width, height, data }',
    });
    this.#cubeSize = cubeSize(this, options.cubeSize ?? 128);
    if ((options.equirectangular === undefined) === (options.capture === undefined)) {
      throw new InvalidValueError(
        this.label(),
        'equirectangular',
        options.capture === undefined
          ? 'is missing; give an image, or "capture": { position } to capture the scene'
          : 'and "capture" are both given; an environment is an image or a capture of the scene, not both',
      );
    }
    if (options.capture !== undefined) {
      this.#capture = this.#checkedCapture(options.capture);
      this.#mean = [0, 0, 0];
    } else {
      this.#image = this.#checked(options.equirectangular);
      this.#mean = meanRadiance(this.#image);
    }
  }

  /** @inheritdoc */
  get kind(): string {
    return 'EnvironmentLight';
  }

  /** The environment image; undefined for a captured environment. */
  get equirectangular(): EquirectangularImage | undefined {
    return this.#image;
  }

  /** Replaces the image (ending a capture); the prefiltered maps are made again for the next frame. */
  set equirectangular(value: EquirectangularImage) {
    this.#image = this.#checked(value);
    this.#capture = undefined;
    this.#mean = meanRadiance(this.#image);
    this.touch();
  }

  /** Where the environment is captured from the scene; undefined for an image. */
  get capture(): EnvironmentCapture | undefined {
    return this.#capture;
  }

  /** Captures the scene from a point instead of the image; it is captured for the next frame. */
  set capture(value: EnvironmentCapture) {
    this.#capture = this.#checkedCapture(value);
    this.#image = undefined;
    this.#mean = [0, 0, 0];
    this.touch();
  }

  /** Texels per side of the prefiltered cube's largest face. */
  get cubeSize(): number {
    return this.#cubeSize;
  }

  set cubeSize(value: number) {
    this.#cubeSize = cubeSize(this, value);
    this.touch();
  }

  /**
   * The image's mean radiance over the sphere (linear, before `color` and `intensity`);
   * 0 for a captured environment, whose radiance only the GPU knows.
   */
  get meanRadiance(): readonly [number, number, number] {
    return this.#mean;
  }

  #checkedCapture(capture: unknown): EnvironmentCapture {
    if (typeof capture !== 'object' || capture === null) invalid(this, 'capture', '{ position: [x, y, z] }', capture);
    knownOptions(this, capture, ['position'], {}, 'capture');
    return Object.freeze({ position: vector3(this, 'capture.position', (capture as { position?: unknown }).position) });
  }

  #checked(image: unknown): EquirectangularImage {
    const expected = '{ width, height, data: Float32Array } of linear RGB or RGBA radiance';
    if (typeof image !== 'object' || image === null) invalid(this, 'equirectangular', expected, image);
    const { width, height, data } = image as Partial<EquirectangularImage>;
    const w = integerInRange(this, 'equirectangular.width', width, 1, 1 << 16);
    const h = integerInRange(this, 'equirectangular.height', height, 1, 1 << 15);
    if (!(data instanceof Float32Array)) invalid(this, 'equirectangular.data', 'a Float32Array', data);
    if (data.length !== w * h * 3 && data.length !== w * h * 4) {
      throw new InvalidValueError(
        this.label(),
        'equirectangular.data',
        `has ${data.length} values; a ${w}×${h} image has ${w * h * 3} (RGB) or ${w * h * 4} (RGBA)`,
      );
    }
    for (let i = 0; i < data.length; i++) {
      const v = data[i]!;
      if (!(v >= 0 && v < Infinity)) {
        throw new InvalidValueError(
          this.label(),
          'equirectangular.data',
          `value ${i} is ${v}; radiance is finite and ≥ 0`,
        );
      }
    }
    return { width: w, height: h, data };
  }
}

function cubeSize(light: EnvironmentLight, value: unknown): number {
  // Six roughness levels need a mip chain of six: 32 texels down to 1.
  const size = integerInRange(light, 'cubeSize', value, 32, 1024);
  if ((size & (size - 1)) !== 0) invalid(light, 'cubeSize', 'a power of two from 32 to 1024', value);
  return size;
}

/** The mean over the sphere: each row weighted by the solid angle it covers. */
function meanRadiance({ width, height, data }: EquirectangularImage): [number, number, number] {
  const channels = data.length / (width * height);
  let r = 0;
  let g = 0;
  let b = 0;
  for (let y = 0; y < height; y++) {
    // The fraction of the sphere one texel of this row covers.
    const w = (Math.cos((Math.PI * y) / height) - Math.cos((Math.PI * (y + 1)) / height)) / (2 * width);
    for (let x = 0; x < width; x++) {
      const i = (y * width + x) * channels;
      r += data[i]! * w;
      g += data[i + 1]! * w;
      b += data[i + 2]! * w;
    }
  }
  return [r, g, b];
}
