/**
 * Draws one full-screen pass of a global effect: binds the target, the program and its
 * textures, and restores every render state it set. `viewport` draws into part of the
 * target (one half of a side-by-side stereo pair).
 */
import { fullScreenPassState } from '../../gl/render-state.js';
import type { RenderTarget } from '../../gl/framebuffer.js';
import type { UniformValue } from '../../gl/program.js';
import type { GpuTexture } from '../../gl/texture.js';
import {
  composeGlobalEffectProgram,
  globalEffectProgramKey,
  type GlobalEffectProgram,
} from '../../shaders/global-effect-programs.js';
import type { RenderResources } from '../resources/render-resources.js';

/** Draws program `name` into `target` (the whole of it unless `viewport` is given). */
export function drawEffectPass(
  resources: RenderResources,
  name: GlobalEffectProgram,
  target: RenderTarget,
  uniforms: Record<string, UniformValue>,
  textures: Record<string, GpuTexture>,
  viewport: readonly [number, number, number, number] = [0, 0, target.width, target.height],
): void {
  const { device } = resources;
  const { gl } = device;
  const program = resources.programs.get(globalEffectProgramKey(name), () => composeGlobalEffectProgram(name));
  gl.bindFramebuffer(gl.FRAMEBUFFER, target.handle);
  device.state.push(fullScreenPassState(viewport));
  try {
    program.use();
    program.set(uniforms);
    for (const [uniform, texture] of Object.entries(textures)) program.setTexture(uniform, texture.handle);
    gl.bindVertexArray(null);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    resources.countDraw(1);
  } finally {
    device.state.pop();
  }
}
