/**
 * Declarative render state (regl's idea): a technique pushes a small change object,
 * the cache applies only what differs from the GL state and restores it on pop, so
 * nothing leaks between passes (DESIGN §2, the engine's render-state stack).
 */

/** Depth and stencil comparison functions. */
export type CompareFunc = 'never' | 'less' | 'equal' | 'lequal' | 'greater' | 'notequal' | 'gequal' | 'always';

/** Clip-space depth range: OpenGL's default −1…1 or Direct3D's 0…1 (`EXT_clip_control`). */
export type ClipDepth = 'negative-one-to-one' | 'zero-to-one';

/** Stencil operations. */
export type StencilOp = 'keep' | 'zero' | 'replace' | 'incr' | 'incr-wrap' | 'decr' | 'decr-wrap' | 'invert';

/** Blend factors. */
export type BlendFactor =
  | 'zero' | 'one'
  | 'src-color' | 'one-minus-src-color' | 'dst-color' | 'one-minus-dst-color'
  | 'src-alpha' | 'one-minus-src-alpha' | 'dst-alpha' | 'one-minus-dst-alpha'
  | 'constant-color' | 'one-minus-constant-color' | 'constant-alpha' | 'one-minus-constant-alpha'
  | 'src-alpha-saturate';

/** Blend equations. */
export type BlendEquation = 'add' | 'subtract' | 'reverse-subtract' | 'min' | 'max';

/** Stencil function as `[func, ref, mask]`. */
export type StencilFunc = readonly [CompareFunc, number, number];

/** Stencil operations as `[stencil fail, depth fail, depth pass]`. */
export type StencilOps = readonly [StencilOp, StencilOp, StencilOp];

/** The complete state the cache tracks. Every field has a defined value. */
export interface RenderState {
  readonly depth: {
    readonly test: boolean;
    readonly func: CompareFunc;
    readonly write: boolean;
    readonly range: readonly [number, number];
    /**
     * Clip-space depth range (`EXT_clip_control`): `zero-to-one` is what reversed-Z
     * needs for full float precision; only contexts with the extension accept it.
     * Absent means `negative-one-to-one`, the WebGL default.
     */
    readonly clip?: ClipDepth;
  };
  readonly stencil: {
    readonly test: boolean;
    readonly funcFront: StencilFunc;
    readonly funcBack: StencilFunc;
    readonly opFront: StencilOps;
    readonly opBack: StencilOps;
    readonly writeMaskFront: number;
    readonly writeMaskBack: number;
  };
  readonly colorMask: readonly [boolean, boolean, boolean, boolean];
  readonly blend: {
    readonly enabled: boolean;
    readonly equation: readonly [BlendEquation, BlendEquation];
    /** `[srcRGB, dstRGB, srcAlpha, dstAlpha]`. */
    readonly func: readonly [BlendFactor, BlendFactor, BlendFactor, BlendFactor];
    readonly color: readonly [number, number, number, number];
  };
  readonly cull: {
    readonly enabled: boolean;
    readonly face: 'back' | 'front' | 'front-and-back';
    readonly frontFace: 'ccw' | 'cw';
  };
  readonly polygonOffset: { readonly enabled: boolean; readonly factor: number; readonly units: number };
  readonly scissor: { readonly enabled: boolean; readonly box: readonly [number, number, number, number] };
  readonly viewport: readonly [number, number, number, number];
}

/**
 * A change to the render state. Fields left out keep their current value. The
 * stencil shorthands `func`, `op` and `writeMask` set both faces.
 */
export interface RenderStateChange {
  depth?: Partial<RenderState['depth']>;
  stencil?: Partial<RenderState['stencil']> & {
    func?: StencilFunc;
    op?: StencilOps;
    writeMask?: number;
  };
  colorMask?: RenderState['colorMask'];
  blend?: Partial<RenderState['blend']>;
  cull?: Partial<RenderState['cull']>;
  polygonOffset?: Partial<RenderState['polygonOffset']>;
  scissor?: Partial<RenderState['scissor']>;
  viewport?: RenderState['viewport'];
}

/** The WebGL defaults; the viewport is the drawing buffer's size. */
export function defaultRenderState(width: number, height: number): RenderState {
  return {
    depth: { test: false, func: 'less', write: true, range: [0, 1], clip: 'negative-one-to-one' },
    stencil: {
      test: false,
      funcFront: ['always', 0, 0xff], funcBack: ['always', 0, 0xff],
      opFront: ['keep', 'keep', 'keep'], opBack: ['keep', 'keep', 'keep'],
      writeMaskFront: 0xff, writeMaskBack: 0xff,
    },
    colorMask: [true, true, true, true],
    blend: { enabled: false, equation: ['add', 'add'], func: ['one', 'zero', 'one', 'zero'], color: [0, 0, 0, 0] },
    cull: { enabled: false, face: 'back', frontFace: 'ccw' },
    polygonOffset: { enabled: false, factor: 0, units: 0 },
    scissor: { enabled: false, box: [0, 0, width, height] },
    viewport: [0, 0, width, height],
  };
}

/** Applies a change on top of a state, giving a new complete state. */
export function mergeRenderState(base: RenderState, change: RenderStateChange): RenderState {
  const s = change.stencil;
  return {
    depth: change.depth ? { ...base.depth, ...change.depth } : base.depth,
    stencil: s
      ? {
          test: s.test ?? base.stencil.test,
          funcFront: s.funcFront ?? s.func ?? base.stencil.funcFront,
          funcBack: s.funcBack ?? s.func ?? base.stencil.funcBack,
          opFront: s.opFront ?? s.op ?? base.stencil.opFront,
          opBack: s.opBack ?? s.op ?? base.stencil.opBack,
          writeMaskFront: s.writeMaskFront ?? s.writeMask ?? base.stencil.writeMaskFront,
          writeMaskBack: s.writeMaskBack ?? s.writeMask ?? base.stencil.writeMaskBack,
        }
      : base.stencil,
    colorMask: change.colorMask ?? base.colorMask,
    blend: change.blend ? { ...base.blend, ...change.blend } : base.blend,
    cull: change.cull ? { ...base.cull, ...change.cull } : base.cull,
    polygonOffset: change.polygonOffset ? { ...base.polygonOffset, ...change.polygonOffset } : base.polygonOffset,
    scissor: change.scissor ? { ...base.scissor, ...change.scissor } : base.scissor,
    viewport: change.viewport ?? base.viewport,
  };
}

/** Anything that keeps a stack of render states; the engine's view of the cache. */
export interface RenderStateStack {
  /** Applies `change` on top of the current state and remembers the previous one. */
  push(change: RenderStateChange): void;
  /** Restores the state before the matching `push`. */
  pop(): void;
  /** The state now in effect. */
  readonly current: RenderState;
}

/** Raised when pops outnumber pushes: a technique bug that would leak state. */
export class RenderStateStackError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'RenderStateStackError';
  }
}
