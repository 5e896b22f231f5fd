/**
 * The prefiltered maps of environment lights, made on the GPU when an environment
 * first lights a frame and again when its version changes (a new image, cube size) or,
 * for a captured environment, right after each capture,
 * freed when no frame used them for a while: a specular cube whose mip levels hold the
 * environment convolved with GGX lobes of rising roughness, an irradiance cube, and
 * the split-sum table of the BRDF (one per renderer, shared by all environments).
 */
import { CubeColorTarget } from '../../gl/cube-color-target.js';
import type { DepthFormat } from '../../gl/framebuffer.js';
import { fullScreenPassState } from '../../gl/render-state.js';
import type { GLDevice } from '../../gl/device.js';
import { DeviceLimitError, GLError } from '../../gl/errors.js';
import { GpuResource } from '../../gl/resources.js';
import type { EnvironmentLight, EquirectangularImage } from '../../scene/environment-light.js';
import {
  composePrefilterProgram,
  IRRADIANCE_SIZE,
  type PrefilterStep,
  prefilterProgramKey,
} from '../../shaders/environment-prefilter-programs.js';
import type { GpuProgram } from '../../gl/program.js';
import type { ProgramCache } from '../../shaders/program-cache.js';

/** Texels per side of the BRDF table (cos(n, v) across, roughness up). */
export const BRDF_TABLE_SIZE = 32;
/** Roughness levels of the specular cube: level k holds roughness k / (levels − 1). */
export const SPECULAR_LEVELS = 6;

/**
 * A float texture (cube or 2D) the prefilter renders into: single floats where they
 * can be filtered, else half floats. Each PBR fragment in an environment filters
 * three of them (eight texels trilinear, four and four), and a software rasteriser
 * (SwiftShader) converts every half-float texel it filters: with single floats the
 * benchmark's frame took 0.63× as long, for twice the memory.
 */
class PrefilterTexture extends GpuResource {
  readonly handle: WebGLTexture;

  constructor(
    owner: GLDevice,
    readonly target: GLenum,
    size: number,
    levels: number,
    label: string,
  ) {
    super(owner, 'texture', label);
    const { gl } = owner;
    const handle = gl.createTexture();
    if (!handle) {
      this.abandon();
      throw new GLError(`could not create texture "${label}"`);
    }
    this.handle = handle;
    gl.bindTexture(target, handle);
    const single = owner.capabilities.floatLinearFiltering;
    gl.texStorage2D(target, levels, single ? gl.RGBA32F : gl.RGBA16F, size, size);
    gl.texParameteri(target, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(target, gl.TEXTURE_MIN_FILTER, levels > 1 ? gl.LINEAR_MIPMAP_LINEAR : gl.LINEAR);
    gl.texParameteri(target, gl.TEXTURE_MAX_LEVEL, levels - 1);
    for (const wrap of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R])
      gl.texParameteri(target, wrap, gl.CLAMP_TO_EDGE);
    gl.bindTexture(target, null);
    let bytes = 0;
    for (let l = 0; l < levels; l++) bytes += Math.max(1, size >> l) ** 2 * (single ? 16 : 8);
    this.byteSize = bytes * (target === gl.TEXTURE_CUBE_MAP ? 6 : 1);
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteTexture(this.handle);
  }
}

/** The uploaded environment image (RGBA16F with mipmaps, repeating in longitude). */
class EquirectangularTexture extends GpuResource {
  readonly handle: WebGLTexture;

  constructor(owner: GLDevice, light: EnvironmentLight, image: EquirectangularImage) {
    super(owner, 'texture', `${light.label()} image`);
    const { gl } = owner;
    const { width, height, data } = image;
    const handle = gl.createTexture();
    if (!handle) {
      this.abandon();
      throw new GLError(`could not create the texture of ${light.label()}`);
    }
    this.handle = handle;
    const rgba = data.length === width * height * 4 ? data : expandToRgba(data, width * height);
    gl.bindTexture(gl.TEXTURE_2D, handle);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA16F, width, height, 0, gl.RGBA, gl.FLOAT, rgba);
    gl.generateMipmap(gl.TEXTURE_2D);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.REPEAT);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    gl.bindTexture(gl.TEXTURE_2D, null);
    this.byteSize = width * height * 8;
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteTexture(this.handle);
  }
}

