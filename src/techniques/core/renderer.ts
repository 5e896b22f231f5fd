/**
 * The renderer: evaluates a scene's declared effects with cooperating techniques
 * (DESIGN §2). Per frame it inspects the scene (§6.3.1) to find which techniques the
 * declared attributes need — and leaves out every technique, pass and program the
 * scene does not need — lets the TechniqueProcessor plan and run their passes, and
 * wraps that in the global effects of the scene (MultiSceneRenderer, §6.2).
 *
 * Colour: a frame that blends (glass, light passes, mirror surfaces), copies its depth
 * or has global effects is drawn into an sRGB target, so that blending happens in
 * linear light, and is then copied to the canvas; any other frame is drawn into the
 * canvas directly, its fragment shaders encoding sRGB. Precision
 * (DESIGN §5): model-view matrices and lights are float64 relative to the camera and
 * rounded once; depth follows the most precise `DepthConvention` of the context.
 *
 * Shadows and CSG come as effect modules (effect-module.ts): `CoreRenderer` holds only
 * the modules it is given, so a bundle using it alone leaves their code out;
 * `Renderer` is the core with every module.
 */
import type { GLDevice } from '../../gl/device.js';
import { hasStencil, type RenderTarget } from '../../gl/framebuffer.js';
import type { Attribute } from '../../scene/attribute.js';
import type { Camera } from '../../scene/camera.js';
import { InvalidValueError } from '../../scene/errors.js';
import type { Light } from '../../scene/light.js';
import type { Material } from '../../scene/material.js';
import type { Scene } from '../../scene/scene.js';
import type { Shape } from '../../scene/shape.js';
import { Bumpmap } from '../../scene/surface-shading.js';
import { EdgeEnhancement } from '../../scene/npr-shading.js';
import { Transform } from '../../scene/transform.js';
import { Facet } from '../../scene/facet.js';
import { EnvironmentMirror, PlanarMirror } from '../../scene/mirror.js';
import type { mat4 } from 'gl-matrix';
import {
  mirrorStencil,
  mirrorStencilBits,
  StencilMirrorTechnique,
  type MirrorInstance,
} from '../mirrors/stencil-technique.js';
import { isPlacedAt } from '../mirrors/reflected-view.js';
import { mirrorTexture, TextureMirrorTechnique } from '../mirrors/texture-technique.js';
import {
  environmentTexture,
  EnvironmentMirrorTechnique,
  type EnvironmentReflector,
} from '../mirrors/environment-technique.js';
import type { ReflectionLookup } from '../mirrors/reflection-lookup.js';
import {
  chooseDepthConvention,
  depthConvention,
  type DepthConvention,
  type DepthConventionName,
} from './depth-convention.js';
import { DrawItemCollector, type DrawItem } from './draw-item.js';
import type { ShadowMapLookup } from '../shadows/lookup.js';
import {
  MissingEffectModuleError,
  type CoreDeclarations,
  type EffectDeclarations,
  type EffectEvaluation,
  type EffectExplanation,
  type EffectModule,
  type EffectModuleName,
  type TechniqueSlots,
} from './effect-module.js';
import { Engine } from './engine.js';
import { explainFrame, type OmissionNote } from './explain.js';
import { fitsFloat32, largestMagnitude } from './float32-range.js';
import type { FrameServices } from './frame-services.js';
import { inspect, type Inspection } from './inspection.js';
import { CullingIndex, FrameCulling, type CullingMode } from '../culling/pass-culling.js';
import { OpaqueSorter } from './state-sorting.js';
import { MainTechnique } from './main-technique.js';
import {
  MultiSceneRenderer,
  TargetPool,
  type ChainOutput,
  type GlobalPassReport,
  type SceneEvaluation,
} from '../global/multi-scene-renderer.js';
import { colorModeOrder } from './pass-declaration.js';
import { passView, premultipliedColor, type ColorOutput, type PassView } from './pass-view.js';
import { RenderResources } from './render-resources.js';
import { SilhouetteTechnique } from '../highlighting/silhouette-technique.js';
import { HaloTechnique } from '../highlighting/halo-technique.js';
import { TextureEdgesTechnique } from '../highlighting/texture-edges-technique.js';
import type { Shader } from '../shading/shader.js';
import type { ShadingOptions } from '../shading/options.js';
import { ShaderScheduler } from '../shading/shader-scheduler.js';
import { StandardShader } from '../shading/standard-shader.js';
import type { ActivePass, Technique } from './technique.js';
import { TechniqueProcessor, type FrameReport } from './technique-processor.js';
import { PassPlanningError } from './pass-planner.js';
import { BumpShader } from '../shading/bump-shader.js';
import { CSGOperation, CSGPrimitive } from '../../scene/csg.js';
import { shadowEffectsWith } from '../shadows/effects.js';
import { csgEffects } from '../csg/effects.js';
import { makeNprShader, nprShaderName } from '../shading/npr-shaders.js';
import { EdgeEnhancementTechnique } from '../shading/edge-enhancement-technique.js';
import { TransparencyTechnique } from '../transparency/sorted-technique.js';
import { DepthPeelingTechnique } from '../transparency/depth-peeling-technique.js';
import {
  AlternativeDeclarations,
  AlternativeTechnique,
  type AlternativeGroup,
} from '../transparency/alternative-technique.js';
import { Alternative } from '../../scene/alternative.js';

/**
 * Effects whose techniques come in modules, and how the core finds their declarations
 * on a shape: a scene that declares one is refused by a renderer without the module.
 */
const moduleEffects: readonly {
  module: EffectModuleName;
  what: string;
  find: (engine: Engine) => string | undefined;
}[] = [
  {
    module: 'shadowEffects',
    what: 'shadows',
    find: (e) => (e.poly('shadow-casting')[0] ?? e.poly('shadowed')[0])?.attribute.label(),
  },
  {
    module: 'csgEffects',
    what: 'a CSG solid',
    find: (e) =>
      e.path.find((n) => n instanceof CSGOperation || n instanceof CSGPrimitive)?.label() ??
      e.mono('csg-product')?.attribute.label(),
  },
];

