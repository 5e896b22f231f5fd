/**
 * Depth conventions (numerical stability): how clip-space depth, the depth
 * buffer's format, the comparison and the clear value fit together. Every technique
 * takes these from one `DepthConvention` instead of hard-coding LESS and 1.0, so a
 * shadow map, a CSG pass or a mirror agrees with the main pass on what "nearer" is.
 *
 * Why reversed-Z: a perspective depth buffer stores roughly 1/distance. A float
 * buffer has its finest steps near 0, so mapping far → 0 and near → 1 cancels the
 * 1/distance crowding and leaves a constant *relative* precision (~2⁻²⁴) at every
 * distance — but only if nothing adds 0.5 on the way, which the −1…1 clip range does
 * (window depth = ½·NDC + ½). `EXT_clip_control` removes that step; without it the
 * fragment shader can write the same window depth itself from gl_FragCoord.w.
 */
import type { mat4 } from 'gl-matrix';
import type { Capabilities } from '../../gl/capabilities.js';
import type { DepthFormat } from '../../gl/framebuffer.js';
import type { ClipDepth, CompareFunc, RenderStateChange } from '../../gl/render-state.js';
import type { Camera, DepthMapping } from '../../scene/camera.js';

/** The conventions effectgraph knows; `chooseDepthConvention` picks one per context. */
export type DepthConventionName =
  | 'conventional'
  | 'reversed-z'
  | 'reversed-float'
  | 'reversed-fragment-depth'
  | 'logarithmic';

/**
 * What the fragment stage writes to gl_FragDepth, if anything. `linear-in-w` writes
 * `k.x · gl_FragCoord.w + k.y` (the exact window depth of a perspective projection);
 * `logarithmic` writes `−log2(k.x · gl_FragCoord.w) · k.y`.
 */
export type FragmentDepth = 'none' | 'linear-in-w' | 'logarithmic';

/** One depth convention: everything a pass needs to draw into, test against and clear depth. */
export interface DepthConvention {
  /** Which convention this is. */
  readonly name: DepthConventionName;
  /** Where the projection puts near and far in NDC depth. */
  readonly mapping: DepthMapping;
  /** Clip-space depth range (`zero-to-one` needs `EXT_clip_control`). */
  readonly clip: ClipDepth;
  /** The test that lets nearer fragments through: `less` or `greater`. */
  readonly depthFunc: CompareFunc;
  /** The value that means "nothing drawn yet" (the far end). */
  readonly clearDepth: number;
  /** The depth format the convention's precision figures assume. */
  readonly depthFormat: DepthFormat;
  /** True when the depth buffer must be an offscreen one (the canvas has 24-bit fixed point). */
  readonly offscreen: boolean;
  /**
   * Whether perspective passes write gl_FragDepth. Such passes lose early depth
   * rejection, and polygon offset has no effect on them (it offsets rasterised depth):
   * techniques must bias in the shader instead.
   */
  readonly fragmentDepth: FragmentDepth;
  /** Render state of a depth-tested, depth-writing pass under this convention. */
  readonly state: RenderStateChange;
  /**
   * The camera's projection with this convention's depth mapping; `infiniteFar` drops
   * the far plane (shadow volumes reach infinity and must not be clipped).
   */
  projection(camera: Camera, aspect: number, infiniteFar?: boolean): mat4;
  /** The `k` of `fragmentDepth` for `camera` (zeros when nothing is written), for the same projection. */
  fragmentDepthCoefficients(camera: Camera, infiniteFar?: boolean): [number, number];
  /** One line for logs and `explain`-style reports. */
  describe(): string;
}

interface Recipe {
  mapping: DepthMapping;
  clip: ClipDepth;
  reversed: boolean;
  depthFormat: DepthFormat;
  fragmentDepth: FragmentDepth;
  summary: string;
}

