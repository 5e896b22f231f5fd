import { GLError } from './errors.js';
import { GpuResource, type ResourceOwner } from './resources.js';

/** Renderbuffer formats the layer creates (depth attachments that need not be sampled). */
export type RenderbufferFormat = 'depth24' | 'depth24-stencil8' | 'depth32f' | 'depth32f-stencil8';

/** A renderbuffer: attachment storage that is drawn into but never sampled. */
export class GpuRenderbuffer extends GpuResource {
  /** The GL renderbuffer. */
  readonly handle: WebGLRenderbuffer;

  constructor(owner: ResourceOwner, format: RenderbufferFormat, width: number, height: number, label = 'renderbuffer') {
    super(owner, 'renderbuffer', label);
    const { gl } = owner;
    const handle = gl.createRenderbuffer();
    if (!handle) {
      this.abandon();
      throw new GLError(`could not create renderbuffer "${label}"`);
    }
    this.handle = handle;
    const internal = {
      depth24: gl.DEPTH_COMPONENT24,
      depth32f: gl.DEPTH_COMPONENT32F,
      'depth24-stencil8': gl.DEPTH24_STENCIL8,
      'depth32f-stencil8': gl.DEPTH32F_STENCIL8,
    }[format];
    gl.bindRenderbuffer(gl.RENDERBUFFER, handle);
    gl.renderbufferStorage(gl.RENDERBUFFER, internal, width, height);
    gl.bindRenderbuffer(gl.RENDERBUFFER, null);
    // depth32f-stencil8 is stored as 64 bits per pixel by the drivers we know.
    this.byteSize = width * height * (format === 'depth32f-stencil8' ? 8 : 4);
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteRenderbuffer(this.handle);
  }
}
