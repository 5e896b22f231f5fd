/**
 * A colour cube map with a depth renderbuffer shared by its six faces, each face a
 * framebuffer of its own: the dynamic environment map of a reflector. The
 * colour is `SRGB8_ALPHA8`, so passes write linear light that is stored sRGB-encoded
 * and decoded again when sampled; or `RGBA16F` where light above 1 must survive (an
 * environment light's capture).
 */
import { FramebufferIncompleteError, GLError } from './errors.js';
import type { DepthFormat } from './framebuffer.js';
import { GpuRenderbuffer } from './renderbuffer.js';
import { GpuResource, type ResourceOwner } from './resources.js';

/** A renderable colour cube map. */
export class CubeColorTarget extends GpuResource {
  readonly handle: WebGLTexture;
  /** Framebuffers of the faces, +X, −X, +Y, −Y, +Z, −Z. */
  readonly faces: readonly WebGLFramebuffer[];
  private readonly depth: GpuRenderbuffer;

  /** A `size`² per face cube with `depthFormat` depth. */
  constructor(
    owner: ResourceOwner,
    readonly size: number,
    depthFormat: DepthFormat,
    label = `colour cube ${size}`,
    format: 'srgb8' | 'rgba16f' = 'srgb8',
  ) {
    super(owner, 'texture', label);
    const { gl } = owner;
    const handle = Number.isInteger(size) && size >= 1 ? gl.createTexture() : null;
    if (!handle) {
      this.abandon();
      throw new GLError(`could not create colour cube "${label}" of size ${size}`);
    }
    this.handle = handle;
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, handle);
    gl.texStorage2D(gl.TEXTURE_CUBE_MAP, 1, format === 'srgb8' ? gl.SRGB8_ALPHA8 : gl.RGBA16F, size, size);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    for (const wrap of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R])
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, wrap, gl.CLAMP_TO_EDGE);
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    this.depth = new GpuRenderbuffer(owner, depthFormat, size, size, `${label} depth`);
    const bound = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const faces: WebGLFramebuffer[] = [];
    const attachment =
      depthFormat === 'depth24-stencil8' || depthFormat === 'depth32f-stencil8'
        ? gl.DEPTH_STENCIL_ATTACHMENT
        : gl.DEPTH_ATTACHMENT;
    try {
      for (let i = 0; i < 6; i++) {
        const fb = gl.createFramebuffer();
        if (!fb) throw new GLError(`could not create framebuffer for face ${i} of "${label}"`);
        faces.push(fb);
        gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
        gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + i, handle, 0);
        gl.framebufferRenderbuffer(gl.FRAMEBUFFER, attachment, gl.RENDERBUFFER, this.depth.handle);
        const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
        if (status !== gl.FRAMEBUFFER_COMPLETE)
          throw new FramebufferIncompleteError(
            `face ${i} of colour cube "${label}" is incomplete (status 0x${status.toString(16)})`,
          );
      }
    } catch (error) {
      for (const fb of faces) gl.deleteFramebuffer(fb);
      this.depth.dispose();
      gl.deleteTexture(handle);
      this.abandon();
      throw error;
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, bound);
    }
    this.faces = faces;
    this.byteSize = 6 * size * size * (format === 'srgb8' ? 4 : 8);
  }

  protected release(gl: WebGL2RenderingContext): void {
    for (const fb of this.faces) gl.deleteFramebuffer(fb);
    this.depth.dispose();
    gl.deleteTexture(this.handle);
  }
}
