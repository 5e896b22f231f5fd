/**
 * What a pass says about itself (Filament's frame graph idea): the kind of
 * pass, and which resources it reads and writes. The planner orders passes and
 * allocates stencil bits from these declarations alone; nobody numbers passes.
 */
import type { ReadonlyMat4 } from 'gl-matrix';
import type { Attribute } from '../../scene/attribute.js';
import type { Light } from '../../scene/light.js';
import type { PassView } from './pass-view.js';

/** How a shader decides whether it applies in a pass. */
export type PassType = 'full-shading' | 'single-light' | 'geometry-only' | 'non-shading';

/**
 * How a pass writes colour. The modes are ordered, and that order is the composition
 * rule of a frame: `replace` (the main pass lays down opaque colour) before `add`
 * (light passes add radiance, in any order among themselves) before `over`
 * (transparency blends over the finished opaque image) before `overlay`
 * (highlighting is drawn on top of everything).
 */
export type ColorMode = 'replace' | 'add' | 'over' | 'overlay';

/** The order of colour modes within a frame. */
export const colorModeOrder: Readonly<Record<ColorMode, number>> = { replace: 0, add: 1, over: 2, overlay: 3 };

/** A resource a pass reads or writes. */
export type PassResource =
  | {
      /** Colour of the bound target. */
      readonly kind: 'color';
      /** How the pass composes with what is there. */
      readonly mode: ColorMode;
    }
  | {
      /** The bound target's depth. */
      readonly kind: 'depth';
    }
  /**
   * `bits` stencil bits under a name; the planner decides which bits. A `counter`
   * counts with increment/decrement (shadow volumes), which carries across bits, so it
   * gets the lowest bits of the buffer.
   */
  | {
      /** Stencil bits. */
      readonly kind: 'stencil';
      /** The name passes share the bits by. */
      readonly name: string;
      /** How many bits. */
      readonly bits: number;
      /** Counted with increment/decrement. */
      readonly counter?: boolean;
    }
  /** A named texture (shadow map, mirror image, …) that one pass makes and others sample. */
  | {
      /** A texture. */
      readonly kind: 'texture';
      /** The name passes share it by. */
      readonly name: string;
    };

/** Colour written in a composition mode. */
export function color(mode: ColorMode = 'replace'): PassResource {
  return { kind: 'color', mode };
}

/** The depth buffer. */
export function depth(): PassResource {
  return { kind: 'depth' };
}

/** `bits` stencil bits known as `name` (default one bit); `counter` for increment/decrement counting. */
export function stencil(name: string, bits = 1, options: { counter?: boolean } = {}): PassResource {
  return options.counter ? { kind: 'stencil', name, bits, counter: true } : { kind: 'stencil', name, bits };
}

/** A named texture. */
export function texture(name: string): PassResource {
  return { kind: 'texture', name };
}

/**
 * What a pass may leave out. By default the
 * shapes outside its `view` (or the camera's); a pass that draws with other matrices
 * declares the clip volume it draws in; a pass that draws beyond the shapes' bounds
 * (extruded shadow volumes, outlines widened in screen space) culls nothing.
 */
export type PassCulling =
  | {
      /** Cull by the pass's view (the camera's, or the pass's own `view`). */
      readonly kind: 'view';
    }
  | {
      /** Cull by a clip volume of the pass's own (a light's frustum). */
      readonly kind: 'clip';
      /** World → clip of what the pass draws in. */
      readonly clip: ReadonlyMat4;
      /** Its name for explain(). */
      readonly what: string;
    }
  | {
      /** Cull nothing. */
      readonly kind: 'none';
      /** Why, for explain(). */
      readonly why: string;
    };

/** A pass as a technique requests it. */
export interface PassDeclaration {
  /** The light of a single-light pass. */
  readonly light?: Light;
  /** Unique within the frame, e.g. `shadow-map:light#3`. */
  readonly name: string;
  /** Tells shaders whether they apply. */
  readonly type: PassType;
  /** What the pass needs others to have made. */
  readonly reads?: readonly PassResource[];
  /** What the pass makes or changes. */
  readonly writes?: readonly PassResource[];
  /** Why the pass runs, in words, for `explain()`. */
  readonly reason?: string;
  /** The view the pass renders (a mirror's reflected camera); default the frame's camera. */
  readonly view?: PassView;
  /** Attributes the pass puts in effect at the root, before the scene's. */
  readonly attributes?: readonly Attribute[];
  /**
   * Attribute types the scene may not set in this pass:
   * with an extra attribute of the same type, a technique's own texture or material
   * cannot be replaced by one in the scene.
   */
  readonly ignoredAttributeTypes?: readonly string[];
  /** What the pass culls by; default its view (see `PassCulling`). */
  readonly culling?: PassCulling;
  /**
   * The pass's technique collects the shapes of CSG solids itself (through
   * `RenderResources.makeCasterSolids`) and draws them as solids: the CSG module lets
   * them through to it rather than leaving them out.
   */
  readonly drawsSolids?: boolean;
}

/** Describes a resource in the words `explain()` uses. */
export function describeResource(r: PassResource): string {
  switch (r.kind) {
    case 'color':
      return `colour (${r.mode})`;
    case 'depth':
      return 'depth';
    case 'stencil':
      return `stencil "${r.name}" (${r.bits} bit${r.bits === 1 ? '' : 's'})`;
    case 'texture':
      return `texture "${r.name}"`;
  }
}
