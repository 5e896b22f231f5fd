import { DeviceLimitError, FramebufferIncompleteError, GLError } from './errors.js';
import { GpuRenderbuffer } from './renderbuffer.js';
import { GpuResource, type ResourceOwner } from './resources.js';
import { GpuTexture, isDepthFormat, type TextureFormat } from './texture.js';

/** Depth (and stencil) attachment formats. */
export type DepthFormat = 'depth24' | 'depth24-stencil8' | 'depth32f' | 'depth32f-stencil8';

/** Whether a depth format carries an 8-bit stencil too. */
export function hasStencil(format: DepthFormat): boolean {
  return format === 'depth24-stencil8' || format === 'depth32f-stencil8';
}

/** How a render target is created. */
export interface RenderTargetOptions {
  /** Width in pixels. */
  width: number;
  /** Height in pixels. */
  height: number;
  /** One texture per colour attachment (MRT); an empty list makes a depth-only target. */
  color?: TextureFormat[];
  /** Depth (and stencil) attachment: a sampleable texture or a renderbuffer. */
  depth?: {
    /** The attachment's format. */
    format: DepthFormat;
    /** A texture that later passes can sample, instead of a renderbuffer. */
    sampled?: boolean;
    /** Sampled with hardware depth comparison (shadow lookups). */
    compare?: boolean;
  } | null;
  /** Names the target in errors and resource listings. */
  label?: string;
}

const floatFormats: readonly TextureFormat[] = ['rgba16f', 'rgba32f', 'r32f'];

/** An offscreen framebuffer with its attachments; disposing it disposes them. */
export class RenderTarget extends GpuResource {
  /** The GL framebuffer. */
  readonly handle: WebGLFramebuffer;
  /** Width in pixels. */
  readonly width: number;
  /** Height in pixels. */
  readonly height: number;
  /** The colour attachments, in attachment order. */
  readonly colorTextures: readonly GpuTexture[];
  /** The depth attachment when it is a sampled texture, else null. */
  readonly depthTexture: GpuTexture | null = null;
  /** The depth attachment's format, or null without one. */
  readonly depthFormat: DepthFormat | null;
  private readonly depthRenderbuffer: GpuRenderbuffer | null = null;

  constructor(owner: ResourceOwner, options: RenderTargetOptions) {
    const label = options.label ?? `target ${options.width}x${options.height}`;
    super(owner, 'framebuffer', label);
    const { gl } = owner;
    const { width, height } = options;
    const colorFormats = options.color ?? ['rgba8'];
    const depth = options.depth === undefined ? { format: 'depth24-stencil8' as const } : options.depth;
    this.width = width;
    this.height = height;
    this.depthFormat = depth?.format ?? null;
    // Beyond the limits the attachments are refused with GL_INVALID_VALUE and the target draws nothing.
    const max = Math.min(
      gl.getParameter(gl.MAX_TEXTURE_SIZE) as number,
      gl.getParameter(gl.MAX_RENDERBUFFER_SIZE) as number,
    );
    if (width > max || height > max) {
      this.abandon();
      throw new DeviceLimitError(
        `render target "${label}"`,
        'MAX_TEXTURE_SIZE, MAX_RENDERBUFFER_SIZE',
        `${width}×${height} pixels, and this GPU's render targets have at most ${max} per side; draw a smaller canvas or a smaller map`,
      );
    }
    const bad = colorFormats.findIndex(isDepthFormat);
    const handle = bad < 0 ? gl.createFramebuffer() : null;
    if (!handle) {
      this.abandon();
      throw new GLError(
        bad >= 0
          ? `target "${label}": colour attachment ${bad} has depth format ${colorFormats[bad]}`
          : `could not create framebuffer "${label}"`,
      );
    }
    this.handle = handle;
    // Targets may be made mid-frame (a shadow map on first use): the frame's binding must survive.
    const bound = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const made: GpuResource[] = [];
    try {
      gl.bindFramebuffer(gl.FRAMEBUFFER, handle);
      this.colorTextures = colorFormats.map((format, i) => {
        // Float textures are not filterable everywhere (OES_texture_float_linear); texelFetch needs no filter.
        const filter = floatFormats.includes(format) ? 'nearest' : 'linear';
        const texture = new GpuTexture(owner, { width, height, format, filter, label: `${label} colour ${i}` });
        made.push(texture);
        gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + i, gl.TEXTURE_2D, texture.handle, 0);
        return texture;
      });
      if (depth) {
        const attachment = hasStencil(depth.format) ? gl.DEPTH_STENCIL_ATTACHMENT : gl.DEPTH_ATTACHMENT;
        if (depth.sampled) {
          // A comparing depth texture filters its comparisons bilinearly (hardware PCF); a
          // plain one is read as values, which filtering would blend across edges.
          this.depthTexture = new GpuTexture(owner, {
            width,
            height,
            format: depth.format,
            filter: depth.compare ? 'linear' : 'nearest',
            compare: depth.compare ?? false,
            label: `${label} depth`,
          });
          made.push(this.depthTexture);
          gl.framebufferTexture2D(gl.FRAMEBUFFER, attachment, gl.TEXTURE_2D, this.depthTexture.handle, 0);
        } else {
          this.depthRenderbuffer = new GpuRenderbuffer(owner, depth.format, width, height, `${label} depth`);
          made.push(this.depthRenderbuffer);
          gl.framebufferRenderbuffer(gl.FRAMEBUFFER, attachment, gl.RENDERBUFFER, this.depthRenderbuffer.handle);
        }
      }
      const buffers = this.colorTextures.map((_, i) => gl.COLOR_ATTACHMENT0 + i);
      gl.drawBuffers(buffers.length > 0 ? buffers : [gl.NONE]);
      if (buffers.length === 0) gl.readBuffer(gl.NONE);
      const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
      if (status !== gl.FRAMEBUFFER_COMPLETE) {
        throw new FramebufferIncompleteError(
          `render target "${label}" is incomplete (status 0x${status.toString(16)}); check that its formats are renderable on this context`,
        );
      }
    } catch (error) {
      for (const r of made) r.dispose();
      gl.deleteFramebuffer(handle);
      this.abandon();
      throw error;
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, bound);
    }
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteFramebuffer(this.handle);
    this.depthRenderbuffer?.dispose();
    for (const t of this.colorTextures) t.dispose();
    this.depthTexture?.dispose();
  }
}
