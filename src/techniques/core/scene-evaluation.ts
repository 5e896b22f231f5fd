/**
 * One evaluation of the scene: the effect modules' techniques for this camera
 * and target, the frame services they share, and the TechniqueProcessor that plans and
 * runs their passes. The renderer runs it once per frame, or once per sub-frame and eye
 * of the global effects.
 */
import type { RenderTarget } from '../../gl/framebuffer.js';
import { hasStencil } from '../../gl/framebuffer.js';
import type { Attribute } from '../../scene/attribute.js';
import type { Camera } from '../../scene/camera.js';
import type { Scene } from '../../scene/scene.js';
import { type CullingIndex, type CullingMode, FrameCulling } from '../culling/pass-culling.js';
import type { TargetPool } from '../global/multi-scene-renderer.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { Shader } from '../shading/shader.js';
import { ShaderScheduler } from '../shading/shader-scheduler.js';
import type { StandardShader } from '../shading/standard-shader.js';
import type { DepthConvention } from './depth-convention.js';
import { DrawItemCollector } from './draw-item.js';
import type { EffectEvaluation, EffectModule, TechniqueSlots } from './effect-module.js';
import { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import type { Light } from '../../scene/light.js';
import type { Inspection } from './inspection.js';
import { MainTechnique } from './main-technique.js';
import { type ColorOutput, type PassView, passView, premultipliedColor } from './pass-view.js';
import type { ShaderFactory, TechniqueFactory } from './renderer-options.js';
import type { FrameDeclarations } from './scene-inspection.js';
import { type DrawLists, drawRecordedShape, drawShape, mergedShadowsOf, writesOpaque } from './shape-drawing.js';
import type { ActivePass } from './technique.js';
import { OpaqueSorter } from './state-sorting.js';
import type { Technique } from './technique.js';
import { type FrameReport, TechniqueProcessor, type TraversalRecorder } from './technique-processor.js';

/** What a renderer evaluates scenes with. */
export interface EvaluatorSetup {
  /** The renderer's GPU caches. */
  readonly resources: RenderResources;
  /** The local technique of shapes without a surface shading. */
  readonly shader: StandardShader;
  /** Render targets lent for a frame. */
  readonly pool: TargetPool;
  /** The effect modules, those that claim shapes first. */
  readonly modules: readonly EffectModule[];
  /** The application's own techniques. */
  readonly techniques: readonly TechniqueFactory[];
  /** The application's own local techniques. */
  readonly shaders: readonly ShaderFactory[];
  /** Sort the main pass's opaque shapes by state. */
  readonly stateSorting: boolean;
  /** Draw runs of sorted shapes instanced. */
  readonly instancing: boolean;
  /** The renderer's culling index, updated per evaluation. */
  readonly cullingIndex: CullingIndex;
  /** How passes cull. */
  readonly cullingMode: CullingMode;
  /** The renderer's recorded traversal of its scene. */
  readonly traversals: TraversalRecorder;
  /** The renderer's recorded draw lists of replayed passes. */
  readonly drawLists: DrawLists;
}

/** Evaluates scenes for one renderer. */
export class SceneEvaluator {
  /** Lights whose map did not fit a reflection's or glass's texture units since `clear()`: lit unshadowed there. */
  readonly unshadowedInViews = new Set<Light>();

  constructor(private readonly setup: EvaluatorSetup) {}

  /** One evaluation of the scene into `into` (null: the canvas), as seen by `camera`. */
  evaluate(
    scene: Scene,
    declared: FrameDeclarations,
    inspection: Inspection,
    into: RenderTarget | null,
    output: ColorOutput,
    camera: Camera,
    convention: DepthConvention,
  ): FrameReport {
    const { device } = this.setup.resources;
    const width = into ? into.width : device.width;
    const height = into ? into.height : device.height;
    // The stencil the passes can use is the bound target's, which may have none.
    const stencilBits = into
      ? into.depthFormat && hasStencil(into.depthFormat)
        ? 8
        : 0
      : device.capabilities.stencilBits;
    const context = { camera, stencilBits, facts: declared.facts, scene, inspection };
    const evaluations = declared.modules
      .map((m) => m.evaluate(context))
      .filter((e): e is EffectEvaluation => e !== null);
    const view = passView(
      camera,
      convention,
      width,
      height,
      output,
      evaluations.some((e) => e.infiniteFar),
    );
    const shaders = new ShaderScheduler(this.setup.shader, (attribute) => this.makeShader(attribute));
    const culling = this.frameCulling(inspection, view, evaluations);
    const collectors = new Map<PassView, DrawItemCollector>();
    const services: FrameServices = {
      resources: this.setup.resources,
      view,
      culling,
      shade: (item, pass, shading) => shaders.shade(item, pass.declaration.view ?? view, pass, shading),
      shadesWithStandardProgram: (item, pass) => shaders.shadesInOnePassWithStandardProgram(item, pass),
      items: new DrawItemCollector(view, inspection),
      claimedLights: new Set(),
      claimedLightsIn: new Map(),
      passesShadingClaimedLights: new Set(),
      shadowLookups: new Map(),
      mergedShadows: new Map(),
      reflections: new Map(),
      targets: this.setup.pool,
      mirrorViews: [],
      textureMirrorViews: [],
      reflectionPasses: [],
      reflectionReads: [],
      plainMirrorPasses: new Set(),
      frame: into,
      mergedShadowsOf: (item, claimedLightsExcluded = false) =>
        mergedShadowsOf(item, services, claimedLightsExcluded, this.unshadowedInViews),
      itemsFor: (other) => {
        let collector = collectors.get(other);
        if (!collector) collectors.set(other, (collector = new DrawItemCollector(other, inspection)));
        return collector;
      },
    };
    collectors.set(view, services.items);
    const sorter = this.setup.stateSorting
      ? new OpaqueSorter(
          device.state,
          (item, pass, shading) => services.shade(item, pass, shading),
          this.setup.instancing
            ? (items, pass, shading) => this.setup.shader.evalInstanced(items, pass.declaration.view ?? view, shading)
            : undefined,
        )
      : undefined;
    const { drawLists, traversals, resources } = this.setup;
    drawLists.beginEvaluation();
    // A pass draws from a list only where each draw is the standard shader's with the instance's own state.
    const listable = (pass: ActivePass): boolean =>
      !sorter &&
      pass.type === 'full-shading' &&
      pass.declaration.view === undefined &&
      services.reflections.size === 0 &&
      services.claimedLights.size === 0 &&
      services.claimedLightsIn.size === 0 &&
      services.mergedShadows.size === 0;
    const recording = { resources, recorder: this.setup.shader };
    let replayedPass: ActivePass | undefined;
    const { gl } = device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, into ? into.handle : null);
    device.state.push({ ...convention.state, viewport: [0, 0, width, height] });
    try {
      return new TechniqueProcessor(this.techniques(evaluations, services, declared)).run({
        root: scene,
        engine: new Engine({ stateStack: device.state }),
        stencilBits,
        drawShape: (shape, engine, pass) => drawShape(services, evaluations, shape, engine, pass, sorter),
        traversals: {
          recorder: traversals,
          drawInstance: (instance, pass) => drawRecordedShape(services, instance, pass, sorter),
          replay: (instances, pass, cull) => {
            replayedPass = pass;
            return drawLists.replay(
              pass.name,
              instances,
              view,
              writesOpaque(pass.declaration),
              listable(pass) ? recording : null,
              cull,
              (instance) => drawRecordedShape(services, instance, pass, sorter),
            );
          },
        },
        ...(culling.enabled ? { cullerFor: (declaration, keep) => culling.forPass(declaration, keep) } : {}),
        endPass: (pass, aborted) => {
          if (aborted) sorter?.discard();
          else sorter?.flush();
          if (pass !== replayedPass && pass.type === 'full-shading' && pass.declaration.view === undefined)
            drawLists.noteTraversed(
              pass.name,
              view,
              writesOpaque(pass.declaration),
              device,
              traversals.instances(scene),
            );
          shaders.endPass();
          // Mesh draws leave their VAO bound; the techniques finishing the pass find none.
          gl.bindVertexArray(null);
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
  }

  /**
   * The techniques the declared effects need, and nothing else, in the phases of frame
   * composition; the planner orders their passes by what they read and write.
   */
  private techniques(
    evaluations: readonly EffectEvaluation[],
    services: FrameServices,
    declared: FrameDeclarations,
  ): Technique[] {
    const { mirrors, reflectors } = declared.facts;
    const slots: TechniqueSlots = {
      mainReads: [],
      mainWrites: [],
      beforeMain: [],
      afterMain: [],
      overOpaque: [],
      transparent: [],
      afterTransparency: [],
      overlay: [],
      reflected: mirrors.length > 0 || reflectors.length > 0 || evaluations.some((e) => e.rendersReflectedViews),
      peeled: null,
      peeledOverlays: [],
    };
    for (const evaluation of evaluations) evaluation.techniques(services, slots);
    const custom = this.setup.techniques.map((make) => make(services)).filter((t): t is Technique => t !== null);
    return [
      ...slots.beforeMain,
      new MainTechnique(slots.mainReads, slots.mainWrites),
      ...slots.afterMain,
      ...slots.overOpaque,
      ...slots.transparent,
      ...slots.afterTransparency,
      ...slots.overlay,
      ...custom,
    ];
  }

  /** The local technique of a surface-shading attribute: the user's first, then the modules'; null for the standard one. */
  private makeShader(attribute: Attribute): Shader | null {
    for (const make of this.setup.shaders) {
      const shader = make(attribute, this.setup.resources);
      if (shader) return shader;
    }
    for (const module of this.setup.modules) {
      const shader = module.shader?.(attribute, this.setup.resources);
      if (shader) return shader;
    }
    return null;
  }

  /** The culling of one evaluation of the scene; shapes a module keeps (CSG primitives) are never culled (docs/culling.md). */
  private frameCulling(inspection: Inspection, view: PassView, evaluations: readonly EffectEvaluation[]): FrameCulling {
    this.setup.cullingIndex.update(inspection, this.setup.cullingMode);
    const keepers = evaluations.flatMap((e) => (e.neverCulled ? [e.neverCulled] : []));
    return new FrameCulling(
      this.setup.cullingIndex,
      view,
      this.setup.cullingMode,
      keepers.length > 0 ? (shape, engine) => keepers.some((keep) => keep(shape, engine)) : undefined,
    );
  }
}
