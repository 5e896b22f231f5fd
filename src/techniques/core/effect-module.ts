/**
 * Effect modules: every effect family (shadows, mirrors, transparency, highlighting,
 * surface shading, CSG) comes to a renderer as a module, so an application that bundles
 * `CoreRenderer` with some of them carries none of the others' code, and the core names
 * no effect. A module takes part in every stage the renderer runs for a frame — the
 * pre-inspection, the choice of depth convention and frame target, the
 * techniques of each evaluation of the scene, the local techniques of shapes, the
 * shading of single shapes and `explain()` — through the interfaces here. `Renderer` is
 * the core with every module.
 */
import type { Camera } from '../../scene/camera.js';
import type { Attribute } from '../../scene/attribute.js';
import type { EffectModuleName } from '../../scene/effect-module-name.js';
import type { EdgeEnhancement } from '../../scene/npr-shading.js';
import type { Scene } from '../../scene/scene.js';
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
import type { RenderResources } from '../resources/render-resources.js';
import type { Shader } from '../shading/shader.js';
import type { ShadingOptions } from '../shading/options.js';
import type { MirrorInstance } from '../mirrors/stencil-technique.js';
import type { ActivePass, Technique } from './technique.js';
import type { PeeledLayerOverlay, PeeledSolids } from '../transparency/depth-peeling-technique.js';

export type { EffectModuleName } from '../../scene/effect-module-name.js';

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
        `add ${module} to the effects of its CoreRenderer, or use Renderer, which has every effect`,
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
  /**
   * Whether the module draws some shapes in its own way (CSG primitives): such modules
   * see each shape first, and the others learn that it is claimed.
   */
  readonly claimsShapes?: boolean;
  /** Adds the module's caches to a renderer's resources, once, when the renderer is made. */
  install(resources: RenderResources): void;
  /** Starts one pre-inspection of `scene`; the module records what others must know in `facts`. */
  inspect(facts: SceneDeclarations, scene: Scene): EffectDeclarations;
  /** The local technique for a surface-shading attribute the module evaluates, or null. */
  shader?(attribute: Attribute, resources: RenderResources): Shader | null;
}

/**
 * What the modules' pre-inspection found that other modules consult (to combine with it,
 * or to refuse the combination by name). Filled during the traversal; complete when
 * `finish` is called.
 */
export interface SceneDeclarations {
  /** Facet shapes under a PlanarMirror. */
  readonly mirrors: MirrorInstance[];
  /** Shape instances under an EnvironmentMirror. */
  readonly reflectors: EnvironmentReflector[];
  /** The EdgeEnhancement attributes in effect. */
  readonly edgeEnhancements: EdgeEnhancement[];
  /** Shape instances drawn as transparent shapes (material alpha < 1, not claimed by a module, not under an Alternative). */
  transparentShapes: number;
  /** The transparency technique the scene asks for. */
  readonly transparency: 'sorted' | 'depth-peeling';
  /** Whether a module has transparent geometry of its own that the depth-peeling layers must peel (transparent CSG); set after the traversal. */
  peeledByModule: boolean;
}

/**
 * A module's findings in one pre-inspection of a scene, and its part in the frames
 * rendered from them. The renderer calls `shape` for every shape instance met, then
 * `finish` once, then `evaluate` per evaluation of the scene.
 */
export interface EffectDeclarations {
  /**
   * A shape instance at the traversal's place in `engine`; throws for declarations the
   * module refuses. `claimed` says whether a module that claims shapes draws it its own
   * way; a module that does returns true.
   */
  shape(shape: Shape, engine: Engine, claimed: boolean): boolean;
  /**
   * Whether the module has transparent geometry the depth-peeling layers must peel with
   * the transparent shapes (transparent CSG): the frame then peels all its
   * transparency.
   */
  readonly peelsTransparency: boolean;
  /** After the traversal: resolves what was collected, and refuses combinations with other modules' effects. */
  finish(inspection: Inspection, facts: SceneDeclarations): void;
  /** The depth convention frames of this scene need instead of the renderer's (CSG: `conventional`), or undefined. */
  readonly depthConvention: DepthConventionName | undefined;
  /** Whether the frame adds light passes, whose radiance must be blended in linear light. */
  readonly lightPasses: boolean;
  /** Whether the frame blends colour over colour (transparency): a float target then needs float blending. */
  readonly blends: boolean;
  /** Whether the frame copies its depth into textures (depth peeling, alternatives): not from a multisampled canvas. */
  readonly copiesDepth: boolean;
  /**
   * Whether the frame copies colour it drew into a texture (a stencil mirror's reflection,
   * mixed into its surface): a multisampled canvas cannot be copied, so such a frame
   * then goes through the frame target. Absent means false.
   */
  readonly copiesColor?: boolean;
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
  /** What the modules found in the scene. */
  readonly facts: SceneDeclarations;
  /** The scene. */
  readonly scene: Scene;
  /** Its pre-inspection. */
  readonly inspection: Inspection;
}

/**
 * Where a module's techniques go in a frame's list. The planner orders passes by what
 * they read and write and by colour mode; where declarations leave the order free,
 * passes keep request order, which these phases of frame composition give: before the
 * main pass, after it (light passes, reflections), over the opaque image before
 * anything transparent, transparent, after transparency, and the overlay on top.
 * Within a phase, modules come in the renderer's order, those that claim shapes first.
 */
export interface TechniqueSlots {
  /** What the main pass reads (textures merged into its shading); a module may add to it. Read by techniques in `start`. */
  readonly mainReads: PassResource[];
  /** What the main pass writes besides colour and depth (a mirror's stencil region). */
  readonly mainWrites: PassResource[];
  /** Before the main technique (CSG: the library's stencil use ends before anyone else's begins). */
  readonly beforeMain: Technique[];
  /** Right after the main technique (light passes, reflections). */
  readonly afterMain: Technique[];
  /** Over the opaque image, before anything transparent (lines that belong to the opaque image). */
  readonly overOpaque: Technique[];
  /** Transparent shapes. */
  readonly transparent: Technique[];
  /** After transparency (CSG in reflections ends a reflection pass before glass does). */
  readonly afterTransparency: Technique[];
  /** On top of everything (highlighting). */
  readonly overlay: Technique[];
  /** Whether the frame renders reflected views (stencil, texture or environment mirrors, environment captures). */
  readonly reflected: boolean;
  /** Transparent geometry to peel in the depth-peeling layers with the transparent shapes (at most one source). */
  peeled: PeeledSolids | null;
  /** What draws onto each depth-peeling layer before it is composited (lines of a layer's surfaces). */
  readonly peeledOverlays: PeeledLayerOverlay[];
}

/** A module's part in one evaluation of the scene. */
export interface EffectEvaluation {
  /** Whether the camera's projection needs no far plane (shadow volumes reach infinity). */
  readonly infiniteFar: boolean;
  /** Makes the module's techniques for the frame and puts them into their slots. */
  techniques(services: FrameServices, slots: TechniqueSlots): void;
  /**
   * Whether the module's techniques render views of the scene besides the camera's
   * (environment captures) and name them in `reflectionPasses`: the frame then has the
   * techniques that draw into reflected views (CSG in reflections).
   */
  readonly rendersReflectedViews?: boolean;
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