/**
 * Which planar mirrors the stencil draws and which a texture (§3.4.1): as each mirror
 * asks, `auto` taking the stencil where the target has the bits for all of them.
 * Throws when a mirror asks for the stencil and the target has none.
 */
function splitMirrors(
  mirrors: readonly MirrorInstance[],
  stencilBits: number,
): { stencilMirrors: MirrorInstance[]; textureMirrors: MirrorInstance[]; why: string } {
  const bumpedStencil = mirrors.find((m) => m.bumpmap && m.attribute.technique === 'stencil');
  if (bumpedStencil) {
    throw new PassPlanningError(
      `${bumpedStencil.attribute.label()} asks for the stencil technique, but ${bumpedStencil.shape.label()} is under ${bumpedStencil.bumpmap!.label()}: a stencil reflection cannot follow bumped normals; use technique "texture" or "auto"`,
    );
  }
  // A bumped mirror reflects through a texture, which the bumped normals can displace.
  const wantsStencil = mirrors.filter((m) => m.attribute.technique !== 'texture' && !m.bumpmap);
  const fits = mirrorStencilBits(wantsStencil.length) <= stencilBits;
  const forced = mirrors.find((m) => m.attribute.technique === 'stencil');
  if (forced && !fits) {
    throw new PassPlanningError(
      `${forced.attribute.label()} asks for the stencil technique, but the target has ${stencilBits} stencil bits and ${wantsStencil.length} stencil mirror(s) need ${mirrorStencilBits(wantsStencil.length)}; use technique "texture" or "auto"`,
    );
  }
  const stencilMirrors = fits ? wantsStencil : [];
  const textureMirrors = mirrors.filter((m) => !stencilMirrors.includes(m));
  const reasons = new Set(
    textureMirrors.map((m) =>
      m.attribute.technique === 'texture'
        ? 'texture requested by the mirror'
        : m.bumpmap
          ? `auto: ${m.shape.label()} is bump-mapped, and only a texture reflection follows bumped normals`
          : `auto: the target has ${stencilBits} stencil bits`,
    ),
  );
  return { stencilMirrors, textureMirrors, why: [...reasons].join('; ') };
}

/**
 * Why a frame drawn for the canvas needs the sRGB frame target (linear-light blending,
 * a depth copy, or global effects reading the image); empty when it can be drawn into
 * the canvas directly.
 */
function frameTargetNeeds(
  declared: DeclaredEffects,
  scene: Scene,
  lightPasses: boolean,
  copiesDepth: boolean,
  customTechniques: boolean,
): string[] {
  const needs: string[] = [];
  if (scene.effects.length > 0) needs.push('global effects read the frame');
  if (lightPasses) needs.push('shadowed lights add light passes, which blend in linear light');
  if (copiesDepth) needs.push("depth peeling or alternatives copy the frame's depth");
  if (declared.transparentShapes > 0) needs.push('glass (material alpha < 1) blends in linear light');
  if (declared.mirrors.length > 0) needs.push('a planar mirror blends its surface over the reflection');
  if (declared.haloShapes > 0 || declared.edgeShapes > 0) needs.push('halos and texture edges blend in linear light');
  if (declared.modules.some((m) => m.depthConvention !== undefined))
    needs.push('CSG needs its own depth convention in a target of its format');
  if (customTechniques) needs.push('techniques of your own may add light passes, which blend in linear light');
  return needs;
}

/** Options of a renderer. */
export interface RendererOptions {
  /**
   * Use this depth convention instead of the best one the context supports (for
   * measurements and comparisons; see `chooseDepthConvention`).
   */
  depthConvention?: DepthConventionName;
  /**
   * Techniques of your own, made for each frame from the frame's services (return
   * null to take no part). They join the frame's plan like the built-in ones.
   */
  techniques?: readonly TechniqueFactory[];
  /**
   * Local techniques of your own (§6.4): given a surface-shading attribute, return the
   * shader that evaluates it, or null to leave it to the built-in ones.
   */
  shaders?: readonly ShaderFactory[];
  /**
   * Apply shadow maps in the main pass's shading instead of a light pass per shadowed
   * light (§6.5); default true. Up to four lights per frame are merged; shadow volumes
   * always need their own light pass. Off only to measure the difference.
   */
  mergeShadowLookups?: boolean;
  /**
   * View-frustum culling per pass (§6.5, docs/culling.md); default true: a bounding
   * volume hierarchy over the shapes' world bounds answers each pass's view.
   * `'brute-force'` tests every shape's box instead, false culls nothing; both only to
   * measure the difference (the images are the same).
   */
  culling?: boolean | 'brute-force';
  /**
   * Draw the main pass's opaque standard-shaded shapes grouped by lights, texture,
   * material and mesh instead of in traversal order (src/techniques/core/state-sorting.ts);
   * default false. Exactly coplanar faces may then resolve the other way.
   */
  stateSorting?: boolean;
  /**
   * With state sorting, draw each run of sorted shapes that share mesh, material,
   * texture, lights and shading options as one instanced draw, each instance with its
   * own model-view matrix; default false. Implies `stateSorting`.
   */
  instancing?: boolean;
}

/** Options of a `CoreRenderer`: a `Renderer`'s, with the effect modules to use instead of the shadow module's option. */
export interface CoreRendererOptions extends Omit<RendererOptions, 'mergeShadowLookups'> {
  /** The effect modules the renderer evaluates besides the core's effects (none by default), e.g. `[shadowEffects, csgEffects]`. */
  effects?: readonly EffectModule[];
}

/** Makes the local technique for a surface-shading attribute, or null if it is not this factory's. */
export type ShaderFactory = (attribute: Attribute, resources: RenderResources) => Shader | null;

