/**
 * A depth cube map with one framebuffer per face: the shadow map of a point light.
 * Sampled with hardware comparison (`samplerCubeShadow`, bilinear, so each
 * tap is a 2×2 percentage-closer filter). Disposing it frees the faces' framebuffers.
 */
import { FramebufferIncompleteError, GLError } from './errors.js';
import { GpuResource, type ResourceOwner } from './resources.js';

/** The six faces in GL order: +X, −X, +Y, −Y, +Z, −Z. */
export const cubeFaces = ['+x', '-x', '+y', '-y', '+z', '-z'] as const;

/**
 * Per face, in `cubeFaces` order, the direction a camera rendering it looks along and
 * its up vector: GL's cube faces have their t axis flipped, and these views match the
 * layout that sampling by direction expects.
 */
export const cubeFaceAxes: ReadonlyArray<
  readonly [readonly [number, number, number], readonly [number, number, number]]
> = [
  [
    [1, 0, 0],
    [0, -1, 0],
  ],
  [
    [-1, 0, 0],
    [0, -1, 0],
  ],
  [
    [0, 1, 0],
    [0, 0, 1],
  ],
  [
    [0, -1, 0],
    [0, 0, -1],
  ],
  [
    [0, 0, 1],
    [0, -1, 0],
  ],
  [
    [0, 0, -1],
    [0, -1, 0],
  ],
];

/** A comparing depth cube map that can be rendered face by face. */
export class CubeDepthTarget extends GpuResource {
  readonly handle: WebGLTexture;
  /** Framebuffers of the faces, in `cubeFaces` order. */
  readonly faces: readonly WebGLFramebuffer[];

  /** A `size`² per face cube of 24-bit depth, with an 8-bit stencil when `stencil` (for CSG drawn into it). */
  constructor(
    owner: ResourceOwner,
    readonly size: number,
    label = `depth cube ${size}`,
    readonly stencil = false,
  ) {
    super(owner, 'texture', label);
    const { gl } = owner;
    const handle = Number.isInteger(size) && size >= 1 ? gl.createTexture() : null;
    if (!handle) {
      this.abandon();
      throw new GLError(`could not create depth cube "${label}" of size ${size}`);
    }
    this.handle = handle;
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, handle);
    gl.texStorage2D(gl.TEXTURE_CUBE_MAP, 1, stencil ? gl.DEPTH24_STENCIL8 : gl.DEPTH_COMPONENT24, size, size);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    for (const wrap of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R])
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, wrap, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_COMPARE_MODE, gl.COMPARE_REF_TO_TEXTURE);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_COMPARE_FUNC, gl.LEQUAL);
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, null);
    // Targets may be made mid-frame (a shadow map on first use): the frame's binding must survive.
    const bound = gl.getParameter(gl.FRAMEBUFFER_BINDING) as WebGLFramebuffer | null;
    const faces: WebGLFramebuffer[] = [];
    try {
      for (let i = 0; i < 6; i++) {
        const fb = gl.createFramebuffer();
        if (!fb) throw new GLError(`could not create framebuffer for face ${cubeFaces[i]} of "${label}"`);
        faces.push(fb);
        gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
        gl.framebufferTexture2D(
          gl.FRAMEBUFFER,
          stencil ? gl.DEPTH_STENCIL_ATTACHMENT : gl.DEPTH_ATTACHMENT,
          gl.TEXTURE_CUBE_MAP_POSITIVE_X + i,
          handle,
          0,
        );
        gl.drawBuffers([gl.NONE]);
        gl.readBuffer(gl.NONE);
        const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
        if (status !== gl.FRAMEBUFFER_COMPLETE) {
          throw new FramebufferIncompleteError(
            `face ${cubeFaces[i]} of depth cube "${label}" is incomplete (status 0x${status.toString(16)})`,
          );
        }
      }
    } catch (error) {
      for (const fb of faces) gl.deleteFramebuffer(fb);
      gl.deleteTexture(handle);
      this.abandon();
      throw error;
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, bound);
    }
    this.faces = faces;
    this.byteSize = 6 * size * size * 4;
  }

  protected release(gl: WebGL2RenderingContext): void {
    for (const fb of this.faces) gl.deleteFramebuffer(fb);
    gl.deleteTexture(this.handle);
  }
}
