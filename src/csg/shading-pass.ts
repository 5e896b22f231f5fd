import { resolveContext, type CSGTarget } from './csg-context.js';
import { screenPassVertexArray } from './csg-frame.js';
import { csgPrograms } from './csg-programs.js';
import { captureBindings, restoreBindings } from './gl-state-snapshot.js';
import { primitiveShadingScissors, shadingScissor } from './shading-area.js';
import type { Primitive } from './primitive.js';
import type { RenderStateChange } from '../gl/render-state.js';
import type { ResolvedContext } from './csg-context.js';

/** The scissor box of a shading pass: where renderCSG wrote depth since the last one (see shading-area.ts), if known. */
function scissorState({ owner, state }: ResolvedContext): RenderStateChange {
  const { gl } = owner;
  const box = shadingScissor(owner, gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING), state.current.scissor);
  return box ? { scissor: { enabled: true, box } } : {};
}

/**
 * The shading pass after {@link renderCSG}: runs `shade` with the depth test
 * EQUAL and depth writes off, so the caller's own shaders colour exactly the
 * surfaces renderCSG left in the depth buffer. Draw each primitive with its usual
 * program and the same transform; everything else about the pass (programs,
 * blending, stencil) is the caller's. Face culling is off during the pass: what a
 * subtracted primitive contributes are its back faces (light them two-sided, with
 * the normal flipped). The pass keeps to the pixels renderCSG wrote depth into since the
 * last shading pass (a scissor box within the caller's), where it can tell: no CSG
 * surface lies outside. The depth, cull and scissor state are restored afterwards.
 */
export function shadeCSG(target: CSGTarget, shade: (gl: WebGL2RenderingContext) => void): void {
  const context = resolveContext(target);
  if (!context) return;
  const { owner, state } = context;
  // A caller's back-face culling would drop every surface a subtraction carved (Chromium test: 2.4 % / 6.3 % of the pixels).
  state.push({
    depth: { test: true, func: 'equal', write: false },
    cull: { enabled: false },
    ...scissorState(context),
  });
  try {
    shade(owner.gl);
  } finally {
    state.pop();
  }
}

/**
 * {@link shadeCSG} one primitive at a time: calls `shade(gl, p)` for each of
 * `primitives` (the objects given to renderCSG) under the same state, with a scissor
 * box around the pixels renderCSG's visibility transfers drew `p` into since the last
 * shading pass, and skips a primitive no transfer drew: none of its surfaces is in the
 * depth buffer. Each draw then rasterises the part of its footprint where it can be
 * visible instead of the whole area of the products (OpenCSG's exact scenes: from a
 * quarter to a third of a frame is this pass). Where the boxes are unknown every
 * primitive is drawn as shadeCSG draws it (within the written area where that is
 * known). Where faces of two primitives lie at exactly the same depth, a primitive
 * whose box leaves that pixel out does not shade it; where both boxes hold it, the
 * last drawn wins, as with shadeCSG.
 */
export function shadeCSGPrimitives<P extends Primitive>(
  target: CSGTarget,
  primitives: readonly P[],
  shade: (gl: WebGL2RenderingContext, primitive: P) => void,
): void {
  const context = resolveContext(target);
  if (!context) return;
  const { owner, state } = context;
  const { gl } = owner;
  // Read before shadeCSG narrows the scissor to the written area.
  const boxes = primitiveShadingScissors(owner, gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING), state.current.scissor);
  shadeCSG(target, () => {
    for (const p of primitives) {
      if (!boxes) {
        shade(gl, p);
        continue;
      }
      const box = boxes.get(p);
      if (!box || box[2] === 0 || box[3] === 0) continue;
      state.push({ scissor: { enabled: true, box } });
      try {
        shade(gl, p);
      } finally {
        state.pop();
      }
    }
  });
}

/**
 * Shades the near-plane caps in a flat colour: where renderCSG left depth exactly at
 * the near plane, the solid was cut by it (or surrounds the camera), and no
 * primitive's own triangles reach those pixels in the EQUAL pass, because the
 * rasteriser clips them there. Call after {@link shadeCSG}; restores what it changes.
 */
export function shadeNearCaps(target: CSGTarget, color: readonly [number, number, number, number]): void {
  const context = resolveContext(target);
  if (!context) return;
  const { owner, state, capabilities } = context;
  const { gl } = owner;
  const bindings = captureBindings(gl, capabilities.depthClamp);
  state.push({
    depth: { test: true, func: 'equal', write: false },
    cull: { enabled: false },
    stencil: { test: false },
    ...scissorState(context),
  });
  try {
    const { quad } = csgPrograms(owner, false);
    quad.use();
    quad.set({ uColor: color, uDepth: -1 });
    screenPassVertexArray(owner).bind();
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  } finally {
    state.pop();
    restoreBindings(gl, bindings, capabilities.depthClamp);
  }
}