/** Makes a technique for one frame, or null when the frame does not need it. */
export type TechniqueFactory = (services: FrameServices) => Technique | null;

/** Options of one `render` call. */
export interface RenderOptions {
  /**
   * Draw into this target instead of the canvas. An `srgba8` or float colour target
   * receives linear light and blends correctly; an `rgba8` one receives sRGB values.
   * Colour is premultiplied by alpha, as the canvas expects it.
   */
  target?: RenderTarget | null;
}

/** What the last frame did. */
export interface RenderStats {
  /** Passes of the scene the TechniqueProcessor ran. */
  passes: number;
  /** Full-screen passes of the global effects and the copy to the canvas. */
  globalPasses: number;
  /** Draw calls of every pass, full-screen ones included. */
  drawCalls: number;
  /** Triangles those draw calls sent. */
  triangles: number;
  /** Render-state fields sent to GL during the frame. */
  stateChanges: number;
  /** Programs this renderer has compiled and alive on the current context. */
  programs: number;
  /** Live textures on the device. */
  textures: number;
  /** Live render targets on the device. */
  renderTargets: number;
  /** GPU bytes held by the device's live buffers, textures and renderbuffers. */
  gpuBytes: number;
  /** Times the scene was evaluated (sub-frames of depth of field, stereo eyes, …; 1 without global effects). */
  sceneEvaluations: number;
  /** Sub-frames in the image of the outermost accumulating effect (progressive ones grow over frames); 0 without one. */
  accumulatedSamples: number;
  /** Shadow maps and environment cubes rendered during the frame (cached ones are not rendered again). */
  dynamicTextureRenders: number;
  /** Shape instances the passes left out because they lay outside the pass's view, summed over the passes counted in `passes` (the last scene evaluation). */
  culledShapes: number;
}

/** What the pre-inspection found the scene to declare. */
interface DeclaredEffects {
  /** Shape instances with material alpha < 1 that are not under an Alternative (CSG shapes apart). */
  transparentShapes: number;
  /** The transparency technique the scene asks for. */
  transparency: 'sorted' | 'depth-peeling';
  /** Whether a module has transparent geometry to peel (transparent CSG, §7.5): then all transparency is peeled. */
  peeledByModule: boolean;
  /** The Alternatives by id (§3.3.3), in the order met. */
  alternatives: AlternativeGroup[];
  highlightedShapes: number;
  /** Shape instances under a Bumpmap. */
  bumpedShapes: number;
  /** Shape instances under more than one surface shading: the innermost draws them (§3.8.1). */
  overriddenShadings: { count: number; example?: { shape: Shape; inner: Attribute; outer: Attribute } };
  /** Shape instances by the NPR shader that draws them (NPR shaders ignore shadows). */
  nprShapes: Map<string, number>;
  /** The EdgeEnhancement attributes in effect, and how many shape instances they cover. */
  edgeEnhancements: EdgeEnhancement[];
  edgeEnhancedShapes: number;
  /** Of those, the transparent ones, which get no lines: the lines belong to the opaque image. */
  edgeEnhancedGlass: number;
  /** Shape instances under a Halo, and under TextureEdges (declared, or by a Highlight's style). */
  haloShapes: number;
  edgeShapes: number;
  /** Facet shapes under a PlanarMirror, and shapes under one that cannot mirror (not planar). */
  mirrors: MirrorInstance[];
  ignoredMirrors: Shape[];
  /** Shape instances under an EnvironmentMirror. */
  reflectors: EnvironmentReflector[];
  /** What each effect module found, in module order. */
  modules: EffectDeclarations[];
}

/**
 * Renders scenes on one device with the core's effects (standard and NPR shading,
 * bump mapping, mirrors, transparency, highlighting, global effects) and the effect
 * modules it is given. A scene declaring an effect of a module it lacks is refused
 * with a `MissingEffectModuleError`.
 */
export class CoreRenderer {
  private readonly resources: RenderResources;
  private readonly shader: StandardShader;
  private readonly pool: TargetPool;
  private readonly multiScene: MultiSceneRenderer;
  private readonly requestedDepth: DepthConventionName | undefined;
  private readonly customTechniques: readonly TechniqueFactory[];
  private readonly customShaders: readonly ShaderFactory[];
  private readonly modules: readonly EffectModule[];
  /** Effects of modules this renderer lacks: refused when a scene declares them. */
  private readonly missingModules: typeof moduleEffects;
  private convention: { epoch: number; value: DepthConvention } | undefined;
  private csgConvention: { epoch: number; value: DepthConvention } | undefined;
  /** Formats the last frame's explanation when asked: most frames are never explained. */
  private lastExplanation: () => string = () => 'no frame rendered yet';
  private multisampled: { epoch: number; value: boolean } | undefined;
  /** Figures of the last frame. */
  readonly stats: RenderStats = {
    passes: 0,
    globalPasses: 0,
    drawCalls: 0,
    triangles: 0,
    stateChanges: 0,
    programs: 0,
    textures: 0,
    renderTargets: 0,
    gpuBytes: 0,
    sceneEvaluations: 0,
    accumulatedSamples: 0,
    dynamicTextureRenders: 0,
    culledShapes: 0,
  };
  private readonly cullingMode: CullingMode;
  private readonly stateSorting: boolean;
  private readonly instancing: boolean;
  private readonly cullingIndex = new CullingIndex();
  /** The last pre-inspection, reused while the scene's deep version stands still (a walkthrough). */
  private lastInspection:
    | { scene: Scene; version: number; value: { declared: DeclaredEffects; inspection: Inspection } }
    | undefined;

