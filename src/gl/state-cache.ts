import { GLError } from './errors.js';
import {
  defaultRenderState,
  mergeRenderState,
  RenderStateStackError,
  type BlendEquation,
  type BlendFactor,
  type ClipDepth,
  type CompareFunc,
  type RenderState,
  type RenderStateChange,
  type RenderStateStack,
  type StencilOp,
} from './render-state.js';

/**
 * Keeps the GL state that the render-state fields describe in step with a stack of
 * declarative states. Only fields that differ from what GL holds are sent, so a
 * push/pop pair around a draw costs a handful of calls at most.
 */
export class StateCache implements RenderStateStack {
  private readonly stack: RenderState[] = [];
  private applied: RenderState;
  /** The face culling GL holds, which may lag behind `applied` after {@link popKeepingCull}. */
  private sentCull: RenderState['cull'];
  private top: RenderState;
  private clipControl: ClipControlExtension | null | undefined;
  /** The last merge of each frozen change pushed, with the state it was pushed onto. */
  private readonly mergedFrozen = new WeakMap<RenderStateChange, { base: RenderState; state: RenderState }>();
  /** GL state calls sent since the counter was last reset (frame statistics). */
  changes = 0;

  constructor(
    private gl: WebGL2RenderingContext,
    width: number,
    height: number,
  ) {
    this.top = defaultRenderState(width, height);
    this.applied = this.top;
    this.sentCull = this.top.cull;
    this.sendAll(this.top);
  }

  /** The state now in effect. */
  get current(): RenderState {
    return this.top;
  }

  /** Number of states pushed and not yet popped. */
  get depth(): number {
    return this.stack.length;
  }

  /** Applies `change` on top of the current state; undo with {@link pop}. */
  push(change: RenderStateChange): void {
    this.stack.push(this.top);
    this.top = this.merged(this.top, change);
    this.send(this.top);
  }

  /**
   * `change` applied to `base`. A frozen change (frozen to its leaves: it is not
   * checked deeper) is merged once per base state, so a draw that pushes the same
   * constant change onto the same state each time allocates nothing.
   */
  private merged(base: RenderState, change: RenderStateChange): RenderState {
    if (!Object.isFrozen(change)) return mergeRenderState(base, change);
    const known = this.mergedFrozen.get(change);
    if (known?.base === base) return known.state;
    const state = mergeRenderState(base, change);
    this.mergedFrozen.set(change, { base, state });
    return state;
  }

  /** Restores the state that was current before the matching push. */
  pop(): void {
    const previous = this.stack.pop();
    if (!previous) throw new RenderStateStackError('popState without a matching pushState');
    this.top = previous;
    this.send(this.top);
  }

  /**
   * Restores the state before the matching push, as {@link pop} does, but leaves face
   * culling as GL has it until the next push, pop or {@link flush}: a run of draws
   * that each push the same culling sends it once instead of switching it on and off
   * around every draw. Culling affects draw calls only, so callers that draw without
   * pushing a state first call `flush` (mesh draws do).
   */
  popKeepingCull(): void {
    const previous = this.stack.pop();
    if (!previous) throw new RenderStateStackError('popState without a matching pushState');
    this.top = previous;
    this.send(this.top, true);
  }

  /** Sends the face culling a {@link popKeepingCull} left behind, if any. */
  flush(): void {
    if (this.sentCull !== this.top.cull) this.send(this.top);
  }

  /**
   * Replaces the base state (e.g. the viewport of a new drawing-buffer size). Only
   * allowed with an empty stack, between frames.
   */
  resetBase(width: number, height: number): void {
    if (this.stack.length > 0) {
      throw new RenderStateStackError(`resetBase with ${this.stack.length} state(s) still pushed`);
    }
    this.top = mergeRenderState(this.top, { viewport: [0, 0, width, height], scissor: { box: [0, 0, width, height] } });
    this.send(this.top);
  }

