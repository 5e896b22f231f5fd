/**
 * The core renderer: evaluates a scene's declared effects with cooperating techniques.
 * Per frame it inspects the scene to find which techniques the
 * declared attributes need — and leaves out every technique, pass and program the
 * scene does not need — lets the TechniqueProcessor plan and run their passes, and
 * wraps that in the global effects of the scene (MultiSceneRenderer).
 *
 * The core names no effect: every effect family is an effect module (effect-module.ts)
 * that contributes its findings, techniques, local techniques and `explain()` lines.
 * Colour: the frame is drawn into an sRGB target where blending needs linear light
 * (frame-output.ts). Precision: model-view matrices and lights are float64
 * relative to the camera and rounded once; depth follows the most precise
 * `DepthConvention` of the context.
 */
import type { GLDevice } from '../../gl/device.js';
import type { Camera } from '../../scene/camera.js';
import type { Light } from '../../scene/light.js';
import { SceneError } from '../../scene/errors.js';
import { invalid } from '../../scene/validation.js';
import { PassPlanningError } from './pass-planner.js';
import type { Scene } from '../../scene/scene.js';
import { CullingIndex } from '../culling/pass-culling.js';
import {
  type GlobalPassReport,
  MultiSceneRenderer,
  type SceneEvaluation,
  TargetPool,
} from '../global/multi-scene-renderer.js';
import { RenderResources } from '../resources/render-resources.js';
import { StandardShader } from '../shading/standard-shader.js';
import {
  type DepthConvention,
  type DepthConventionName,
  chooseDepthConvention,
  depthConvention,
} from './depth-convention.js';
import type { EffectExplanation, EffectModule } from './effect-module.js';
import { explainRendered } from './explain.js';

import { routeFrame } from './frame-output.js';
import type { Inspection } from './inspection.js';
import type { ColorOutput } from './pass-view.js';
import {
  type CoreRendererOptions,
  type RenderOptions,
  type RenderStats,
  collectStats,
  emptyStats,
} from './renderer-options.js';
import { SceneEvaluator } from './scene-evaluation.js';
import { DrawLists, SHADOW_TEXTURE_UNITS } from './shape-drawing.js';
import { type FrameDeclarations, inspectScene, scopeChecks } from './scene-inspection.js';
import { type FrameReport, TraversalRecorder } from './technique-processor.js';
import type { RenderTarget } from '../../gl/framebuffer.js';

/** `gpuMemoryBudget`'s default: 512 MiB. */
const DEFAULT_GPU_MEMORY_BUDGET = 512 * 1024 * 1024;

/**
 * Renders scenes on one device with standard shading, the global effects and the
 * effect modules it is given. A scene declaring an effect of a module it lacks is
 * refused with a `MissingEffectModuleError` that names the module.
 */
export class CoreRenderer {
  private readonly resources: RenderResources;
  private readonly pool: TargetPool;
  private readonly multiScene: MultiSceneRenderer;
  private readonly requestedDepth: DepthConventionName | undefined;
  /** The modules, those that claim shapes first: they see shapes and make techniques before the others. */
  private readonly modules: readonly EffectModule[];
  /** Whether the user gave techniques of their own (they may blend light passes: the frame target stays). */
  private readonly customTechniques: boolean;
  private convention: { epoch: number; value: DepthConvention } | undefined;
  private conventional: { epoch: number; value: DepthConvention } | undefined;
  /** Formats the last frame's explanation when asked: most frames are never explained. */
  private lastExplanation: () => string = () => 'no frame rendered yet';
  private canvasFacts: { epoch: number; multisampled: boolean; alpha: boolean } | undefined;
  /** Figures of the last frame. */
  readonly stats: RenderStats = emptyStats();
  private readonly cullingIndex = new CullingIndex();
  private readonly traversals = new TraversalRecorder();
  private readonly drawLists = new DrawLists();
  private readonly evaluator: SceneEvaluator;
  /** The last pre-inspection, reused while the scene's deep version stands still (a walkthrough). */
  private lastInspection:
    | { scene: Scene; version: number; value: { declared: FrameDeclarations; inspection: Inspection } }
    | undefined;

