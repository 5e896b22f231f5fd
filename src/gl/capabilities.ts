/**
 * What the WebGL2 context can do beyond the core, measured once per context.
 * Techniques choose algorithms from this (e.g. depth clamp or its emulation, same-
 * frame or frame-lagged occlusion queries), and `explain()` reports it.
 */
export interface Capabilities {
  /** `EXT_depth_clamp` (absent in headless-gl: CSG then emulates clamping). */
  readonly depthClamp: boolean;
  /** `EXT_clip_control` (zero-to-one depth, reversed-Z). */
  readonly clipControl: boolean;
  /** Float colour attachments (`EXT_color_buffer_float`). */
  readonly floatRenderTargets: boolean;
  /** Blending into float attachments (`EXT_float_blend`). */
  readonly floatBlend: boolean;
  /** Linear filtering of float textures (`OES_texture_float_linear`). */
  readonly floatLinearFiltering: boolean;
  /** Anisotropic filtering; 1 when absent. */
  readonly maxAnisotropy: number;
  /**
   * Whether an occlusion query result is available right after `gl.finish()`.
   * True on headless-gl; false in browsers, where results arrive 1–2 frames later.
   */
  readonly synchronousOcclusionQueries: boolean;
  /** `MAX_TEXTURE_SIZE`: the largest texture or target side. */
  readonly maxTextureSize: number;
  /** `MAX_DRAW_BUFFERS`: colour attachments one pass can write. */
  readonly maxDrawBuffers: number;
  /** `MAX_FRAGMENT_UNIFORM_VECTORS`: vec4 uniform slots of one fragment shader (WebGL2 guarantees 224). */
  readonly maxFragmentUniformVectors: number;
  /** `MAX_SAMPLES` of multisampled renderbuffers. */
  readonly maxSamples: number;
  /** Stencil bits of the default framebuffer (the canvas). */
  readonly stencilBits: number;
  /** Depth bits of the default framebuffer (the canvas). */
  readonly depthBits: number;
  /** The unmasked renderer string where the browser exposes it, else `RENDERER`. */
  readonly renderer: string;
}

/** Measures the capabilities of `gl`. Leaves no GL state or objects behind. */
export function detectCapabilities(gl: WebGL2RenderingContext): Capabilities {
  const has = (name: string) => gl.getExtension(name) !== null;
  const anisotropic = gl.getExtension('EXT_texture_filter_anisotropic');
  const debugInfo = gl.getExtension('WEBGL_debug_renderer_info');
  const renderer = debugInfo
    ? String(gl.getParameter(debugInfo.UNMASKED_RENDERER_WEBGL))
    : String(gl.getParameter(gl.RENDERER));
  return {
    depthClamp: has('EXT_depth_clamp'),
    clipControl: has('EXT_clip_control'),
    floatRenderTargets: has('EXT_color_buffer_float'),
    floatBlend: has('EXT_float_blend'),
    floatLinearFiltering: has('OES_texture_float_linear'),
    maxAnisotropy: anisotropic ? Number(gl.getParameter(anisotropic.MAX_TEXTURE_MAX_ANISOTROPY_EXT)) : 1,
    synchronousOcclusionQueries: probeSynchronousQueries(gl),
    maxTextureSize: Number(gl.getParameter(gl.MAX_TEXTURE_SIZE)),
    maxDrawBuffers: Number(gl.getParameter(gl.MAX_DRAW_BUFFERS)),
    maxFragmentUniformVectors: Number(gl.getParameter(gl.MAX_FRAGMENT_UNIFORM_VECTORS)),
    maxSamples: Number(gl.getParameter(gl.MAX_SAMPLES)),
    stencilBits: Number(gl.getParameter(gl.STENCIL_BITS)),
    depthBits: Number(gl.getParameter(gl.DEPTH_BITS)),
    renderer,
  };
}

// An empty query is enough: what matters is whether the result is ready in the same
// task, which a browser never allows (its results arrive with a later frame).
function probeSynchronousQueries(gl: WebGL2RenderingContext): boolean {
  const query = gl.createQuery();
  if (!query) return false;
  gl.beginQuery(gl.ANY_SAMPLES_PASSED, query);
  gl.endQuery(gl.ANY_SAMPLES_PASSED);
  gl.finish();
  const available = Boolean(gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE));
  gl.deleteQuery(query);
  return available;
}
