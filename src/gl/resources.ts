import { DisposedResourceError } from './errors.js';

/** The kinds of GPU object the layer tracks. */
export type ResourceKind = 'buffer' | 'texture' | 'framebuffer' | 'renderbuffer' | 'program' | 'vertex-array' | 'query';

/** What a resource needs from its device: the live context and the registry. */
export interface ResourceOwner {
  /** The context the resource lives in. */
  readonly gl: WebGL2RenderingContext;
  /** The registry that counts live resources. */
  readonly resources: ResourceRegistry;
  /** Incremented by every context restore; resources of an older epoch are dead. */
  readonly epoch: number;
  /**
   * The program `GpuProgram.use()` last bound on this context, so binding it again
   * sends nothing; undefined when unknown. Code that binds programs otherwise (or
   * restores a bound program) sets it to undefined.
   */
  boundProgram?: WebGLProgram | null | undefined;
}

/**
 * Counts live GPU objects per kind and their approximate memory, so tests can prove
 * that disposal returns the count to zero and benchmarks can report GPU memory.
 */
export class ResourceRegistry {
  private readonly live = new Set<GpuResource>();
  /** The sum of the live resources' `byteSize`, kept as they change, so a frame can ask for it at no cost. */
  private bytes = 0;

  /** @internal Called by every resource's constructor. */
  register(resource: GpuResource): void {
    this.live.add(resource);
    this.bytes += resource.byteSize;
  }

  /** @internal Called by `dispose()`. */
  unregister(resource: GpuResource): void {
    if (this.live.delete(resource)) this.bytes -= resource.byteSize;
  }

  /** @internal Called when a live resource's size changes (a buffer re-uploaded, say). */
  resized(resource: GpuResource, from: number, to: number): void {
    if (this.live.has(resource)) this.bytes += to - from;
  }

  /** Number of live resources, of one kind or of all. */
  count(kind?: ResourceKind): number {
    if (!kind) return this.live.size;
    let n = 0;
    for (const r of this.live) if (r.kind === kind) n++;
    return n;
  }

  /** Approximate bytes of GPU memory held by live buffers, textures and renderbuffers. */
  byteSize(): number {
    return this.bytes;
  }

  /** @internal On context loss every handle is gone: forget them all. */
  forgetAll(): void {
    for (const r of this.live) r.markLost();
    this.live.clear();
    this.bytes = 0;
  }
}

/**
 * Base of every GPU object. `dispose()` frees it and may be called more than once;
 * after a context loss the handle is dead and owners recreate from their CPU data.
 */
export abstract class GpuResource {
  private state: 'live' | 'disposed' | 'lost' = 'live';
  #byteSize = 0;
  /** The context epoch this object belongs to. */
  readonly epoch: number;

  constructor(
    /** The device (or anything with its context and registry) that owns the resource. */
    protected readonly owner: ResourceOwner,
    /** What kind of GPU object this is. */
    readonly kind: ResourceKind,
    /** Names the object in errors and resource listings. */
    readonly label: string,
  ) {
    this.epoch = owner.epoch;
    owner.resources.register(this);
  }

  /** Bytes of GPU memory this object holds (0 where it holds none of note). */
  get byteSize(): number {
    return this.#byteSize;
  }

  set byteSize(bytes: number) {
    this.owner.resources.resized(this, this.#byteSize, bytes);
    this.#byteSize = bytes;
  }

  /** True while the handle can be used. */
  get alive(): boolean {
    return this.state === 'live' && this.epoch === this.owner.epoch;
  }

  /** Frees the GPU object. Safe to call twice and after context loss. */
  dispose(): void {
    if (this.state === 'live' && this.epoch === this.owner.epoch) this.release(this.owner.gl);
    if (this.state === 'live') this.owner.resources.unregister(this);
    this.state = 'disposed';
  }

  /**
   * For constructors that fail after registering: forgets the resource without
   * releasing a handle it may not have. The constructor frees what it did create.
   */
  protected abandon(): void {
    if (this.state === 'live') this.owner.resources.unregister(this);
    this.state = 'disposed';
  }

  /** @internal */
  markLost(): void {
    if (this.state === 'live') this.state = 'lost';
  }

  /** Throws a clear error when the object is used after dispose or context loss. */
  protected assertAlive(): void {
    if (!this.alive) {
      throw new DisposedResourceError(
        `${this.kind} "${this.label}" was ${this.state === 'disposed' ? 'disposed' : 'lost with its context'} and cannot be used`,
      );
    }
  }

  /** Deletes the GL object; called once by `dispose()` while the context lives. */
  protected abstract release(gl: WebGL2RenderingContext): void;
}