  /**
   * Forgets the states still pushed by a frame that a context loss ended: the base
   * state is current again. Nothing is sent; `rebind` sends it all to the restored context.
   */
  abandonPushed(): void {
    if (this.stack.length === 0) return;
    this.top = this.stack[0]!;
    this.stack.length = 0;
  }

  /** After context restore: a new GL context has WebGL defaults, send everything again. */
  rebind(gl: WebGL2RenderingContext): void {
    this.gl = gl;
    this.clipControl = undefined;
    this.sendAll(this.top);
  }

  private sendAll(state: RenderState): void {
    const { gl } = this;
    setCap(gl, gl.DEPTH_TEST, state.depth.test);
    gl.depthFunc(compare(gl, state.depth.func));
    gl.depthMask(state.depth.write);
    gl.depthRange(state.depth.range[0], state.depth.range[1]);
    const clip = state.depth.clip ?? 'negative-one-to-one';
    if (clip !== 'negative-one-to-one' || this.clipExtension()) this.sendClip(clip);
    setCap(gl, gl.STENCIL_TEST, state.stencil.test);
    this.sendStencil(state);
    gl.colorMask(...state.colorMask);
    this.sendBlend(state);
    setCap(gl, gl.CULL_FACE, state.cull.enabled);
    gl.cullFace(cullFace(gl, state.cull.face));
    gl.frontFace(state.cull.frontFace === 'ccw' ? gl.CCW : gl.CW);
    this.sentCull = state.cull;
    setCap(gl, gl.POLYGON_OFFSET_FILL, state.polygonOffset.enabled);
    gl.polygonOffset(state.polygonOffset.factor, state.polygonOffset.units);
    setCap(gl, gl.SCISSOR_TEST, state.scissor.enabled);
    gl.scissor(...state.scissor.box);
    gl.viewport(...state.viewport);
    this.applied = state;
  }

  private send(next: RenderState, keepCull = false): void {
    const { gl } = this;
    const prev = this.applied;
    if (next.depth !== prev.depth) {
      if (next.depth.test !== prev.depth.test) this.cap(gl.DEPTH_TEST, next.depth.test);
      if (next.depth.func !== prev.depth.func) {
        gl.depthFunc(compare(gl, next.depth.func));
        this.changes++;
      }
      if (next.depth.write !== prev.depth.write) {
        gl.depthMask(next.depth.write);
        this.changes++;
      }
      if (!same(next.depth.range, prev.depth.range)) {
        gl.depthRange(next.depth.range[0], next.depth.range[1]);
        this.changes++;
      }
      const clip = next.depth.clip ?? 'negative-one-to-one';
      if (clip !== (prev.depth.clip ?? 'negative-one-to-one')) {
        this.sendClip(clip);
        this.changes++;
      }
    }
    if (next.stencil !== prev.stencil) {
      if (next.stencil.test !== prev.stencil.test) this.cap(gl.STENCIL_TEST, next.stencil.test);
      this.sendStencil(next, prev);
    }
    if (!same(next.colorMask, prev.colorMask)) {
      gl.colorMask(...next.colorMask);
      this.changes++;
    }
    if (next.blend !== prev.blend) this.sendBlend(next, prev);
    const sent = this.sentCull;
    if (!keepCull && next.cull !== sent) {
      if (next.cull.enabled !== sent.enabled) this.cap(gl.CULL_FACE, next.cull.enabled);
      if (next.cull.face !== sent.face) {
        gl.cullFace(cullFace(gl, next.cull.face));
        this.changes++;
      }
      if (next.cull.frontFace !== sent.frontFace) {
        gl.frontFace(next.cull.frontFace === 'ccw' ? gl.CCW : gl.CW);
        this.changes++;
      }
      this.sentCull = next.cull;
    }
    if (next.polygonOffset !== prev.polygonOffset) {
      const p = next.polygonOffset;
      if (p.enabled !== prev.polygonOffset.enabled) this.cap(gl.POLYGON_OFFSET_FILL, p.enabled);
      if (p.factor !== prev.polygonOffset.factor || p.units !== prev.polygonOffset.units) {
        gl.polygonOffset(p.factor, p.units);
        this.changes++;
      }
    }
    if (next.scissor !== prev.scissor) {
      if (next.scissor.enabled !== prev.scissor.enabled) this.cap(gl.SCISSOR_TEST, next.scissor.enabled);
      if (!same(next.scissor.box, prev.scissor.box)) {
        gl.scissor(...next.scissor.box);
        this.changes++;
      }
    }
    if (!same(next.viewport, prev.viewport)) {
      gl.viewport(...next.viewport);
      this.changes++;
    }
    this.applied = next;
  }

