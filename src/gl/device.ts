import { detectCapabilities, type Capabilities } from './capabilities.js';
import { ContextLostError, WebGL2UnavailableError } from './errors.js';
import { ResourceRegistry, type ResourceOwner } from './resources.js';
import { StateCache } from './state-cache.js';

/** How the platform loses, restores and resizes a context; supplied by the context factories. */
export interface ContextHost {
  /** Current drawing-buffer size. */
  size(): [number, number];
  /** Resizes the drawing buffer. */
  resize(width: number, height: number): void;
  /** Forces a context loss (for tests); the host later calls `device.handleContextLost()`. */
  loseContext(): void;
  /** Asks for the context back; the host later calls `device.handleContextRestored(gl)`. */
  restoreContext(): void;
  /** Frees the context itself. */
  destroy(): void;
}

type Listener = () => void;

/** WebGL's `drawingBufferStorage` (Chromium 122 and later; headless-gl lacks it). */
interface DrawingBufferStorage {
  drawingBufferStorage?(format: number, width: number, height: number): void;
  readonly drawingBufferFormat?: number;
}

/** Throws unless `gl` is a WebGL2 context (headless-gl reports "WebGL 1.0" in VERSION, so test methods). */
export function assertWebGL2(gl: unknown): asserts gl is WebGL2RenderingContext {
  const c = gl as Partial<WebGL2RenderingContext> | null;
  if (
    !c ||
    typeof c.createVertexArray !== 'function' ||
    typeof c.texImage3D !== 'function' ||
    typeof c.drawBuffers !== 'function'
  ) {
    throw new WebGL2UnavailableError(
      'a WebGL2 context is required (this one lacks vertex arrays, 3D textures or drawBuffers)',
    );
  }
}

/**
 * One WebGL2 context with what the library keeps per context: its capabilities, the
 * render-state cache and the live-resource registry. On context loss every resource
 * is forgotten and `epoch` advances on restore, so owners recreate what they need
 * from CPU-side data and rendering resumes.
 */
export class GLDevice implements ResourceOwner {
  private context: WebGL2RenderingContext;
  private lostFlag = false;
  private epochCount = 0;
  private readonly lostListeners = new Set<Listener>();
  private readonly restoredListeners = new Set<Listener>();
  /** Live GPU objects of this context. */
  readonly resources = new ResourceRegistry();
  /** The render-state cache; techniques change GL state only through it. */
  readonly state: StateCache;
  /** @inheritdoc */
  boundProgram: WebGLProgram | null | undefined = undefined;
  private caps: Capabilities;

  constructor(
    gl: WebGL2RenderingContext,
    /** Makes and loses the context: the canvas, or headless-gl. */
    readonly host: ContextHost,
  ) {
    assertWebGL2(gl);
    this.context = gl;
    this.caps = detectCapabilities(gl);
    const [w, h] = host.size();
    this.state = new StateCache(gl, w, h);
  }

  /** The context. Throws {@link ContextLostError} while the context is lost. */
  get gl(): WebGL2RenderingContext {
    if (this.lostFlag) throw new ContextLostError('the WebGL context is lost; rendering resumes when it is restored');
    return this.context;
  }

  /**
   * Whether the context is lost now. Asks the context too: a browser reports the loss
   * by an event that arrives a task later, and frames in that gap must not draw.
   */
  get lost(): boolean {
    return this.lostFlag || this.context.isContextLost();
  }

  /** Advances on every restore; caches compare it to know their GPU objects are dead. */
  get epoch(): number {
    return this.epochCount;
  }

  /** What the context can do. */
  get capabilities(): Capabilities {
    return this.caps;
  }

  /** Drawing-buffer width in pixels. */
  get width(): number {
    return this.host.size()[0];
  }

  /** Drawing-buffer height in pixels. */
  get height(): number {
    return this.host.size()[1];
  }

  /** Whether the canvas's drawing buffer can be made sRGB-encoded (WebGL's `drawingBufferStorage`). */
  get canvasCanStoreSrgb(): boolean {
    return typeof (this.context as DrawingBufferStorage).drawingBufferStorage === 'function';
  }

  /**
   * Makes the canvas's drawing buffer SRGB8_ALPHA8 (`srgb`: the GPU encodes what is
   * written and blends in linear light) or, if it made it so, RGBA8 again.
   * Reallocating loses the buffer's contents, so it happens only when the format
   * changes; a context without `drawingBufferStorage` keeps its own format.
   */
  setCanvasSrgb(srgb: boolean): void {
    const gl = this.gl as WebGL2RenderingContext & DrawingBufferStorage;
    if (typeof gl.drawingBufferStorage !== 'function') return;
    // Only a buffer this method made sRGB is set back: a canvas without alpha stores RGB8,
    // and asking it for RGBA8 would be an INVALID_OPERATION.
    const isSrgb = gl.drawingBufferFormat === gl.SRGB8_ALPHA8;
    if (srgb !== isSrgb)
      gl.drawingBufferStorage(srgb ? gl.SRGB8_ALPHA8 : gl.RGBA8, gl.drawingBufferWidth, gl.drawingBufferHeight);
  }

  /** Resizes the drawing buffer and the base viewport. */
  resize(width: number, height: number): void {
    this.host.resize(width, height);
    if (!this.lostFlag) this.state.resetBase(width, height);
  }

  /** Calls `listener` when the context is lost; returns an unsubscribe function. */
  onLost(listener: Listener): () => void {
    this.lostListeners.add(listener);
    return () => this.lostListeners.delete(listener);
  }

  /** Calls `listener` after the context is restored; returns an unsubscribe function. */
  onRestored(listener: Listener): () => void {
    this.restoredListeners.add(listener);
    return () => this.restoredListeners.delete(listener);
  }

  /** Forces a context loss, as a driver reset would (for tests and demos). */
  simulateContextLoss(): void {
    this.host.loseContext();
  }

  /** Asks for a lost context back. */
  simulateContextRestore(): void {
    this.host.restoreContext();
  }

  /** @internal Called by the host when the platform reports the loss. */
  handleContextLost(): void {
    if (this.lostFlag) return;
    this.lostFlag = true;
    this.resources.forgetAll();
    for (const l of this.lostListeners) l();
  }

  /** @internal Called by the host with the restored (or a new) context. */
  handleContextRestored(gl: WebGL2RenderingContext): void {
    assertWebGL2(gl);
    this.context = gl;
    this.lostFlag = false;
    this.epochCount++;
    this.boundProgram = undefined;
    this.caps = detectCapabilities(gl);
    this.state.rebind(gl);
    const [w, h] = this.host.size();
    this.state.resetBase(w, h);
    for (const l of this.restoredListeners) l();
  }

  /** Reads RGBA8 pixels of the bound framebuffer, rows bottom to top as GL returns them. */
  readPixels(x = 0, y = 0, width = this.width, height = this.height): Uint8Array {
    const { gl } = this;
    const out = new Uint8Array(width * height * 4);
    gl.readPixels(x, y, width, height, gl.RGBA, gl.UNSIGNED_BYTE, out);
    return out;
  }

  /** Frees the context and everything in it. */
  dispose(): void {
    this.resources.forgetAll();
    this.host.destroy();
  }
}