/** The six faces of one level of a cube. */
function cubeViews(level: number): { face: number; level: number }[] {
  return [0, 1, 2, 3, 4, 5].map((face) => ({ face, level }));
}

function expandToRgba(rgb: Float32Array, texels: number): Float32Array {
  const out = new Float32Array(texels * 4);
  for (let i = 0; i < texels; i++) {
    out[4 * i] = rgb[3 * i]!;
    out[4 * i + 1] = rgb[3 * i + 1]!;
    out[4 * i + 2] = rgb[3 * i + 2]!;
    out[4 * i + 3] = 1;
  }
  return out;
}

/** The prefiltered maps of one environment. */
export interface PrefilteredEnvironment {
  /** Specular cube: level k is the environment convolved for roughness k / (SPECULAR_LEVELS − 1). */
  readonly specular: WebGLTexture;
  /** Cosine-weighted mean radiance around each normal (irradiance / π). */
  readonly irradiance: WebGLTexture;
  /** The BRDF's split-sum scale (red) and bias (green) of f0, by cos(n, v) and roughness. */
  readonly brdfTable: WebGLTexture;
}

interface Entry {
  readonly version: number;
  /** Texels per face of its radiance and specular cubes. */
  readonly size: number;
  /** What a captured environment's capture saw. */
  readonly capture?: readonly unknown[];
  readonly specular: PrefilterTexture;
  readonly irradiance: PrefilterTexture;
  /** A captured environment's radiance cube, kept for its next capture. */
  readonly radiance?: PrefilterTexture;
  lastUsed: number;
}

/** Prefiltered environments by light. */
export class EnvironmentLightingCache {
  private readonly entries = new Map<EnvironmentLight, Entry>();
  /** The cube each captured environment is rendered into, kept while its size and depth format hold. */
  private readonly targets = new Map<EnvironmentLight, { target: CubeColorTarget; depthFormat: DepthFormat }>();
  private table: PrefilterTexture | undefined;
  /** Environments prefiltered so far. */
  renders = 0;
  /**
   * Whether a capture pass is drawing: captured environments then light nothing, so
   * that a capture is one bounce whichever capture ran before it.
   */
  capturing = false;

  constructor(
    private readonly device: GLDevice,
    private readonly clock: { readonly frame: number },
    private readonly programs: ProgramCache,
  ) {}

  /**
   * The maps of `light`, prefiltered now when missing or out of date; a captured
   * environment's are those of its last capture (`captured`), undefined before it and
   * while any capture is drawing (a shape seen in another environment's capture).
   */
  get(light: EnvironmentLight): PrefilteredEnvironment | undefined {
    const { frame } = this.clock;
    let entry = this.entries.get(light);
    const image = light.equirectangular;
    if (!image) {
      if (this.capturing || !entry?.specular.alive || !entry.irradiance.alive) return undefined;
    } else if (!entry || entry.version !== light.version || !entry.specular.alive || !entry.irradiance.alive) {
      if (entry) this.free(entry);
      entry = this.prefilter(light, (radiance) => this.fromImage(light, image, radiance));
      this.entries.set(light, entry);
    }
    entry.lastUsed = frame;
    return { specular: entry.specular.handle, irradiance: entry.irradiance.handle, brdfTable: this.brdfTable() };
  }

  /** Whether the maps of captured `light` show `signature` (what its capture saw), so that it need not be captured again. */
  captureIsCurrent(light: EnvironmentLight, signature: readonly unknown[]): boolean {
    const entry = this.entries.get(light);
    const previous = entry?.capture;
    return (
      entry?.specular.alive === true &&
      entry.irradiance.alive &&
      previous !== undefined &&
      previous.length === signature.length &&
      previous.every((v, i) => v === signature[i])
    );
  }