  private cap(cap: GLenum, on: boolean): void {
    setCap(this.gl, cap, on);
    this.changes++;
  }

  private clipExtension(): ClipControlExtension | null {
    if (this.clipControl === undefined)
      this.clipControl = this.gl.getExtension('EXT_clip_control') as ClipControlExtension | null;
    return this.clipControl;
  }

  private sendClip(clip: ClipDepth): void {
    const ext = this.clipExtension();
    if (!ext) {
      throw new GLError(
        `depth.clip "${clip}" needs EXT_clip_control, which this context lacks; choose the depth convention from device.capabilities`,
      );
    }
    ext.clipControlEXT(ext.LOWER_LEFT_EXT, clip === 'zero-to-one' ? ext.ZERO_TO_ONE_EXT : ext.NEGATIVE_ONE_TO_ONE_EXT);
  }

  private sendStencil(next: RenderState, prev?: RenderState): void {
    const { gl } = this;
    const s = next.stencil;
    const p = prev?.stencil;
    if (!p || !same(s.funcFront, p.funcFront)) {
      gl.stencilFuncSeparate(gl.FRONT, compare(gl, s.funcFront[0]), s.funcFront[1], s.funcFront[2]);
      this.changes++;
    }
    if (!p || !same(s.funcBack, p.funcBack)) {
      gl.stencilFuncSeparate(gl.BACK, compare(gl, s.funcBack[0]), s.funcBack[1], s.funcBack[2]);
      this.changes++;
    }
    if (!p || !same(s.opFront, p.opFront)) {
      gl.stencilOpSeparate(gl.FRONT, ...stencilOps(gl, s.opFront));
      this.changes++;
    }
    if (!p || !same(s.opBack, p.opBack)) {
      gl.stencilOpSeparate(gl.BACK, ...stencilOps(gl, s.opBack));
      this.changes++;
    }
    if (!p || s.writeMaskFront !== p.writeMaskFront) {
      gl.stencilMaskSeparate(gl.FRONT, s.writeMaskFront);
      this.changes++;
    }
    if (!p || s.writeMaskBack !== p.writeMaskBack) {
      gl.stencilMaskSeparate(gl.BACK, s.writeMaskBack);
      this.changes++;
    }
  }

  private sendBlend(next: RenderState, prev?: RenderState): void {
    const { gl } = this;
    const b = next.blend;
    const p = prev?.blend;
    if (!p || b.enabled !== p.enabled) this.cap(gl.BLEND, b.enabled);
    if (!p || !same(b.equation, p.equation)) {
      gl.blendEquationSeparate(equation(gl, b.equation[0]), equation(gl, b.equation[1]));
      this.changes++;
    }
    if (!p || !same(b.func, p.func)) {
      gl.blendFuncSeparate(factor(gl, b.func[0]), factor(gl, b.func[1]), factor(gl, b.func[2]), factor(gl, b.func[3]));
      this.changes++;
    }
    if (!p || !same(b.color, p.color)) {
      gl.blendColor(...b.color);
      this.changes++;
    }
  }
}