  /** A renderer for `device`; it makes its GPU objects on first use and after a context restore. */
  constructor(
    /** The device the renderer draws on. */
    readonly device: GLDevice,
    options: CoreRendererOptions = {},
  ) {
    const budget = options.gpuMemoryBudget ?? DEFAULT_GPU_MEMORY_BUDGET;
    if (typeof budget !== 'number' || !(budget >= 0))
      invalid('CoreRenderer', 'gpuMemoryBudget', 'a number of bytes ≥ 0 (Infinity for none)', budget);
    this.resources = new RenderResources(device, budget);
    this.pool = new TargetPool(device);
    this.multiScene = new MultiSceneRenderer(this.resources, this.pool);
    this.requestedDepth = options.depthConvention;
    this.customTechniques = (options.techniques ?? []).length > 0;
    const given = options.effects ?? [];
    const twice = given.find((m, i) => given.findIndex((other) => other.name === m.name) !== i);
    if (twice) throw new TypeError(`CoreRenderer: effects lists ${twice.name} twice; give each module once`);
    this.modules = [...given.filter((m) => m.claimsShapes), ...given.filter((m) => !m.claimsShapes)];
    for (const module of this.modules) module.install(this.resources);
    this.evaluator = new SceneEvaluator({
      resources: this.resources,
      shader: new StandardShader(this.resources),
      pool: this.pool,
      modules: this.modules,
      techniques: options.techniques ?? [],
      shaders: options.shaders ?? [],
      instancing: options.instancing ?? false,
      stateSorting: (options.stateSorting ?? false) || (options.instancing ?? false),
      cullingIndex: this.cullingIndex,
      traversals: this.traversals,
      drawLists: this.drawLists,
      cullingMode: options.culling === false ? 'off' : options.culling === 'brute-force' ? 'brute-force' : 'hierarchy',
    });
  }

  /** The depth convention in use on the current context (chosen again after a context restore). */
  get depthConvention(): DepthConvention {
    if (this.convention?.epoch !== this.device.epoch) {
      const caps = this.device.capabilities;
      const value = this.requestedDepth ? depthConvention(this.requestedDepth, caps) : chooseDepthConvention(caps);
      this.convention = { epoch: this.device.epoch, value };
    }
    return this.convention.value;
  }

  /**
   * The last frame in words: the depth convention, each pass with its technique, why
   * it ran, what it read and wrote and how many shapes it drew, and what was left out.
   */
  explain(): string {
    return this.lastExplanation();
  }

  /**
   * Renders `scene` as seen by `camera`. Does nothing while the context is lost; a
   * loss during the frame ends the frame quietly (`device.onLost` hears of it), so a
   * render loop goes on and draws again once the context is restored.
   * Throws `InvalidValueError` naming the node and property, before drawing, when a
   * transform, light or the camera yields values beyond float32, and a
   * `PassPlanningError` naming both effects when declared effects cannot be combined.
   */
  render(scene: Scene, camera: Camera, options: RenderOptions = {}): void {
    try {
      this.renderFrame(scene, camera, options);
    } catch (error) {
      // Once the context is gone every GL call may fail (ContextLostError, or headless-gl's
      // own "Invalid GL context"): the frame is void. A fault of the scene itself is still
      // told, and any other fault recurs after restore.
      if (!this.device.lost || error instanceof SceneError || error instanceof PassPlanningError) throw error;
      this.device.state.abandonPushed();
    }
  }

