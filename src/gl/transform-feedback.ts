/**
 * Transform feedback: a vertex stage's outputs written into a vertex buffer, with the
 * rasterizer off. Works in browsers and in headless-gl, whose wrapper passes the
 * program of `transformFeedbackVaryings` and the buffer of `bindBufferBase` to GL
 * as they come, so it must be given the GL object's id there. headless-gl also keeps
 * only the last of several varyings' names (each name's string is freed before the
 * call), and ANGLE captures no arrays: a program captures one varying, a matrix
 * whose columns are the outputs.
 */
import type { GpuBuffer } from './buffer.js';
import type { GpuVertexArray } from './vertex-array.js';

/**
 * `object` as the context's native call takes it: headless-gl's wrapper objects hold
 * their GL id in `_`, which its unwrapped calls expect; a browser's objects pass as they are.
 */
export function nativeObject<T>(object: T): T {
  const id = (object as { _?: unknown } | null)?._;
  return typeof id === 'number' ? (id as T) : object;
}

/**
 * Draws `count` vertices of `vertices` as points with the bound program and writes
 * its feedback varyings into `output`, rasterizing nothing. Leaves no buffer bound
 * for feedback, since a buffer bound there cannot be read as a vertex stream, no
 * ARRAY_BUFFER, and leaves `vertices` bound.
 */
export function captureVertices(
  gl: WebGL2RenderingContext,
  vertices: GpuVertexArray,
  count: number,
  output: GpuBuffer,
): void {
  vertices.bind();
  // A buffer bound for feedback and to any other target (making it binds it to ARRAY_BUFFER) fails the draw.
  gl.bindBuffer(gl.ARRAY_BUFFER, null);
  gl.enable(gl.RASTERIZER_DISCARD);
  gl.bindBufferBase(gl.TRANSFORM_FEEDBACK_BUFFER, 0, nativeObject(output.handle));
  gl.beginTransformFeedback(gl.POINTS);
  gl.drawArrays(gl.POINTS, 0, count);
  gl.endTransformFeedback();
  gl.bindBufferBase(gl.TRANSFORM_FEEDBACK_BUFFER, 0, null);
  gl.disable(gl.RASTERIZER_DISCARD);
}
