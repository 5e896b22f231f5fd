import { GLError } from './errors.js';
import { GpuResource, type ResourceOwner } from './resources.js';

/** A vertex or index buffer. */
export class GpuBuffer extends GpuResource {
  /** The GL buffer. */
  readonly handle: WebGLBuffer;
  /** `ARRAY_BUFFER` or `ELEMENT_ARRAY_BUFFER`. */
  readonly target: GLenum;

  constructor(owner: ResourceOwner, target: 'vertex' | 'index', data: ArrayBufferView, label: string = target) {
    super(owner, 'buffer', label);
    const { gl } = owner;
    this.target = target === 'vertex' ? gl.ARRAY_BUFFER : gl.ELEMENT_ARRAY_BUFFER;
    const handle = gl.createBuffer();
    if (!handle) throw new GLError(`could not create buffer "${label}"`);
    this.handle = handle;
    this.upload(data);
  }

  /** Replaces the buffer's contents. */
  upload(data: ArrayBufferView): void {
    this.assertAlive();
    const { gl } = this.owner;
    // The index binding belongs to the bound VAO (mesh draws leave theirs bound): unbind it first.
    if (this.target === gl.ELEMENT_ARRAY_BUFFER) gl.bindVertexArray(null);
    gl.bindBuffer(this.target, this.handle);
    gl.bufferData(this.target, data, gl.STATIC_DRAW);
    this.byteSize = data.byteLength;
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteBuffer(this.handle);
  }
}