  /** Prefilters the cube just captured for `light` (linear radiance, `light.cubeSize` per face) showing `signature`. */
  captured(light: EnvironmentLight, cube: WebGLTexture, signature: readonly unknown[]): void {
    // An animated scene is captured every frame: its textures are drawn again, not made again, while the size holds.
    const previous = this.entries.get(light);
    this.entries.delete(light);
    const size = light.cubeSize;
    const entry = this.prefilter(
      light,
      (radiance) =>
        this.render(
          radiance,
          'cube-copy',
          size,
          (program) => program.setTexture('uCaptured', cube, this.device.gl.TEXTURE_CUBE_MAP),
          cubeViews(0),
        ),
      previous,
    );
    this.entries.set(light, { ...entry, capture: signature });
  }

  /** The half-float cube captured `light` is rendered into, `light.cubeSize` per face. */
  captureTarget(light: EnvironmentLight, depthFormat: DepthFormat): CubeColorTarget {
    const kept = this.targets.get(light);
    if (kept?.target.alive && kept.target.size === light.cubeSize && kept.depthFormat === depthFormat)
      return kept.target;
    kept?.target.dispose();
    const target = new CubeColorTarget(
      this.device,
      light.cubeSize,
      depthFormat,
      `capture of ${light.label()}`,
      'rgba16f',
    );
    this.targets.set(light, { target, depthFormat });
    return target;
  }

  /** Frees the maps (and capture cubes) of environments no frame has used since `frame`. */
  evictUnusedSince(frame: number): void {
    for (const [light, entry] of this.entries) {
      if (entry.lastUsed < frame) {
        this.free(entry);
        this.entries.delete(light);
      }
    }
    for (const [light, { target }] of this.targets) {
      if (!this.entries.has(light)) {
        target.dispose();
        this.targets.delete(light);
      }
    }
  }

  /** Forgets every environment's maps; each is prefiltered again when next used. */
  invalidate(): void {
    for (const entry of this.entries.values()) this.free(entry);
    this.entries.clear();
    for (const { target } of this.targets.values()) target.dispose();
    this.targets.clear();
  }

  /** Frees every map. */
  dispose(): void {
    this.invalidate();
    this.table?.dispose();
    this.table = undefined;
  }

  private free(entry: Entry): void {
    entry.specular.dispose();
    entry.irradiance.dispose();
    entry.radiance?.dispose();
  }

  private brdfTable(): WebGLTexture {
    if (this.table?.alive) return this.table.handle;
    const { device } = this;
    const table = new PrefilterTexture(device, device.gl.TEXTURE_2D, BRDF_TABLE_SIZE, 1, 'split-sum BRDF table');
    this.render(table, 'brdf-table', BRDF_TABLE_SIZE, () => {}, [{ face: -1, level: 0 }]);
    this.table = table;
    return table.handle;
  }

  /** Resamples an equirectangular image onto level 0 of `radiance`. */
  private fromImage(light: EnvironmentLight, image: EquirectangularImage, radiance: PrefilterTexture): void {
    const texture = new EquirectangularTexture(this.device, light, image);
    try {
      // The image's level whose texels are about as wide as a cube texel (a quarter turn per face).
      const lod = Math.max(0, Math.log2(image.width / (4 * light.cubeSize)));
      this.render(
        radiance,
        'equirectangular-to-cube',
        light.cubeSize,
        (program) => {
          program.set({ uLod: lod });
          program.setTexture('uEquirectangular', texture.handle);
        },
        cubeViews(0),
      );
    } finally {
      texture.dispose();
    }
  }

