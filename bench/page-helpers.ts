/**
 * What every benchmark page needs in the browser: canvases, pixels as base64 for the
 * trip back to Node, and the name of the GPU behind WebGL2.
 */

/** A detached canvas of `width` × `height`. */
export function canvas(width: number, height: number): HTMLCanvasElement {
  const c = document.createElement('canvas');
  c.width = width;
  c.height = height;
  return c;
}

/** `bytes` as base64 (page.evaluate returns JSON: typed arrays do not survive it). */
export function toBase64(bytes: Uint8Array): string {
  let binary = '';
  // Chunks keep String.fromCharCode's argument list below engine limits.
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary);
}

/** The unmasked WebGL2 renderer string (SwiftShader's, in these runs). */
export function webglRenderer(): string {
  const gl = canvas(1, 1).getContext('webgl2');
  if (!gl) throw new Error('this Chromium offers no WebGL2 context');
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  const renderer = String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return renderer;
}
