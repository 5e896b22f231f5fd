import { FramebufferIncompleteError, GLError } from './errors.js';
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
  width: number;
  height: number;
  /** One texture per colour attachment (MRT); an empty list makes a depth-only target. */
  color?: TextureFormat[];
  /** Depth (and stencil) attachment: a sampleable texture or a renderbuffer. */
  depth?: { format: DepthFormat; sampled?: boolean; compare?: boolean } | null;
  label?: string;
}

/** An offscreen framebuffer with its attachments; disposing it disposes them. */
export class RenderTarget extends GpuResource {
  readonly handle: WebGLFramebuffer;
  readonly width: number;
  readonly height: number;
  readonly colorTextures: readonly GpuTexture[];
  readonly depthTexture: GpuTexture | null;
  private readonly depthRenderbuffer: WebGLRenderbuffer | null = null;

  constructor(owner: ResourceOwner, options: RenderTargetOptions) {
    const label = options.label ?? `target ${options.width}x${options.height}`;
    super(owner, 'framebuffer', label);
    const { gl } = owner;
    const { width, height } = options;
    const handle = gl.createFramebuffer();
    if (!handle) throw new GLError(`could not create framebuffer "${label}"`);
    this.handle = handle;
    this.width = width;
    this.height = height;
    gl.bindFramebuffer(gl.FRAMEBUFFER, handle);
    this.colorTextures = (options.color ?? ['rgba8']).map((format, i) => {
      if (isDepthFormat(format)) throw new GLError(`target "${label}": colour attachment ${i} has depth format ${format}`);
      const texture = new GpuTexture(owner, { width, height, format, filter: 'linear', label: `${label} colour ${i}` });
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + i, gl.TEXTURE_2D, texture.handle, 0);
      return texture;
    });
    const depth = options.depth === undefined ? { format: 'depth24-stencil8' as const } : options.depth;
    this.depthTexture = null;
    if (depth) {
      const attachment = hasStencil(depth.format) ? gl.DEPTH_STENCIL_ATTACHMENT : gl.DEPTH_ATTACHMENT;
      if (depth.sampled) {
        this.depthTexture = new GpuTexture(owner, {
          width, height, format: depth.format, filter: 'nearest', compare: depth.compare ?? false, label: `${label} depth`,
        });
        gl.framebufferTexture2D(gl.FRAMEBUFFER, attachment, gl.TEXTURE_2D, this.depthTexture.handle, 0);
      } else {
        this.depthRenderbuffer = gl.createRenderbuffer();
        gl.bindRenderbuffer(gl.RENDERBUFFER, this.depthRenderbuffer);
        const internal = { 'depth24': gl.DEPTH_COMPONENT24, 'depth32f': gl.DEPTH_COMPONENT32F,
          'depth24-stencil8': gl.DEPTH24_STENCIL8, 'depth32f-stencil8': gl.DEPTH32F_STENCIL8 }[depth.format];
        gl.renderbufferStorage(gl.RENDERBUFFER, internal, width, height);
        gl.framebufferRenderbuffer(gl.FRAMEBUFFER, attachment, gl.RENDERBUFFER, this.depthRenderbuffer);
        gl.bindRenderbuffer(gl.RENDERBUFFER, null);
        this.byteSize = width * height * (depth.format === 'depth32f-stencil8' ? 8 : 4);
      }
    }
    const buffers = this.colorTextures.map((_, i) => gl.COLOR_ATTACHMENT0 + i);
    gl.drawBuffers(buffers.length > 0 ? buffers : [gl.NONE]);
    if (buffers.length === 0) gl.readBuffer(gl.NONE);
    const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    if (status !== gl.FRAMEBUFFER_COMPLETE) {
      this.dispose();
      throw new FramebufferIncompleteError(`render target "${label}" is incomplete (status 0x${status.toString(16)}); check that its formats are renderable on this context`);
    }
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteFramebuffer(this.handle);
    if (this.depthRenderbuffer) gl.deleteRenderbuffer(this.depthRenderbuffer);
    for (const t of this.colorTextures) t.dispose();
    this.depthTexture?.dispose();
  }
}
