import { GLError } from './errors.js';
import { GpuResource, type ResourceOwner } from './resources.js';

/** A vertex array object. */
export class GpuVertexArray extends GpuResource {
  /** The GL vertex array object. */
  readonly handle: WebGLVertexArrayObject;

  constructor(owner: ResourceOwner, label = 'vertex array') {
    super(owner, 'vertex-array', label);
    const handle = owner.gl.createVertexArray();
    if (!handle) throw new GLError(`could not create vertex array "${label}"`);
    this.handle = handle;
  }

  /** Binds the VAO (null unbinds). */
  bind(): void {
    this.assertAlive();
    this.owner.gl.bindVertexArray(this.handle);
  }

  protected release(gl: WebGL2RenderingContext): void {
    gl.deleteVertexArray(this.handle);
  }
}