const recipes: Record<DepthConventionName, Recipe> = {
  conventional: {
    mapping: { near: -1, far: 1 },
    clip: 'negative-one-to-one',
    reversed: false,
    depthFormat: 'depth24-stencil8',
    fragmentDepth: 'none',
    summary: 'OpenGL −1…1 clip depth, 24-bit fixed point',
  },
  'reversed-z': {
    mapping: { near: 1, far: 0 },
    clip: 'zero-to-one',
    reversed: true,
    depthFormat: 'depth32f-stencil8',
    fragmentDepth: 'none',
    summary: 'reversed-Z with EXT_clip_control (0…1 clip depth), 32-bit float depth',
  },
  'reversed-float': {
    mapping: { near: 1, far: -1 },
    clip: 'negative-one-to-one',
    reversed: true,
    depthFormat: 'depth32f-stencil8',
    fragmentDepth: 'none',
    summary: 'reversed −1…1 clip depth into 32-bit float depth (no clip control)',
  },
  'reversed-fragment-depth': {
    mapping: { near: 1, far: -1 },
    clip: 'negative-one-to-one',
    reversed: true,
    depthFormat: 'depth32f-stencil8',
    fragmentDepth: 'linear-in-w',
    summary: 'reversed-Z window depth written from gl_FragCoord.w into 32-bit float depth (no clip control)',
  },
  logarithmic: {
    mapping: { near: -1, far: 1 },
    clip: 'negative-one-to-one',
    reversed: false,
    depthFormat: 'depth24-stencil8',
    fragmentDepth: 'logarithmic',
    summary: 'logarithmic depth written in the fragment shader, 24-bit fixed point',
  },
};

/** Every convention's name, in the order tables list them. */
export const depthConventionNames = Object.keys(recipes) as DepthConventionName[];

/** Whether the context can use a convention. */
export function supportsDepthConvention(name: DepthConventionName, capabilities: Capabilities): boolean {
  return recipes[name].clip !== 'zero-to-one' || capabilities.clipControl;
}

/** The convention called `name`; throws if the context cannot use it. */
export function depthConvention(name: DepthConventionName, capabilities: Capabilities): DepthConvention {
  const recipe = recipes[name];
  if (!recipe)
    throw new RangeError(
      `unknown depth convention "${String(name)}"; expected one of ${depthConventionNames.join(', ')}`,
    );
  if (!supportsDepthConvention(name, capabilities)) {
    throw new RangeError(
      `depth convention "${name}" needs EXT_clip_control, which this context (${capabilities.renderer}) lacks`,
    );
  }
  const depthFunc: CompareFunc = recipe.reversed ? 'greater' : 'less';
  const fragmentDepth = recipe.fragmentDepth;
  return {
    name,
    mapping: recipe.mapping,
    clip: recipe.clip,
    depthFunc,
    clearDepth: recipe.reversed ? 0 : 1,
    depthFormat: recipe.depthFormat,
    offscreen: recipe.depthFormat !== 'depth24-stencil8',
    fragmentDepth,
    state: { depth: { test: true, write: true, func: depthFunc, clip: recipe.clip } },
    projection: (camera, aspect, infiniteFar = false) =>
      camera.projectionMatrix(aspect, infiniteFar ? { ...recipe.mapping, infiniteFar } : recipe.mapping),
    fragmentDepthCoefficients(camera, infiniteFar = false) {
      if (fragmentDepth === 'none' || camera.orthographic) return [0, 0];
      const n = camera.near,
        f = camera.far;
      if (fragmentDepth === 'logarithmic') return [n, 1 / Math.log2(f / n)];
      // The projection's own window depth as a function of 1/w, evaluated in float64:
      // window = ½·NDC + ½ with NDC = −P[10] + P[14]·(1/w) (only −1…1 recipes write it).
      const p = camera.projectionMatrix(1, infiniteFar ? { ...recipe.mapping, infiniteFar } : recipe.mapping);
      return [0.5 * p[14]!, 0.5 * (1 - p[10]!)];
    },
    describe: () => `${name}: ${recipe.summary}, depth func ${depthFunc}, clear ${recipe.reversed ? 0 : 1}`,
  };
}

/**
 * The most precise convention the context supports, by the measurements in
 * docs/architecture.md ("Depth and precision"): reversed-Z with clip control where
 * `EXT_clip_control` exists; otherwise reversed-Z written from the fragment shader,
 * which stores the same values (so depth reads agree across backends) at the cost of
 * early depth rejection.
 */
export function chooseDepthConvention(capabilities: Capabilities): DepthConvention {
  return depthConvention(capabilities.clipControl ? 'reversed-z' : 'reversed-fragment-depth', capabilities);
}
