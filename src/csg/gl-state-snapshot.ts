import type { BlendEquation, BlendFactor, CompareFunc, RenderState, StencilOp } from '../gl/render-state.js';

/** `EXT_depth_clamp`'s enable (not in WebGL2's typings). */
export const DEPTH_CLAMP_EXT = 0x864f;

/**
 * The GL bindings outside the render-state model that renderCSG changes: framebuffer,
 * program, vertex array, buffers, texture units 0–1 (and those of the visibility test where
 * a caller shades during the transfer) and the active unit, clear values, pixel store, depth clamp. Captured before and put back after, so the caller's context is unchanged.
 */
export interface GLBindings {
  readonly drawFramebuffer: WebGLFramebuffer | null;
  readonly readFramebuffer: WebGLFramebuffer | null;
  readonly program: WebGLProgram | null;
  readonly vertexArray: WebGLVertexArrayObject | null;
  readonly arrayBuffer: WebGLBuffer | null;
  readonly renderbuffer: WebGLRenderbuffer | null;
  readonly activeTexture: number;
  /** The units whose TEXTURE_2D is kept: 0 and 1, where the library's samplers bind, and any asked for. */
  readonly units: readonly number[];
  /** TEXTURE_2D of {@link units}. */
  readonly unitTextures: readonly (WebGLTexture | null)[];
  /** TEXTURE_2D of the active unit: texture creation binds there. */
  readonly activeUnitTexture: WebGLTexture | null;
  readonly clearColor: Float32Array;
  readonly clearDepth: number;
  readonly clearStencil: number;
  readonly unpackAlignment: number;
  /** PACK_ALIGNMENT, PACK_ROW_LENGTH, PACK_SKIP_ROWS, PACK_SKIP_PIXELS. */
  readonly pack: readonly [number, number, number, number];
  readonly depthClamp: boolean;
}

// The texture units the library's programs sample from (ID texture, layer depth).
const libraryUnits = [0, 1];

/** Reads the bindings {@link restoreBindings} puts back. */
export function captureBindings(
  gl: WebGL2RenderingContext,
  hasDepthClamp: boolean,
  moreUnits: readonly number[] = [],
): GLBindings {
  const activeTexture = Number(gl.getParameter(gl.ACTIVE_TEXTURE));
  const activeUnitTexture = gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
  const units = [...libraryUnits, ...moreUnits];
  const unitTextures = units.map((unit) => {
    gl.activeTexture(gl.TEXTURE0 + unit);
    return gl.getParameter(gl.TEXTURE_BINDING_2D) as WebGLTexture | null;
  });
  gl.activeTexture(activeTexture);
  return {
    drawFramebuffer: gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null,
    readFramebuffer: gl.getParameter(gl.READ_FRAMEBUFFER_BINDING) as WebGLFramebuffer | null,
    program: gl.getParameter(gl.CURRENT_PROGRAM) as WebGLProgram | null,
    vertexArray: currentVertexArray(gl),
    arrayBuffer: gl.getParameter(gl.ARRAY_BUFFER_BINDING) as WebGLBuffer | null,
    renderbuffer: gl.getParameter(gl.RENDERBUFFER_BINDING) as WebGLRenderbuffer | null,
    activeTexture,
    units,
    unitTextures,
    activeUnitTexture,
    clearColor: new Float32Array(gl.getParameter(gl.COLOR_CLEAR_VALUE) as Float32Array),
    clearDepth: Number(gl.getParameter(gl.DEPTH_CLEAR_VALUE)),
    clearStencil: Number(gl.getParameter(gl.STENCIL_CLEAR_VALUE)),
    unpackAlignment: Number(gl.getParameter(gl.UNPACK_ALIGNMENT)),
    pack: packParameters(gl).map((name) => Number(gl.getParameter(name))) as [number, number, number, number],
    depthClamp: hasDepthClamp ? gl.isEnabled(DEPTH_CLAMP_EXT) : false,
  };
}