/** The part of `EXT_clip_control` the cache uses (not in TypeScript's DOM library yet). */
interface ClipControlExtension {
  readonly LOWER_LEFT_EXT: GLenum;
  readonly NEGATIVE_ONE_TO_ONE_EXT: GLenum;
  readonly ZERO_TO_ONE_EXT: GLenum;
  clipControlEXT(origin: GLenum, depth: GLenum): void;
}

function same(a: readonly unknown[], b: readonly unknown[]): boolean {
  if (a === b) return true;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

function setCap(gl: WebGL2RenderingContext, cap: GLenum, on: boolean): void {
  if (on) gl.enable(cap);
  else gl.disable(cap);
}

function compare(gl: WebGL2RenderingContext, f: CompareFunc): GLenum {
  switch (f) {
    case 'never':
      return gl.NEVER;
    case 'less':
      return gl.LESS;
    case 'equal':
      return gl.EQUAL;
    case 'lequal':
      return gl.LEQUAL;
    case 'greater':
      return gl.GREATER;
    case 'notequal':
      return gl.NOTEQUAL;
    case 'gequal':
      return gl.GEQUAL;
    case 'always':
      return gl.ALWAYS;
  }
}

function stencilOp(gl: WebGL2RenderingContext, op: StencilOp): GLenum {
  switch (op) {
    case 'keep':
      return gl.KEEP;
    case 'zero':
      return gl.ZERO;
    case 'replace':
      return gl.REPLACE;
    case 'incr':
      return gl.INCR;
    case 'incr-wrap':
      return gl.INCR_WRAP;
    case 'decr':
      return gl.DECR;
    case 'decr-wrap':
      return gl.DECR_WRAP;
    case 'invert':
      return gl.INVERT;
  }
}

function stencilOps(
  gl: WebGL2RenderingContext,
  ops: readonly [StencilOp, StencilOp, StencilOp],
): [GLenum, GLenum, GLenum] {
  return [stencilOp(gl, ops[0]), stencilOp(gl, ops[1]), stencilOp(gl, ops[2])];
}

function cullFace(gl: WebGL2RenderingContext, face: RenderState['cull']['face']): GLenum {
  return face === 'back' ? gl.BACK : face === 'front' ? gl.FRONT : gl.FRONT_AND_BACK;
}

function equation(gl: WebGL2RenderingContext, e: BlendEquation): GLenum {
  switch (e) {
    case 'add':
      return gl.FUNC_ADD;
    case 'subtract':
      return gl.FUNC_SUBTRACT;
    case 'reverse-subtract':
      return gl.FUNC_REVERSE_SUBTRACT;
    case 'min':
      return gl.MIN;
    case 'max':
      return gl.MAX;
  }
}

function factor(gl: WebGL2RenderingContext, f: BlendFactor): GLenum {
  switch (f) {
    case 'zero':
      return gl.ZERO;
    case 'one':
      return gl.ONE;
    case 'src-color':
      return gl.SRC_COLOR;
    case 'one-minus-src-color':
      return gl.ONE_MINUS_SRC_COLOR;
    case 'dst-color':
      return gl.DST_COLOR;
    case 'one-minus-dst-color':
      return gl.ONE_MINUS_DST_COLOR;
    case 'src-alpha':
      return gl.SRC_ALPHA;
    case 'one-minus-src-alpha':
      return gl.ONE_MINUS_SRC_ALPHA;
    case 'dst-alpha':
      return gl.DST_ALPHA;
    case 'one-minus-dst-alpha':
      return gl.ONE_MINUS_DST_ALPHA;
    case 'constant-color':
      return gl.CONSTANT_COLOR;
    case 'one-minus-constant-color':
      return gl.ONE_MINUS_CONSTANT_COLOR;
    case 'constant-alpha':
      return gl.CONSTANT_ALPHA;
    case 'one-minus-constant-alpha':
      return gl.ONE_MINUS_CONSTANT_ALPHA;
    case 'src-alpha-saturate':
      return gl.SRC_ALPHA_SATURATE;
  }
}
