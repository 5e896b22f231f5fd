/** Errors raised by the WebGL2 layer. */

/** Base class of every error the GL layer raises. */
export class GLError extends Error {
  constructor(message: string) {
    super(message);
    this.name = new.target.name;
  }
}

/** The context is not WebGL2 (or could not be created). */
export class WebGL2UnavailableError extends GLError {}

/** A GL call was attempted while the context is lost; it resumes after restore. */
export class ContextLostError extends GLError {}

/** A resource was used after `dispose()` or after its context was lost. */
export class DisposedResourceError extends GLError {}

/**
 * A shader failed to compile or a program failed to link. The message quotes the
 * offending source lines with line numbers, so the fault can be read without the
 * full source.
 */
export class ShaderCompileError extends GLError {
  constructor(
    message: string,
    /** The driver's info log, unchanged. */
    readonly infoLog: string,
    /** The full source of the failing stage (empty for link errors). */
    readonly source: string,
  ) {
    super(message);
  }
}

/** A framebuffer is incomplete; the message names the target and the status. */
export class FramebufferIncompleteError extends GLError {}

/**
 * The scene asks for more than this GPU can do: a texture wider than
 * `MAX_TEXTURE_SIZE`, more lights on one shape than its shader's uniforms hold. The
 * message names the node, the GL limit and both numbers; nothing was allocated for it.
 */
export class DeviceLimitError extends GLError {
  constructor(
    /** The node at fault, as its label (`Texture "sky"`, `Shape "floor"`). */
    readonly subject: string,
    /** The GL limit, e.g. `MAX_TEXTURE_SIZE`. */
    readonly limit: string,
    /** What the scene asks for and what the limit allows, in words. */
    detail: string,
  ) {
    super(`${subject}: ${detail} (${limit})`);
  }
}
