/**
 * Effect modules: the techniques of some effects (shadows, CSG) come to a renderer as
 * modules, so an application that bundles only `CoreRenderer` carries none of their
 * code. A module takes part in every stage the renderer runs for a frame — the
 * pre-inspection (§6.3.1), the choice of depth convention, the techniques of each
 * evaluation of the scene, the shading of single shapes and `explain()` — through the
 * interfaces here. `Renderer` is the core with every module.
 */
import type { Camera } from '../../scene/camera.js';
import type { EdgeEnhancement } from '../../scene/npr-shading.js';
import type { Shape } from '../../scene/shape.js';
import type { DepthConventionName } from './depth-convention.js';
import type { DrawItem } from './draw-item.js';
import type { Engine } from './engine.js';
import type { EnvironmentReflector } from '../mirrors/environment-technique.js';
import type { OmissionNote } from './explain.js';
import type { FrameServices } from './frame-services.js';
import type { Inspection } from './inspection.js';
import type { PassResource } from './pass-declaration.js';
import { PassPlanningError } from './pass-planner.js';
import type { PassView } from './pass-view.js';
import type { RenderResources } from './render-resources.js';
import type { ShadingOptions } from '../shading/options.js';
import type { MirrorInstance } from '../mirrors/stencil-technique.js';
import type { ActivePass, Technique } from './technique.js';
import type { PeeledSolids } from '../transparency/depth-peeling-technique.js';

/** The names of the built-in modules, as error messages and `explain()` give them. */
export type EffectModuleName = 'shadowEffects' | 'csgEffects';

/** A scene declares an effect whose module the renderer was made without. */
export class MissingEffectModuleError extends PassPlanningError {
  constructor(
    /** The attribute or node that declares the effect, and its shape. */
    readonly declaration: string,
    /** The module to add. */
    readonly module: EffectModuleName,
    what: string,
  ) {
    super(
      `${declaration} declares ${what}, but this renderer was made without ${module}: ` +
        `create it with new CoreRenderer(device, { effects: [${module}] }) or use Renderer, which has every effect`,
    );
  }
}

/**
 * A set of effects a renderer can be given. A module keeps no state of one renderer:
 * `install` adds its caches to that renderer's resources, so one module object may be
 * given to several renderers.
 */
export interface EffectModule {
  /** Names the module in messages and `explain()`. */
  readonly name: EffectModuleName;
  /** Adds the module's caches to a renderer's resources, once, when the renderer is made. */
  install(resources: RenderResources): void;
  /** Starts one pre-inspection of a scene. */
  inspect(): EffectDeclarations;
}

/** What the core renderer's pre-inspection found, which modules may consult. */
export interface CoreDeclarations {
  /** Facet shapes under a PlanarMirror. */
  readonly mirrors: readonly MirrorInstance[];
  /** Shape instances under an EnvironmentMirror. */
  readonly reflectors: readonly EnvironmentReflector[];
  /** The EdgeEnhancement attributes in effect. */
  readonly edgeEnhancements: readonly EdgeEnhancement[];
  /** Shape instances the core draws as transparent (material alpha < 1, not claimed by a module). */
  readonly transparentShapes: number;
  /** The transparency technique the scene asks for. */
  readonly transparency: 'sorted' | 'depth-peeling';
}

/**
 * A module's findings in one pre-inspection of a scene, and its part in the frames
 * rendered from them. The renderer calls `shape` for every shape instance met, then
 * `finish` once, then `evaluate` per evaluation of the scene.
 */
export interface EffectDeclarations {
  /**
   * A shape instance at the traversal's place in `engine`; throws for declarations the
   * module refuses. Returns true when the module draws the shape in its own way (a CSG
   * primitive): the core then counts it in none of its own effects (transparency).
   */
  shape(shape: Shape, engine: Engine): boolean;
  /**
   * Whether the module has transparent geometry the depth-peeling layers must peel with
   * the transparent shapes (transparent CSG, §7.5): the frame then peels all its
   * transparency.
   */
  readonly peelsTransparency: boolean;
  /** After the traversal: resolves what was collected, and refuses combinations with the core's effects. */
  finish(inspection: Inspection, core: CoreDeclarations): void;
  /** The depth convention frames of this scene need instead of the renderer's (CSG: `conventional`), or undefined. */
  readonly depthConvention: DepthConventionName | undefined;
  /** Whether the frame adds light passes, whose radiance must be blended in linear light. */
  readonly lightPasses: boolean;
  /** The module's part in one evaluation of the scene, or null when the scene declares none of its effects. */
  evaluate(context: EvaluationContext): EffectEvaluation | null;
  /** Lines for `explain()` about the last evaluation. */
  explain(camera: Camera): EffectExplanation;
}

/** What a module knows of one evaluation of the scene before its techniques are made. */
export interface EvaluationContext {
  /** The camera of this evaluation (an eye, a lens sample). */
  readonly camera: Camera;
  /** Stencil bits of the bound target. */
  readonly stencilBits: number;
  /** What the core found in the scene. */
  readonly core: CoreDeclarations;
}

/**
 * Where a module's techniques go in a frame's list (request order, which the planner
 * keeps where declarations leave it free) and what the main pass reads.
 */
export interface TechniqueSlots {
  /** What the main pass reads (textures merged into its shading); a module may add to it. Read by techniques in `start`. */
  readonly mainReads: PassResource[];
  /** Before the main technique (CSG: the library's stencil use ends before anyone else's begins). */
  readonly beforeMain: Technique[];
  /** Right after the main technique (shadows). */
  readonly afterMain: Technique[];
  /** After transparency, before highlighting (CSG in reflections ends a reflection pass before glass does). */
  readonly afterTransparency: Technique[];
  /** Whether the frame renders reflected views (stencil, texture or environment mirrors). */
  readonly reflected: boolean;
  /** Transparent geometry to peel in the depth-peeling layers with the transparent shapes (at most one source). */
  peeled: PeeledSolids | null;
}

/** A module's part in one evaluation of the scene. */
export interface EffectEvaluation {
  /** Whether the camera's projection needs no far plane (shadow volumes reach infinity). */
  readonly infiniteFar: boolean;
  /** Makes the module's techniques for the frame and puts them into their slots. */
  techniques(services: FrameServices, slots: TechniqueSlots): void;
  /**
   * Shapes no pass may cull by their own bounds (CSG primitives: an intersected one off
   * screen still bounds what is on it), or undefined when the module has none.
   */
  readonly neverCulled?: (shape: Shape, engine: Engine) => boolean;
  /** Extra shading options of a shape in a single-light pass (CSG: the clip matrix its depth was drawn with). */
  singleLightShading(
    item: DrawItem,
    shape: Shape,
    engine: Engine,
    pass: ActivePass,
    view: PassView,
  ): Partial<ShadingOptions> | undefined;
}

/** A module's lines in `explain()`. */
export interface EffectExplanation {
  /** Lines right after the frame line (the shadow technique per light). */
  readonly header: readonly string[];
  /** Notes after the core's first notes (what CSG did). */
  readonly notes: readonly string[];
  /** What the module left out, and why. */
  readonly omissions: readonly OmissionNote[];
}