  /** A renderer for `device`; it makes its GPU objects on first use and after a context restore. */
  constructor(
    /** The device the renderer draws on. */
    readonly device: GLDevice,
    options: CoreRendererOptions = {},
  ) {
    this.resources = new RenderResources(device);
    this.shader = new StandardShader(this.resources);
    this.pool = new TargetPool(device);
    this.multiScene = new MultiSceneRenderer(this.resources, this.pool);
    this.requestedDepth = options.depthConvention;
    this.customTechniques = options.techniques ?? [];
    this.customShaders = options.shaders ?? [];
    this.modules = options.effects ?? [];
    const twice = this.modules.find((m, i) => this.modules.findIndex((other) => other.name === m.name) !== i);
    if (twice) throw new TypeError(`CoreRenderer: effects lists ${twice.name} twice; give each module once`);
    for (const module of this.modules) module.install(this.resources);
    this.missingModules = moduleEffects.filter((m) => !this.modules.some((given) => given.name === m.module));
    this.instancing = options.instancing ?? false;
    this.stateSorting = (options.stateSorting ?? false) || this.instancing;
    this.cullingMode =
      options.culling === false ? 'off' : options.culling === 'brute-force' ? 'brute-force' : 'hierarchy';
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
   * Renders `scene` as seen by `camera`. Does nothing while the context is lost.
   * Throws `InvalidValueError` naming the node and property, before drawing, when a
   * transform, light or the camera yields values beyond float32, and a
   * `PassPlanningError` naming both effects when declared effects cannot be combined.
   */
  render(scene: Scene, camera: Camera, options: RenderOptions = {}): void {
    const { device } = this;
    if (device.lost) return;
    const target = options.target ?? null;
    let { declared, inspection } = this.inspectScene(scene);
    // Motion blur poses the scene between sub-frames: each pose is inspected anew.
    let inspected = scene.deepVersion();
    const dynamicRendersBefore = this.resources.dynamicTextureRenders;
    let sceneEvaluations = 0;
    // A module may need another convention (the CSG library tests less-than on rasterised depth).
    const convention = declared.modules.some((m) => m.depthConvention === 'conventional')
      ? this.csgDepthConvention
      : this.depthConvention;
    this.pool.trim();
    this.resources.counters.drawCalls = 0;
    this.resources.counters.triangles = 0;
    device.state.changes = 0;

    let report: FrameReport | undefined;
    let outputNote = '';
    const renderScene = (into: RenderTarget | null, output: ColorOutput, viewCamera: Camera = camera) => {
      if (scene.deepVersion() !== inspected) {
        ({ declared, inspection } = this.inspectScene(scene));
        inspected = scene.deepVersion();
      }
      sceneEvaluations++;
      const width = into ? into.width : device.width;
      const height = into ? into.height : device.height;
      // The stencil the passes can use is the bound target's, which may have none.
      const stencilBits = into
        ? into.depthFormat && hasStencil(into.depthFormat)
          ? 8
          : 0
        : device.capabilities.stencilBits;
      const core: CoreDeclarations = declared;
      const evaluations = declared.modules
        .map((m) => m.evaluate({ camera: viewCamera, stencilBits, core }))
        .filter((e): e is EffectEvaluation => e !== null);
      const view = passView(
        viewCamera,
        convention,
        width,
        height,
        output,
        evaluations.some((e) => e.infiniteFar),
      );
      const shaders = new ShaderScheduler(this.shader, (attribute) => this.makeShader(attribute));
      const culling = this.frameCulling(inspection, view, evaluations);
      const services: FrameServices = {
        resources: this.resources,
        view,
        culling,
        shade: (item, pass, shading) => shaders.shade(item, pass.declaration.view ?? view, pass, shading),
        items: new DrawItemCollector(view, inspection),
        claimedLights: new Set(),
        shadowLookups: new Map(),
        mergedShadows: new Map(),
        reflections: new Map(),
        targets: this.pool,
        mirrorViews: [],
        reflectionPasses: [],
        frame: into,
        mergedShadowsOf: (item) => (services.mergedShadows.size > 0 ? this.mergedShadowsOf(item, services) : undefined),
        itemsFor: (other) => {
          let collector = collectors.get(other);
          if (!collector) collectors.set(other, (collector = new DrawItemCollector(other, inspection)));
          return collector;
        },
      };
      const collectors = new Map<PassView, DrawItemCollector>([[view, services.items]]);
      const sorter = this.stateSorting
        ? new OpaqueSorter(
            device.state,
            (item, pass, shading) => services.shade(item, pass, shading),
            this.instancing
              ? (items, pass, shading) => this.shader.evalInstanced(items, pass.declaration.view ?? view, shading)
              : undefined,
          )
        : undefined;
      const { gl } = device;
      gl.bindFramebuffer(gl.FRAMEBUFFER, into ? into.handle : null);
      device.state.push({ ...convention.state, viewport: [0, 0, width, height] });
      try {
        report = new TechniqueProcessor(
          this.techniques(declared, evaluations, services, scene, inspection, stencilBits),
        ).run({
          root: scene,
          engine: new Engine({ stateStack: device.state }),
          stencilBits,
          drawShape: (shape, engine, pass) => this.drawShape(services, evaluations, shape, engine, pass, sorter),
          ...(culling.enabled ? { cullerFor: (declaration, keep) => culling.forPass(declaration, keep) } : {}),
          endPass: (_pass, aborted) => {
            if (aborted) sorter?.discard();
            else sorter?.flush();
            shaders.endPass();
          },
          clearFrame: (stencil) => {
            gl.bindFramebuffer(gl.FRAMEBUFFER, into ? into.handle : null);
            // Premultiplied by alpha, like every colour the passes write.
            gl.clearColor(...premultipliedColor(scene.background, output));
            gl.clearDepth(convention.clearDepth);
            gl.clearStencil(0);
            gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | (stencil ? gl.STENCIL_BUFFER_BIT : 0));
          },
          clearStencil: (mask) => {
            device.state.push({ stencil: { writeMask: mask }, scissor: { enabled: false } });
            try {
              gl.clear(gl.STENCIL_BUFFER_BIT);
            } finally {
              device.state.pop();
            }
          },
          stateDepth: () => device.state.depth,
        });
      } finally {
        device.state.pop();
      }
    };

    let globalPasses: GlobalPassReport[] = [];
    // Depth peeling and alternatives copy the frame's depth into textures: not from a multisampled canvas.
    const copiesDepth =
      declared.alternatives.length > 0 ||
      declared.peeledByModule ||
      (declared.transparentShapes > 0 && scene.transparency.technique === 'depth-peeling');
    const evaluation: SceneEvaluation = {
      depthFormat: convention.depthFormat,
      convention,
      camera,
      scene,
      stamp: () => scene.deepVersion(),
      renderScene: (into, view) => renderScene(into, 'linear', view),
    };
    // Light passes add radiance, which is only right in linear light: not into sRGB values.
    const lightPasses = declared.modules.some((m) => m.lightPasses);
    if (target) {
      const format = target.colorTextures[0]?.format;
      // rgba32f blends only with EXT_float_blend; without it blended passes go through the frame target.
      const blends =
        lightPasses || declared.transparentShapes > 0 || declared.peeledByModule || declared.alternatives.length > 0;
      const blendable =
        !(format === 'rgba8' && lightPasses) && !(format === 'rgba32f' && blends && !device.capabilities.floatBlend);
      if ((scene.effects.length === 0 && blendable) || format === 'srgba8') {
        // A target that stores linear light gets it directly; a plain rgba8 one gets sRGB.
        const output: ColorOutput = format === 'rgba8' ? 'srgb' : 'linear';
        if (scene.effects.length === 0) renderScene(target, output);
        else globalPasses = this.multiScene.evaluate(scene.effects, { kind: 'target', target }, evaluation);
        outputNote = `draws into the target "${target.label}" (${format}, ${output === 'linear' ? 'linear light' : 'sRGB values'})`;
      } else {
        globalPasses = this.multiScene.evaluate(scene.effects, { kind: 'target', target }, evaluation);
        outputNote = `draws into an sRGB frame target, then into "${target.label}"`;
      }
    } else if (this.canvasMultisampled() && scene.effects.length === 0 && !lightPasses && !copiesDepth) {
      // WebGL2 cannot resolve our single-sample frame into an antialiased canvas without
      // losing its samples, so the scene is drawn into the canvas itself.
      renderScene(null, 'srgb');
      outputNote = 'draws into the multisampled canvas directly (its 24-bit depth; blending in sRGB values)';
    } else {
      const needs = frameTargetNeeds(declared, scene, lightPasses, copiesDepth, this.customTechniques.length > 0);
      if (needs.length === 0) {
        // Nothing blends or reads the frame: the frame target and its copy would be pure cost.
        renderScene(null, 'srgb');
        outputNote =
          'draws into the canvas directly (its 24-bit depth; sRGB encoded by the fragment shader): no declared effect needs the sRGB frame target';
      } else {
        const output: ChainOutput = { kind: 'canvas' };
        globalPasses = this.multiScene.evaluate(scene.effects, output, evaluation);
        outputNote = `draws into an sRGB frame target (${convention.depthFormat} depth), then copies it to the canvas, because ${needs.join('; ')}`;
        if (this.canvasMultisampled()) outputNote += ' (single-sampled)';
      }
    }
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, null);
    this.resources.endFrame();
    // A finished progressive accumulation shows its image without evaluating the scene.
    const frame: FrameReport = report ?? { passes: [], stencil: new Map() };
    this.finishStats(frame, globalPasses.length);
    this.stats.sceneEvaluations = sceneEvaluations;
    // Every frame with global effects goes through the chain; one without keeps no accumulation buffers.
    this.stats.accumulatedSamples = scene.effects.length > 0 ? this.multiScene.accumulatedSamples : 0;
    if (scene.effects.length === 0) this.multiScene.releaseAccumulators();
    this.stats.dynamicTextureRenders = this.resources.dynamicTextureRenders - dynamicRendersBefore;
    let text: string | undefined;
    // The modules' lines now: their declarations outlive this frame (the pre-inspection is cached), and a failed later frame must not rewrite this one's.
    const modules = declared.modules.map((m) => m.explain(camera));
    this.lastExplanation = () =>
      (text ??= this.describe(frame, globalPasses, declared, scene, convention, modules, outputNote));
  }

  /** The culling of one evaluation of the scene; shapes a module keeps (CSG primitives) are never culled (docs/culling.md). */
  private frameCulling(inspection: Inspection, view: PassView, evaluations: readonly EffectEvaluation[]): FrameCulling {
    this.cullingIndex.update(inspection, this.cullingMode);
    const keepers = evaluations.flatMap((e) => (e.neverCulled ? [e.neverCulled] : []));
    return new FrameCulling(
      this.cullingIndex,
      view,
      this.cullingMode,
      keepers.length > 0 ? (shape, engine) => keepers.some((keep) => keep(shape, engine)) : undefined,
    );
  }

  /**
   * Renders every shadow map and environment cube again on the next frame, although
   * nothing they show has changed as far as the renderer can tell: for a scene that
   * changes in ways it does not see (a texture's pixels edited in place, say), or to
   * time a frame that renders them, as a dynamic scene does.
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
  }

  // A context's canvas keeps its sample count; asking GL every frame would stall a browser.
  private canvasMultisampled(): boolean {
    if (this.multisampled?.epoch !== this.device.epoch) {
      const { gl } = this.device;
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      this.multisampled = { epoch: this.device.epoch, value: Number(gl.getParameter(gl.SAMPLES)) > 0 };
    }
    return this.multisampled.value;
  }

  /** The depth convention of frames with CSG (the CSG library's less-than on rasterised depth). */
  private get csgDepthConvention(): DepthConvention {
    if (this.csgConvention?.epoch !== this.device.epoch) {
      this.csgConvention = {
        epoch: this.device.epoch,
        value: depthConvention('conventional', this.device.capabilities),
      };
    }
    return this.csgConvention.value;
  }

  /** The techniques the declared effects need, and nothing else. */
  private techniques(
    declared: DeclaredEffects,
    evaluations: readonly EffectEvaluation[],
    services: FrameServices,
    scene: Scene,
    inspection: Inspection,
    stencilBits: number,
  ): Technique[] {
    const background = scene.background;
    const { stencilMirrors, textureMirrors, why } = splitMirrors(declared.mirrors, stencilBits);
    const slots: TechniqueSlots = {
      mainReads: [],
      beforeMain: [],
      afterMain: [],
      afterTransparency: [],
      reflected: stencilMirrors.length > 0 || textureMirrors.length > 0 || declared.reflectors.length > 0,
      peeled: null,
    };
    for (const evaluation of evaluations) evaluation.techniques(services, slots);
    const { mainReads } = slots;
    const mainWrites = stencilMirrors.length > 0 ? [mirrorStencil(stencilMirrors.length)] : [];
    for (const [i, r] of declared.reflectors.entries()) mainReads.push(environmentTexture(r, i));
    for (const [i, m] of textureMirrors.entries()) mainReads.push(mirrorTexture(m, i));
    const techniques: Technique[] = [...slots.beforeMain, new MainTechnique(mainReads, mainWrites), ...slots.afterMain];
    if (stencilMirrors.length > 0) techniques.push(new StencilMirrorTechnique(services, stencilMirrors, background));
    if (textureMirrors.length > 0)
      techniques.push(new TextureMirrorTechnique(services, textureMirrors, background, why));
    if (declared.reflectors.length > 0)
      techniques.push(new EnvironmentMirrorTechnique(services, declared.reflectors, scene, inspection, background));
    // Before alternatives and transparency: the lines belong to the opaque image, which they blend over.
    if (declared.edgeEnhancedShapes > 0)
      techniques.push(new EdgeEnhancementTechnique(services, declared.edgeEnhancements, declared.edgeEnhancedShapes));
    if (declared.alternatives.length > 0)
      techniques.push(new AlternativeTechnique(services, declared.alternatives, stencilBits));
    if (slots.peeled) {
      // Transparent CSG exists per pixel only, so the whole frame's transparency is peeled with it (§7.5).
      techniques.push(
        new DepthPeelingTechnique(services, declared.transparentShapes, scene.transparency, scene, slots.peeled),
      );
    } else if (declared.transparentShapes > 0) {
      techniques.push(
        scene.transparency.technique === 'depth-peeling'
          ? new DepthPeelingTechnique(services, declared.transparentShapes, scene.transparency, scene)
          : new TransparencyTechnique(services, declared.transparentShapes),
      );
    }
    techniques.push(...slots.afterTransparency);
    // The glow goes under the outline, the strokes over both.
    if (declared.haloShapes > 0)
      techniques.push(new HaloTechnique(services, this.resources.outlines, this.resources.edges, declared.haloShapes));
    if (declared.highlightedShapes > 0)
      techniques.push(new SilhouetteTechnique(services, this.resources.outlines, declared.highlightedShapes));
    if (declared.edgeShapes > 0)
      techniques.push(new TextureEdgesTechnique(services, this.resources.edges, declared.edgeShapes));
    for (const make of this.customTechniques) {
      const technique = make(services);
      if (technique) techniques.push(technique);
    }
    return techniques;
  }

  /** The local technique of a surface-shading attribute (§6.4), or null for the standard one. */
  private makeShader(attribute: Attribute): Shader | null {
    for (const make of this.customShaders) {
      const shader = make(attribute, this.resources);
      if (shader) return shader;
    }
    if (attribute instanceof Bumpmap) return new BumpShader(this.resources, attribute);
    return makeNprShader(attribute, this.resources);
  }

  /** The default drawing of a shape in a pass: its local technique for shading passes. */
  private drawShape(
    services: FrameServices,
    evaluations: readonly EffectEvaluation[],
    shape: Shape,
    engine: Engine,
    pass: ActivePass,
    sorter?: OpaqueSorter,
  ): void {
    const passView = pass.declaration.view;
    const item = (passView ? services.itemsFor(passView) : services.items).collect(shape, engine);
    const colorWrite = (pass.declaration.writes ?? []).find((w) => w.kind === 'color');
    const opaque = colorWrite?.kind !== 'color' || colorModeOrder[colorWrite.mode] <= colorModeOrder.add;
    const reflection =
      services.reflections.size > 0 ? this.reflectionOf(item, services, passView !== undefined) : undefined;
    if (pass.type === 'full-shading') {
      const merged = services.mergedShadows.size > 0 ? this.mergedShadowsOf(item, services) : undefined;
      // Light passes add claimed lights in the camera's view only: a pass with a view of its own (a reflection) keeps them.
      const excludedLights = passView ? undefined : services.claimedLights;
      const shading = {
        opaque,
        ...(excludedLights ? { excludedLights } : {}),
        ...(merged ? { shadowedLights: merged } : {}),
        ...(reflection ? { reflection } : {}),
      };
      if (sorter?.accepts(item, pass, shading)) sorter.add(item, pass, shading);
      else services.shade(item, pass, shading);
    } else if (pass.type === 'single-light' && pass.declaration.light) {
      const light = pass.declaration.light;
      const shadow = item.shadowedBy.includes(light) ? services.shadowLookups.get(light) : undefined;
      let extra: Partial<ShadingOptions> = {};
      for (const evaluation of evaluations)
        extra = { ...extra, ...evaluation.singleLightShading(item, shape, engine, pass, passView ?? services.view) };
      services.shade(item, pass, {
        opaque,
        singleLight: light,
        ...(shadow ? { shadow } : {}),
        ...(reflection ? { reflection } : {}),
        ...extra,
      });
    } else {
      throw new TypeError(
        `${pass.owner.label}: pass "${pass.name}" is ${pass.type}, which the StandardShader does not draw; the technique must draw it in render()`,
      );
    }
  }

  /**
   * The reflection texture of `item` when it is a mirror drawn that way. A texture
   * mirror's image is aligned with the camera's screen, so other views (a reflection,
   * a cube face) show it as a plain surface.
   */
  private reflectionOf(item: DrawItem, services: FrameServices, otherView: boolean): ReflectionLookup | undefined {
    const candidates = services.reflections.get(item.shape);
    if (!candidates) return undefined;
    const found = candidates.find((c) =>
      isPlacedAt({ shape: item.shape, worldMatrix: c.worldMatrix }, item.shape, item.worldMatrix),
    )?.lookup;
    return found && (found.kind === 'cube' || !otherView) ? found : undefined;
  }

  /** The merged shadow maps of the lights whose shadow `item` receives, or undefined for none. */
  private mergedShadowsOf(item: DrawItem, services: FrameServices): Map<Light, ShadowMapLookup> | undefined {
    let result: Map<Light, ShadowMapLookup> | undefined;
    for (const light of item.shadowedBy) {
      const lookup = services.mergedShadows.get(light);
      if (lookup) (result ??= new Map()).set(light, lookup);
    }
    return result;
  }

  /**
   * The pre-inspection (§6.3.1), in one traversal: world matrices, lights and bounds;
   * which declared effects occur; and a check of every transform, so an overflow is
   * blamed on the node that causes it.
   */
  private inspectScene(scene: Scene): { declared: DeclaredEffects; inspection: Inspection } {
    const version = scene.deepVersion();
    if (this.lastInspection?.scene === scene && this.lastInspection.version === version)
      return this.lastInspection.value;
    const declared: DeclaredEffects = {
      transparentShapes: 0,
      alternatives: [],
      highlightedShapes: 0,
      nprShapes: new Map(),
      edgeEnhancements: [],
      edgeEnhancedShapes: 0,
      edgeEnhancedGlass: 0,
      haloShapes: 0,
      edgeShapes: 0,
      bumpedShapes: 0,
      overriddenShadings: { count: 0 },
      mirrors: [],
      ignoredMirrors: [],
      reflectors: [],
      modules: this.modules.map((m) => m.inspect()),
      transparency: scene.transparency.technique,
      peeledByModule: false,
    };
    const alternatives = new AlternativeDeclarations();
    const inspection = inspect(scene, {
      leave: (node, e) => {
        if (node instanceof Transform && !fitsFloat32(e.worldMatrix)) {
          throw new InvalidValueError(
            node.label(),
            'matrix',
            `makes the world transform reach ${largestMagnitude(e.worldMatrix)}, beyond float32 (±3.4e38); nothing after it can be drawn`,
          );
        }
      },
      shape: (shape, e) => {
        const material = e.mono('material')?.attribute as Material | undefined;
        const alternative = e.mono('alternative')?.attribute;
        // Every module sees the shape; one that draws it its own way (CSG) keeps it out of the core's effects.
        const claimed = declared.modules.map((module) => module.shape(shape, e)).includes(true);
        if (alternative instanceof Alternative) alternatives.collect(alternative);
        else if (material && material.alpha < 1 && !claimed) declared.transparentShapes++;
        if (e.mono('silhouette')) declared.highlightedShapes++;
        const shading = e.mono('surface-shader')?.attribute;
        const npr = nprShaderName(shading);
        if (npr) declared.nprShapes.set(npr, (declared.nprShapes.get(npr) ?? 0) + 1);
        if (shading instanceof EdgeEnhancement) {
          declared.edgeEnhancedShapes++;
          if (material && material.alpha < 1 && !(alternative instanceof Alternative)) declared.edgeEnhancedGlass++;
          if (!declared.edgeEnhancements.includes(shading)) declared.edgeEnhancements.push(shading);
        }
        if (e.mono('halo')) declared.haloShapes++;
        if (e.mono('texture-edges')) declared.edgeShapes++;
        for (const { module, what, find } of this.missingModules) {
          const declaration = find(e);
          if (declaration) throw new MissingEffectModuleError(`${declaration} (for ${shape.label()})`, module, what);
        }
        const shadings = e.monoStack('surface-shader');
        if (shadings.length > 1) {
          declared.overriddenShadings.count++;
          declared.overriddenShadings.example ??= {
            shape,
            inner: shadings[shadings.length - 1]!.attribute,
            outer: shadings[shadings.length - 2]!.attribute,
          };
        }
        const bumpmap = shading instanceof Bumpmap ? shading : undefined;
        if (bumpmap && !shape.geometry.uvs) {
          throw new InvalidValueError(
            shape.label(),
            'geometry',
            `is under ${bumpmap.label()}, which needs texture coordinates to place its normal map; give the mesh uvs`,
          );
        }
        if (bumpmap) declared.bumpedShapes++;
        const mirror = e.mono('mirror')?.attribute;
        const worldMatrix = () => Float64Array.from(e.worldMatrix) as unknown as mat4;
        if (mirror instanceof EnvironmentMirror)
          declared.reflectors.push({ attribute: mirror, shape, worldMatrix: worldMatrix() });
        else if (mirror instanceof PlanarMirror) {
          if (shape.geometry instanceof Facet)
            declared.mirrors.push({
              attribute: mirror,
              shape,
              worldMatrix: worldMatrix(),
              ...(bumpmap ? { bumpmap } : {}),
            });
          else declared.ignoredMirrors.push(shape);
        }
      },
    });
    declared.alternatives = alternatives.list;
    for (const module of declared.modules) module.finish(inspection, declared);
    declared.peeledByModule = declared.modules.some((m) => m.peelsTransparency);
    this.lastInspection = { scene, version, value: { declared, inspection } };
    return { declared, inspection };
  }

  private finishStats(report: FrameReport, globalPasses: number): void {
    const { device, resources, stats } = this;
    stats.passes = report.passes.length;
    stats.globalPasses = globalPasses;
    stats.drawCalls = resources.counters.drawCalls;
    stats.triangles = resources.counters.triangles;
    stats.stateChanges = device.state.changes;
    stats.programs = resources.programs.size;
    stats.textures = device.resources.count('texture');
    stats.renderTargets = device.resources.count('framebuffer');
    stats.gpuBytes = device.resources.byteSize();
    stats.culledShapes = report.passes.reduce((n, p) => n + p.shapesCulled, 0);
  }

  private describe(
    report: FrameReport,
    globalPasses: readonly GlobalPassReport[],
    declared: DeclaredEffects,
    scene: Scene,
    convention: DepthConvention,
    modules: readonly EffectExplanation[],
    outputNote: string,
  ): string {
    const omissions: OmissionNote[] = [];
    const peeling = scene.transparency.technique === 'depth-peeling' || declared.peeledByModule;
    if (declared.transparentShapes === 0 && !declared.peeledByModule)
      omissions.push({
        what: peeling ? 'DepthPeelingTechnique' : 'TransparencyTechnique',
        why: 'no shape has material alpha < 1',
      });
    if (declared.alternatives.length === 0)
      omissions.push({ what: 'AlternativeTechnique', why: 'no shape is under an Alternative' });
    if (declared.highlightedShapes === 0)
      omissions.push({ what: 'SilhouetteTechnique', why: 'no shape is under a Silhouette' });
    if (declared.edgeEnhancedShapes === 0)
      omissions.push({ what: 'EdgeEnhancementTechnique', why: 'no shape is under an EdgeEnhancement' });
    if (declared.haloShapes === 0) omissions.push({ what: 'HaloTechnique', why: 'no shape is under a Halo' });
    if (declared.edgeShapes === 0)
      omissions.push({ what: 'TextureEdgesTechnique', why: 'no shape is under TextureEdges' });
    if (scene.effects.length === 0) omissions.push({ what: 'global effects', why: 'the scene declares none' });
    for (const m of modules) omissions.push(...m.omissions);
    for (const { module } of this.missingModules)
      omissions.push({ what: module, why: 'this renderer was made without that effect module' });
    if (declared.mirrors.length === 0)
      omissions.push({ what: 'StencilMirrorTechnique', why: 'no facet shape is under a PlanarMirror' });
    for (const shape of declared.ignoredMirrors)
      omissions.push({
        what: `the mirror ${shape.label()}`,
        why: 'a PlanarMirror reflects only on Facet geometry (one plane); this shape is drawn as a surface',
      });
    const header = [`depth: ${convention.describe()}`, `frame: ${outputNote}`, ...modules.flatMap((m) => m.header)];
    if (declared.nprShapes.size > 0) {
      const drawn = [...declared.nprShapes].map(
        ([shader, n]) => `${shader} draws ${n} shape instance${n === 1 ? '' : 's'}`,
      );
      header.push(
        `note: ${drawn.join(', ')}; NPR shading ignores shadows (§3.8.1): lit by every light in the main pass, no part in light passes`,
      );
    }
    header.push(...modules.flatMap((m) => m.notes));
    const reflected = declared.mirrors.length > 0 || declared.reflectors.length > 0;
    const cameraOnly = [
      peeling && declared.transparentShapes > 0 ? 'peeled glass' : '',
      declared.alternatives.length > 0 ? 'alternatives' : '',
    ].filter(Boolean);
    if (reflected && cameraOnly.length > 0) {
      header.push(
        `note: ${cameraOnly.join(' and ')} ${cameraOnly.join() === 'peeled glass' ? 'is' : 'are'} drawn in the camera's view only, not in reflections (sorted transparency is reflected)`,
      );
    }
    if (declared.edgeEnhancedGlass > 0) {
      header.push(
        `note: EdgeEnhancement draws no lines on ${declared.edgeEnhancedGlass} transparent shape instance${declared.edgeEnhancedGlass === 1 ? '' : 's'}: its lines belong to the opaque image, which transparency blends over`,
      );
    }
    const { count: overridden, example } = declared.overriddenShadings;
    if (example) {
      header.push(
        `note: one surface shading per shape (§3.8.1): ${overridden} shape instance${overridden === 1 ? ' is' : 's are'} under several, and the innermost draws ${overridden === 1 ? 'it' : 'them'} (${example.shape.label()}: ${example.inner.label()}; ${example.outer.label()} further out does not apply)`,
      );
    }
    if (declared.bumpedShapes > 0) {
      header.push(
        `note: BumpShader for Bumpmap draws ${declared.bumpedShapes} shape instance${declared.bumpedShapes === 1 ? '' : 's'} with bumped normals in every shading pass: all lights, their shadows, reflections`,
      );
    }
    const text = explainFrame(report, omissions, header);
    const global = globalPasses.map(
      (g, i) => `G${i + 1}. ${g.name} by ${g.effect}: reads ${g.reads}; writes ${g.writes}`,
    );
    return [text, ...global].join('\n');
  }
}

/**
 * Renders scenes on one device with every effect: the core's and the shadow and CSG
 * modules. Bundles that need neither can use `CoreRenderer` and leave their code out.
 */
export class Renderer extends CoreRenderer {
  /** A renderer for `device`; it makes its GPU objects on first use and after a context restore. */
  constructor(device: GLDevice, options: RendererOptions = {}) {
    const { mergeShadowLookups, ...core } = options;
    super(device, {
      ...core,
      effects: [shadowEffectsWith({ mergeShadowLookups: mergeShadowLookups ?? true }), csgEffects],
    });
  }
}