/** Puts back what {@link captureBindings} read. */
export function restoreBindings(gl: WebGL2RenderingContext, b: GLBindings, hasDepthClamp: boolean): void {
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, b.drawFramebuffer);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, b.readFramebuffer);
  gl.useProgram(b.program);
  gl.bindVertexArray(b.vertexArray);
  gl.bindBuffer(gl.ARRAY_BUFFER, b.arrayBuffer);
  gl.bindRenderbuffer(gl.RENDERBUFFER, b.renderbuffer);
  b.units.forEach((unit, i) => {
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, b.unitTextures[i]!);
  });
  gl.activeTexture(b.activeTexture);
  gl.bindTexture(gl.TEXTURE_2D, b.activeUnitTexture);
  gl.clearColor(b.clearColor[0]!, b.clearColor[1]!, b.clearColor[2]!, b.clearColor[3]!);
  gl.clearDepth(b.clearDepth);
  gl.clearStencil(b.clearStencil);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, b.unpackAlignment);
  packParameters(gl).forEach((name, i) => {
    gl.pixelStorei(name, b.pack[i]!);
  });
  if (hasDepthClamp) {
    if (b.depthClamp) gl.enable(DEPTH_CLAMP_EXT);
    else gl.disable(DEPTH_CLAMP_EXT);
  }
}

function packParameters(gl: WebGL2RenderingContext): [number, number, number, number] {
  return [gl.PACK_ALIGNMENT, gl.PACK_ROW_LENGTH, gl.PACK_SKIP_ROWS, gl.PACK_SKIP_PIXELS];
}

/**
 * Sets the pack state the library's readbacks assume — rows of `width` RGBA texels,
 * 4-byte aligned, nothing skipped — whatever the caller left (restored by
 * {@link restoreBindings}): under PACK_ALIGNMENT 8 an odd-width ID rectangle would not
 * fit its buffer, and under a row length or skips the texels would land elsewhere.
 */
export function packTightly(gl: WebGL2RenderingContext, b: GLBindings): void {
  packParameters(gl).forEach((name, i) => {
    const tight = i === 0 ? 4 : 0;
    if (b.pack[i] !== tight) gl.pixelStorei(name, tight);
  });
}

// headless-gl answers VERTEX_ARRAY_BINDING with the raw id (platform.md) and its
// wrapper hides the id-to-object table, so there the binding cannot be put back and
// is left at null; browsers return the object itself.
function currentVertexArray(gl: WebGL2RenderingContext): WebGLVertexArrayObject | null {
  const bound = gl.getParameter(gl.VERTEX_ARRAY_BINDING) as unknown;
  return typeof bound === 'number' ? null : (bound as WebGLVertexArrayObject | null);
}

/**
 * Reads the render state from GL, for callers that pass a bare context: the library
 * then works on a state cache seeded with what the context holds.
 */
export function readRenderState(gl: WebGL2RenderingContext): RenderState {
  const p = (name: GLenum) => gl.getParameter(name) as unknown;
  const n = (name: GLenum) => Number(p(name));
  const four = (name: GLenum) => Array.from(p(name) as ArrayLike<number>) as [number, number, number, number];
  const cmp = (v: number) => compareName(gl, v);
  const op = (v: number) => stencilOpName(gl, v);
  const cullMode = n(gl.CULL_FACE_MODE);
  const mask = p(gl.COLOR_WRITEMASK) as ArrayLike<boolean>;
  return {
    depth: {
      test: gl.isEnabled(gl.DEPTH_TEST),
      func: cmp(n(gl.DEPTH_FUNC)),
      write: Boolean(p(gl.DEPTH_WRITEMASK)),
      range: Array.from(p(gl.DEPTH_RANGE) as ArrayLike<number>) as [number, number],
    },
    stencil: {
      test: gl.isEnabled(gl.STENCIL_TEST),
      funcFront: [cmp(n(gl.STENCIL_FUNC)), n(gl.STENCIL_REF), n(gl.STENCIL_VALUE_MASK) & 0xff],
      funcBack: [cmp(n(gl.STENCIL_BACK_FUNC)), n(gl.STENCIL_BACK_REF), n(gl.STENCIL_BACK_VALUE_MASK) & 0xff],
      opFront: [op(n(gl.STENCIL_FAIL)), op(n(gl.STENCIL_PASS_DEPTH_FAIL)), op(n(gl.STENCIL_PASS_DEPTH_PASS))],
      opBack: [
        op(n(gl.STENCIL_BACK_FAIL)),
        op(n(gl.STENCIL_BACK_PASS_DEPTH_FAIL)),
        op(n(gl.STENCIL_BACK_PASS_DEPTH_PASS)),
      ],
      writeMaskFront: n(gl.STENCIL_WRITEMASK) & 0xff,
      writeMaskBack: n(gl.STENCIL_BACK_WRITEMASK) & 0xff,
    },
    colorMask: [Boolean(mask[0]), Boolean(mask[1]), Boolean(mask[2]), Boolean(mask[3])],
    blend: {
      enabled: gl.isEnabled(gl.BLEND),
      equation: [equationName(gl, n(gl.BLEND_EQUATION_RGB)), equationName(gl, n(gl.BLEND_EQUATION_ALPHA))],
      func: [
        factorName(gl, n(gl.BLEND_SRC_RGB)),
        factorName(gl, n(gl.BLEND_DST_RGB)),
        factorName(gl, n(gl.BLEND_SRC_ALPHA)),
        factorName(gl, n(gl.BLEND_DST_ALPHA)),
      ],
      color: four(gl.BLEND_COLOR),
    },
    cull: {
      enabled: gl.isEnabled(gl.CULL_FACE),
      face: cullMode === gl.FRONT ? 'front' : cullMode === gl.BACK ? 'back' : 'front-and-back',
      frontFace: n(gl.FRONT_FACE) === gl.CW ? 'cw' : 'ccw',
    },
    polygonOffset: {
      enabled: gl.isEnabled(gl.POLYGON_OFFSET_FILL),
      factor: n(gl.POLYGON_OFFSET_FACTOR),
      units: n(gl.POLYGON_OFFSET_UNITS),
    },
    scissor: { enabled: gl.isEnabled(gl.SCISSOR_TEST), box: four(gl.SCISSOR_BOX) },
    viewport: four(gl.VIEWPORT),
  };
}