  /**
   * The maps of `light` from the radiance `fill` draws into level 0 of a cube of
   * `light.cubeSize`. A capture's textures are those of its previous entry `kept`
   * when they are of that size (kept with its radiance cube); others are freed.
   */
  private prefilter(light: EnvironmentLight, fill: (radiance: PrefilterTexture) => void, kept?: Entry): Entry {
    const { device } = this;
    const { gl } = device;
    if (!device.capabilities.floatRenderTargets) {
      throw new DeviceLimitError(
        light.label(),
        'EXT_color_buffer_float',
        'is prefiltered into float cube maps, which this context cannot render to',
      );
    }
    const size = light.cubeSize;
    const maxLevel = Math.log2(size);
    const reuse =
      kept?.size === size && kept.specular.alive && kept.irradiance.alive && kept.radiance?.alive ? kept : undefined;
    if (kept && !reuse) this.free(kept);
    const captured = light.capture !== undefined;
    const radiance =
      reuse?.radiance ??
      new PrefilterTexture(device, gl.TEXTURE_CUBE_MAP, size, maxLevel + 1, `${light.label()} radiance`);
    const specular =
      reuse?.specular ??
      new PrefilterTexture(device, gl.TEXTURE_CUBE_MAP, size, SPECULAR_LEVELS, `${light.label()} specular`);
    const irradiance =
      reuse?.irradiance ??
      new PrefilterTexture(device, gl.TEXTURE_CUBE_MAP, IRRADIANCE_SIZE, 1, `${light.label()} irradiance`);
    try {
      fill(radiance);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, radiance.handle);
      gl.generateMipmap(gl.TEXTURE_CUBE_MAP);
      for (let level = 0; level < SPECULAR_LEVELS; level++) {
        const roughness = level / (SPECULAR_LEVELS - 1);
        this.render(
          specular,
          'specular',
          size,
          (program) => {
            program.set({
              uRoughness: roughness,
              uTexelSolidAngle: (4 * Math.PI) / (6 * size * size),
              // Level 0 (a mirror) reads the source texel for texel.
              uMaxSourceLevel: level === 0 ? 0 : maxLevel,
            });
            program.setTexture('uRadiance', radiance.handle, gl.TEXTURE_CUBE_MAP);
          },
          cubeViews(level),
        );
      }
      this.render(
        irradiance,
        'irradiance',
        IRRADIANCE_SIZE,
        (program) => {
          program.set({ uSourceLevel: Math.max(0, maxLevel - Math.log2(IRRADIANCE_SIZE)) });
          program.setTexture('uRadiance', radiance.handle, gl.TEXTURE_CUBE_MAP);
        },
        cubeViews(0),
      );
    } catch (error) {
      specular.dispose();
      irradiance.dispose();
      radiance.dispose();
      throw error;
    }
    // An image is prefiltered once per version: its radiance cube is not needed again.
    if (!captured) radiance.dispose();
    this.renders++;
    return {
      version: light.version,
      size,
      specular,
      irradiance,
      ...(captured ? { radiance } : {}),
      lastUsed: this.clock.frame,
    };
  }

  /** Draws `step` into each face and level of `target` (face −1: a 2D texture). */
  private render(
    target: PrefilterTexture,
    step: PrefilterStep,
    size: number,
    bind: (program: GpuProgram) => void,
    views: readonly { face: number; level: number }[],
  ): void {
    const { device } = this;
    const { gl } = device;
    const program = this.programs.get(prefilterProgramKey(step), () => composePrefilterProgram(step));
    const bound = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const framebuffer = gl.createFramebuffer();
    if (!framebuffer) throw new GLError(`could not create a framebuffer to prefilter "${target.label}"`);
    try {
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.bindVertexArray(null);
      program.use();
      bind(program);
      for (const { face, level } of views) {
        const levelSize = Math.max(1, size >> level);
        const faceTarget = face < 0 ? gl.TEXTURE_2D : gl.TEXTURE_CUBE_MAP_POSITIVE_X + face;
        gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, faceTarget, target.handle, level);
        const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
        if (status !== gl.FRAMEBUFFER_COMPLETE)
          throw new GLError(
            `prefiltering "${target.label}": face ${face} level ${level} is incomplete (0x${status.toString(16)})`,
          );
        device.state.push(fullScreenPassState([0, 0, levelSize, levelSize]));
        try {
          program.set({ uFace: Math.max(face, 0), uSize: levelSize });
          gl.drawArrays(gl.TRIANGLES, 0, 3);
        } finally {
          device.state.pop();
        }
      }
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, bound);
      gl.deleteFramebuffer(framebuffer);
    }
  }
}
