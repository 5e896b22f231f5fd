/**
 * Declarative render state (regl's idea): a technique pushes a small change object,
 * the cache applies only what differs from the GL state and restores it on pop, so
 * nothing leaks between passes (the engine's render-state stack).
 */

/** Depth and stencil comparison functions. */
export type CompareFunc = 'never' | 'less' | 'equal' | 'lequal' | 'greater' | 'notequal' | 'gequal' | 'always';

/** Clip-space depth range: OpenGL's default −1…1 or Direct3D's 0…1 (`EXT_clip_control`). */
export type ClipDepth = 'negative-one-to-one' | 'zero-to-one';

/** Stencil operations. */
export type StencilOp = 'keep' | 'zero' | 'replace' | 'incr' | 'incr-wrap' | 'decr' | 'decr-wrap' | 'invert';

/** Blend factors. */
export type BlendFactor =
  | 'zero'
  | 'one'
  | 'src-color'
  | 'one-minus-src-color'
  | 'dst-color'
  | 'one-minus-dst-color'
  | 'src-alpha'
  | 'one-minus-src-alpha'
  | 'dst-alpha'
  | 'one-minus-dst-alpha'
  | 'constant-color'
  | 'one-minus-constant-color'
  | 'constant-alpha'
  | 'one-minus-constant-alpha'
  | 'src-alpha-saturate';

/** Blend equations. */
export type BlendEquation = 'add' | 'subtract' | 'reverse-subtract' | 'min' | 'max';

/** Stencil function as `[func, ref, mask]`. */
export type StencilFunc = readonly [CompareFunc, number, number];

/** Stencil operations as `[stencil fail, depth fail, depth pass]`. */
export type StencilOps = readonly [StencilOp, StencilOp, StencilOp];

/** The complete state the cache tracks. Every field has a defined value. */
export interface RenderState {
  /** The depth test and depth writes. */
  readonly depth: {
    /** Whether fragments are tested against the depth buffer. */
    readonly test: boolean;
    /** The test's comparison (the convention's: `less`, or `greater` under reversed-Z). */
    readonly func: CompareFunc;
    /** Whether passing fragments write their depth. */
    readonly write: boolean;
    /** `gl.depthRange` as `[near, far]` in window depth. */
    readonly range: readonly [number, number];
    /**
     * Clip-space depth range (`EXT_clip_control`): `zero-to-one` is what reversed-Z
     * needs for full float precision; only contexts with the extension accept it.
     * Absent means `negative-one-to-one`, the WebGL default.
     */
    readonly clip?: ClipDepth;
  };
  /** The stencil test and its operations, per face. */
  readonly stencil: {
    /** Whether the stencil test is on. */
    readonly test: boolean;
    /** The front faces' function. */
    readonly funcFront: StencilFunc;
    /** The back faces' function. */
    readonly funcBack: StencilFunc;
    /** The front faces' operations. */
    readonly opFront: StencilOps;
    /** The back faces' operations. */
    readonly opBack: StencilOps;
    /** The bits front faces may write. */
    readonly writeMaskFront: number;
    /** The bits back faces may write. */
    readonly writeMaskBack: number;
  };
  /** Which of red, green, blue, alpha are written. */
  readonly colorMask: readonly [boolean, boolean, boolean, boolean];
  /** Blending of fragments with the target's colour. */
  readonly blend: {
    /** Whether blending is on. */
    readonly enabled: boolean;
    /** `[rgb, alpha]` equations. */
    readonly equation: readonly [BlendEquation, BlendEquation];
    /** `[srcRGB, dstRGB, srcAlpha, dstAlpha]`. */
    readonly func: readonly [BlendFactor, BlendFactor, BlendFactor, BlendFactor];
    /** The constant colour of the `constant-*` factors. */
    readonly color: readonly [number, number, number, number];
  };
  /** Face culling. */
  readonly cull: {
    /** Whether culling is on. */
    readonly enabled: boolean;
    /** Which faces are culled. */
    readonly face: 'back' | 'front' | 'front-and-back';
    /** The winding of front faces. */
    readonly frontFace: 'ccw' | 'cw';
  };
  /** Depth offset of polygons (`gl.polygonOffset`); no effect where the shader writes depth. */
  readonly polygonOffset: {
    /** Whether the offset is applied. */
    readonly enabled: boolean;
    /** Scales the polygon's depth slope. */
    readonly factor: number;
    /** Multiples of the smallest resolvable depth difference. */
    readonly units: number;
  };
  /** The scissor test. */
  readonly scissor: {
    /** Whether the scissor test is on. */
    readonly enabled: boolean;
    /** `[x, y, width, height]` in pixels. */
    readonly box: readonly [number, number, number, number];
  };
  /** `[x, y, width, height]` in pixels. */
  readonly viewport: readonly [number, number, number, number];
}

/**
 * A change to the render state. Fields left out keep their current value. The
 * stencil shorthands `func`, `op` and `writeMask` set both faces.
 */
export interface RenderStateChange {
  /** Changes to the depth test. */
  depth?: Partial<RenderState['depth']>;
  /** Changes to the stencil test, per face or for both. */
  stencil?: Partial<RenderState['stencil']> & {
    /** Both faces' function. */
    func?: StencilFunc;
    /** Both faces' operations. */
    op?: StencilOps;
    /** Both faces' write mask. */
    writeMask?: number;
  };
  /** The new colour mask. */
  colorMask?: RenderState['colorMask'];
  /** Changes to blending. */
  blend?: Partial<RenderState['blend']>;
  /** Changes to face culling. */
  cull?: Partial<RenderState['cull']>;
  /** Changes to the polygon offset. */
  polygonOffset?: Partial<RenderState['polygonOffset']>;
  /** Changes to the scissor test. */
  scissor?: Partial<RenderState['scissor']>;
  /** The new viewport. */
  viewport?: RenderState['viewport'];
}

/** The WebGL defaults; the viewport is the drawing buffer's size. */
export function defaultRenderState(width: number, height: number): RenderState {
  return {
    depth: { test: false, func: 'less', write: true, range: [0, 1], clip: 'negative-one-to-one' },
    stencil: {
      test: false,
      funcFront: ['always', 0, 0xff],
      funcBack: ['always', 0, 0xff],
      opFront: ['keep', 'keep', 'keep'],
      opBack: ['keep', 'keep', 'keep'],
      writeMaskFront: 0xff,
      writeMaskBack: 0xff,
    },
    colorMask: [true, true, true, true],
    blend: { enabled: false, equation: ['add', 'add'], func: ['one', 'zero', 'one', 'zero'], color: [0, 0, 0, 0] },
    cull: { enabled: false, face: 'back', frontFace: 'ccw' },
    polygonOffset: { enabled: false, factor: 0, units: 0 },
    scissor: { enabled: false, box: [0, 0, width, height] },
    viewport: [0, 0, width, height],
  };
}

/** The state of a full-screen pass that overwrites every pixel of its viewport: no tests, no blending, no culling. */
export function fullScreenPassState(viewport: readonly [number, number, number, number]): RenderStateChange {
  return {
    depth: { test: false, write: false },
    stencil: { test: false },
    blend: { enabled: false },
    cull: { enabled: false },
    colorMask: [true, true, true, true],
    scissor: { enabled: false },
    viewport: [...viewport] as [number, number, number, number],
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
