/**
 * Copies a frame texture into the bound target with a full-screen triangle, applying
 * a colour matrix on the way: presenting the sRGB frame to the canvas, and the
 * grey-scale and sepia filters.
 */
import { fullScreenPassState } from '../../gl/render-state.js';
import type { GpuTexture } from '../../gl/texture.js';
import { composePresentProgram, presentProgramKey, type PresentFeatures } from '../../shaders/present-program.js';
import type { RenderResources } from '../resources/render-resources.js';

/** A column-major 3×3 colour matrix applied to linear RGB. */
export type ColorMatrix = readonly [number, number, number, number, number, number, number, number, number];

/** The identity: a plain copy. */
export const identityColorMatrix: ColorMatrix = [1, 0, 0, 0, 1, 0, 0, 0, 1];

/** Draws the full-screen copy into whatever framebuffer is bound, at the state's viewport. */
export function drawPresentPass(
  resources: RenderResources,
  source: GpuTexture,
  features: PresentFeatures,
  matrix: ColorMatrix = identityColorMatrix,
  amount = 1,
): void {
  const { device } = resources;
  const { gl } = device;
  const program = resources.programs.get(presentProgramKey(features), () => composePresentProgram(features));
  device.state.push(fullScreenPassState([0, 0, source.width, source.height]));
  try {
    program.use();
    program.set({ uColorMatrix: matrix, uAmount: amount });
    program.setTexture('uSource', source.handle);
    gl.bindVertexArray(null);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    resources.countDraw(1);
  } finally {
    device.state.pop();
  }
}