function compareName(gl: WebGL2RenderingContext, v: number): CompareFunc {
  const names: [number, CompareFunc][] = [
    [gl.NEVER, 'never'],
    [gl.LESS, 'less'],
    [gl.EQUAL, 'equal'],
    [gl.LEQUAL, 'lequal'],
    [gl.GREATER, 'greater'],
    [gl.NOTEQUAL, 'notequal'],
    [gl.GEQUAL, 'gequal'],
    [gl.ALWAYS, 'always'],
  ];
  return names.find(([e]) => e === v)?.[1] ?? 'always';
}

function stencilOpName(gl: WebGL2RenderingContext, v: number): StencilOp {
  const names: [number, StencilOp][] = [
    [gl.KEEP, 'keep'],
    [gl.ZERO, 'zero'],
    [gl.REPLACE, 'replace'],
    [gl.INCR, 'incr'],
    [gl.INCR_WRAP, 'incr-wrap'],
    [gl.DECR, 'decr'],
    [gl.DECR_WRAP, 'decr-wrap'],
    [gl.INVERT, 'invert'],
  ];
  return names.find(([e]) => e === v)?.[1] ?? 'keep';
}

function equationName(gl: WebGL2RenderingContext, v: number): BlendEquation {
  const names: [number, BlendEquation][] = [
    [gl.FUNC_ADD, 'add'],
    [gl.FUNC_SUBTRACT, 'subtract'],
    [gl.FUNC_REVERSE_SUBTRACT, 'reverse-subtract'],
    [gl.MIN, 'min'],
    [gl.MAX, 'max'],
  ];
  return names.find(([e]) => e === v)?.[1] ?? 'add';
}

function factorName(gl: WebGL2RenderingContext, v: number): BlendFactor {
  const names: [number, BlendFactor][] = [
    [gl.ZERO, 'zero'],
    [gl.ONE, 'one'],
    [gl.SRC_COLOR, 'src-color'],
    [gl.ONE_MINUS_SRC_COLOR, 'one-minus-src-color'],
    [gl.DST_COLOR, 'dst-color'],
    [gl.ONE_MINUS_DST_COLOR, 'one-minus-dst-color'],
    [gl.SRC_ALPHA, 'src-alpha'],
    [gl.ONE_MINUS_SRC_ALPHA, 'one-minus-src-alpha'],
    [gl.DST_ALPHA, 'dst-alpha'],
    [gl.ONE_MINUS_DST_ALPHA, 'one-minus-dst-alpha'],
    [gl.CONSTANT_COLOR, 'constant-color'],
    [gl.ONE_MINUS_CONSTANT_COLOR, 'one-minus-constant-color'],
    [gl.CONSTANT_ALPHA, 'constant-alpha'],
    [gl.ONE_MINUS_CONSTANT_ALPHA, 'one-minus-constant-alpha'],
    [gl.SRC_ALPHA_SATURATE, 'src-alpha-saturate'],
  ];
  return names.find(([e]) => e === v)?.[1] ?? 'one';
}