  private renderFrame(scene: Scene, camera: Camera, options: RenderOptions): void {
    const { device } = this;
    if (device.lost) return;
    // Code outside the renderer may have bound programs of its own since the last frame.
    device.boundProgram = undefined;
    this.traversals.beginFrame(scene);
    this.resources.posedVertices.beginFrame();
    let { declared, inspection } = this.inspect(scene);
    // Motion blur poses the scene between sub-frames: each pose is inspected anew.
    let inspected = scene.deepVersion();
    const dynamicRendersBefore = this.resources.dynamicTextureRenders;
    this.evaluator.unshadowedInViews.clear();
    let sceneEvaluations = 0;
    // A module may need another convention than the renderer's (one that tests less-than on rasterised depth).
    let convention = declared.modules.some((m) => m.depthConvention === 'conventional')
      ? this.conventionalDepth
      : this.depthConvention;
    this.pool.trim();
    this.resources.counters.drawCalls = 0;
    this.resources.counters.triangles = 0;
    device.state.changes = 0;

    let report: FrameReport | undefined;
    const renderScene = (into: RenderTarget | null, output: ColorOutput, viewCamera: Camera = camera) => {
      if (scene.deepVersion() !== inspected) {
        ({ declared, inspection } = this.inspect(scene));
        inspected = scene.deepVersion();
      }
      sceneEvaluations++;
      report = this.evaluator.evaluate(scene, declared, inspection, into, output, viewCamera, convention);
    };
    const evaluation: SceneEvaluation = {
      depthFormat: convention.depthFormat,
      convention,
      camera,
      scene,
      stamp: () => scene.deepVersion(),
      renderScene: (into, view) => renderScene(into, 'linear', view),
    };
    const route = routeFrame({
      target: options.target ?? null,
      globalEffects: scene.effects.length > 0,
      // Light passes add radiance, which is only right in linear light: not into sRGB values.
      lightPasses: declared.modules.some((m) => m.lightPasses),
      blends: declared.modules.some((m) => m.blends),
      copiesDepth: declared.modules.some((m) => m.copiesDepth),
      copiesColor: declared.modules.some((m) => m.copiesColor === true),
      canvasMultisampled: !options.target && this.canvas().multisampled,
      canvasAlpha: options.target !== undefined || this.canvas().alpha,
      canvasCanStoreSrgb: device.canvasCanStoreSrgb,
      opaqueBackground: scene.background[3] >= 1,
      floatBlend: device.capabilities.floatBlend,
      depthFormat: convention.depthFormat,
      ownDepthConvention: declared.modules.some((m) => m.depthConvention !== undefined),
      customTechniques: this.customTechniques,
      depthRange: camera.orthographic ? 0 : camera.far / camera.near,
    });
    // The canvas's depth is 24-bit fixed point, where reversed-Z gains nothing: a depth
    // written by the fragment shader would only cost early depth rejection there.
    if (route.kind === 'scene' && route.into === null && !this.requestedDepth && convention.fragmentDepth !== 'none')
      convention = this.conventionalDepth;
    // The canvas's encoding follows the route: back to RGBA8 for sRGB-encoding shaders and the chain's copy.
    if (!options.target) device.setCanvasSrgb(route.kind === 'scene' && route.srgbCanvas === true);
    let globalPasses: GlobalPassReport[] = [];
    if (route.kind === 'scene') renderScene(route.into, route.output);
    else globalPasses = this.multiScene.evaluate(scene.effects, route.output, evaluation);
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, null);
    // Mesh draws leave their VAO bound; the application gets the context without one.
    device.gl.bindVertexArray(null);
    const posedNote = this.resources.posedVertices.note();
    this.resources.endFrame();
    // A finished progressive accumulation shows its image without evaluating the scene.
    const frame: FrameReport = report ?? { passes: [], stencil: new Map() };
    collectStats(this.stats, frame, globalPasses.length, this.resources);
    this.stats.sceneEvaluations = sceneEvaluations;
    this.stats.drawListPasses = this.drawLists.ran;
    // Every frame with global effects goes through the chain; one without keeps no accumulation buffers.
    this.stats.accumulatedSamples = scene.effects.length > 0 ? this.multiScene.accumulatedSamples : 0;
    if (scene.effects.length === 0) this.multiScene.releaseAccumulators();
    this.stats.dynamicTextureRenders = this.resources.dynamicTextureRenders - dynamicRendersBefore;
    // The modules' lines now: their declarations outlive this frame (the pre-inspection is cached), and a failed later frame must not rewrite this one's.
    const rendered = {
      report: frame,
      globalPasses,
      depth: convention.describe(),
      output: route.note,
      globalEffects: scene.effects.length > 0,
      modules: [
        ...declared.modules.map((m) => m.explain(camera)),
        ...unshadowedNote(this.evaluator.unshadowedInViews),
        ...noteOf(posedNote),
      ],
      installed: this.modules.map((m) => m.name),
    };
    let text: string | undefined;
    const version = scene.deepVersion();
    this.lastExplanation = () =>
      (text ??= [
        explainRendered(rendered),
        ...(scene.deepVersion() === version
          ? scopeChecks(scene)
          : ['check: not made (the scene changed after the frame; render it again to check its scopes)']),
      ].join('\n'));
  }

  /** The pre-inspection, reused while the scene stands still. */
  private inspect(scene: Scene): { declared: FrameDeclarations; inspection: Inspection } {
    const version = scene.deepVersion();
    if (this.lastInspection?.scene === scene && this.lastInspection.version === version)
      return this.lastInspection.value;
    const value = inspectScene(scene, this.modules);
    this.lastInspection = { scene, version, value };
    return value;
  }

  /**
   * Renders every cached shadow map and environment cube again when it is next used.
   * They are kept between frames and re-rendered exactly when what they show changes
   * (a caster, a light, a node's version); call this when they must be redrawn for a
   * reason the scene graph cannot see, e.g. GPU data a technique of your own changed,
   * or to measure their cost (`stats.dynamicTextureRenders` counts them per frame).
   */
  invalidate(): void {
    this.resources.invalidateDynamicTextures();
  }

  /** Frees every GPU object the renderer made. */
  dispose(): void {
    this.resources.dispose();
    this.pool.dispose();
    this.multiScene.releaseAccumulators();
    // The cached pre-inspection and culling index refer to the last scene graph.
    this.lastInspection = undefined;
    this.cullingIndex.clear();
    this.traversals.clear();
    this.drawLists.clear();
  }

  // A context's canvas keeps its sample count and alpha; asking GL every frame would stall a browser.
  private canvas(): { readonly multisampled: boolean; readonly alpha: boolean } {
    if (this.canvasFacts?.epoch !== this.device.epoch) {
      const { gl } = this.device;
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      this.canvasFacts = {
        epoch: this.device.epoch,
        multisampled: Number(gl.getParameter(gl.SAMPLES)) > 0,
        alpha: Number(gl.getParameter(gl.ALPHA_BITS)) > 0,
      };
    }
    return this.canvasFacts;
  }

  /** The conventional depth convention, for frames whose modules need it. */
  private get conventionalDepth(): DepthConvention {
    if (this.conventional?.epoch !== this.device.epoch) {
      this.conventional = {
        epoch: this.device.epoch,
        value: depthConvention('conventional', this.device.capabilities),
      };
    }
    return this.conventional.value;
  }
}

/** A resource's explain() line, if any, as a module's. */
function noteOf(line: string | undefined): EffectExplanation[] {
  return line === undefined ? [] : [{ header: [line], notes: [], omissions: [] }];
}

/** The explain() line naming lights whose shadow maps did not fit a reflection's or glass's program, if any. */
function unshadowedNote(lights: ReadonlySet<Light>): EffectExplanation[] {
  const names = [...lights].map((l) => l.label());
  if (names.length === 0) return [];
  const one = names.length === 1;
  return [
    {
      header: [
        `note: ${names.join(', ')} ${one ? 'lights' : 'light'} reflections and glass unshadowed: ${one ? 'its map does' : 'their maps do'} not fit beside the others in one program's ${SHADOW_TEXTURE_UNITS} shadow texture units (the camera's opaque view is shadowed by ${one ? 'its light pass' : 'their light passes'})`,
      ],
      notes: [],
      omissions: [],
    },
  ];
}
