import type { CSGFrame } from './csg-frame.js';
import { reductionBlock } from './csg-programs.js';
import type { Primitive } from './primitive.js';

/**
 * Depth complexity by stencil counting (after Stewart et al.): the faces are
 * drawn without depth test, each fragment incrementing the stencil; the maximum over
 * `rect` is the number of layers. Instead of copying the stencil buffer to the CPU,
 * eight bit-tested screen passes turn the count into the ID texture's red channel,
 * a screen pass takes the maximum of each 16×16 block, a point per block lands on one pixel with depth 1 − count, so the depth test keeps
 * the maximum (MAX blending would need EXT_blend_minmax, which headless-gl lacks
 * in WebGL2 mode), and only that pixel is read back —
 * one small synchronous readback, also in browsers, where occlusion queries answer
 * frames late. Counts saturate at 255. Leaves the offscreen target bound and its
 * ID texture and stencil cleared-dirty (callers clear what they use).
 */
export function measureDepthComplexity(
  frame: CSGFrame,
  faces: readonly { primitive: Primitive; cull: 'back' | 'front' }[],
  rect: readonly [number, number, number, number],
): number {
  if (faces.length === 0 || rect[2] === 0 || rect[3] === 0) return 0;
  frame.bindOffscreen();
  frame.state.push(frame.offscreenState(rect));
  frame.clearIds();
  frame.clearStencil();
  for (const { primitive, cull } of faces) {
    frame.state.push({
      depth: { test: false },
      colorMask: [false, false, false, false],
      cull: { enabled: true, face: cull },
      stencil: { test: true, func: ['always', 0, 0xff], op: ['incr', 'incr', 'incr'], writeMask: 0xff },
    });
    frame.drawSurface(primitive, [0, 0, 0, 0]);
    frame.state.pop();
  }
  // Stencil → red: bit b adds 2^b / 255 where it is set.
  frame.state.push({
    blend: { enabled: true, equation: ['add', 'add'], func: ['one', 'one', 'one', 'one'] },
    colorMask: [true, false, false, false],
    depth: { test: false },
    cull: { enabled: false },
  });
  for (let bit = 0; bit < 8; bit++) {
    frame.state.push({ stencil: { test: true, func: ['equal', 1 << bit, 1 << bit], op: ['keep', 'keep', 'keep'] } });
    frame.drawQuad([(1 << bit) / 255, 0, 0, 0]);
    frame.state.pop();
  }
  frame.state.pop();
  frame.state.pop();

  return maxOverRect(frame, rect, 'red');
}

/**
 * The largest byte of one channel of the ID texture over `rect` (0–255): a 16×16
 * block-max pass, then one point per block onto a 1×1 target whose depth test keeps
 * the maximum, and a 1-pixel readback — synchronous, but one pixel in browsers too.
 * Leaves the 1×1 target bound.
 */
export function maxOverRect(
  frame: CSGFrame,
  rect: readonly [number, number, number, number],
  channel: 'red' | 'alpha',
): number {
  const { gl } = frame;
  // Max over 16×16 blocks first: one point per texel costs ~1 µs each on llvmpipe.
  const bw = Math.ceil(rect[2] / reductionBlock),
    bh = Math.ceil(rect[3] / reductionBlock);
  const blocks = frame.blockTarget(bw, bh);
  gl.bindFramebuffer(gl.FRAMEBUFFER, blocks.handle);
  frame.state.push({
    viewport: [0, 0, bw, bh],
    scissor: { enabled: false },
    depth: { test: false },
    stencil: { test: false },
    cull: { enabled: false },
    colorMask: [true, true, true, true],
    blend: { enabled: false },
  });
  const { blockMax, reduce } = frame.programs;
  blockMax.use();
  blockMax.setTexture('uCounts', frame.target.colorTextures[0]!.handle);
  blockMax.set({ uRect: rect, uChannel: channel === 'red' ? [1, 0, 0, 0] : [0, 0, 0, 1] });
  frame.drawQuadWithBoundProgram();
  frame.state.pop();

  const max = frame.maxTarget;
  gl.bindFramebuffer(gl.FRAMEBUFFER, max.handle);
  frame.state.push({
    viewport: [0, 0, 1, 1],
    scissor: { enabled: false },
    depth: { test: true, func: 'less', write: true, range: [0, 1] },
    stencil: { test: false },
    cull: { enabled: false },
    colorMask: [true, true, true, true],
    blend: { enabled: false },
  });
  frame.clearIds();
  frame.clearDepthStencil(1, 0);
  reduce.use();
  reduce.setTexture('uCounts', blocks.colorTextures[0]!.handle);
  reduce.set({ uRect: [0, 0, bw, bh] });
  frame.drawPoints(bw * bh);
  const pixel = new Uint8Array(4);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
  frame.state.pop();
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D, null);
  return pixel[0]!;
}
