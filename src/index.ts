/**
 * effectgraph: a WebGL2 scene graph in which rendering effects are declared as
 * attributes and evaluated by cooperating multipass techniques. This entry point
 * is browser-safe; `effectgraph/node` adds headless rendering under Node.
 */
export * from './scene/index.js';
export { Engine, type ActiveAttribute, type EngineOptions, type TraversalVisitor } from './techniques/engine.js';
export { inspect, type Inspection } from './techniques/inspection.js';
export {
  CoreRenderer, Renderer, type CoreRendererOptions, type RenderOptions, type RenderStats, type RendererOptions, type ShaderFactory, type TechniqueFactory,
} from './techniques/renderer.js';
export {
  MissingEffectModuleError, type CoreDeclarations, type EffectDeclarations, type EffectEvaluation, type EffectExplanation, type EffectModule,
  type EffectModuleName, type EvaluationContext, type TechniqueSlots,
} from './techniques/effect-module.js';
export { shadowEffects, shadowEffectsWith, type ShadowEffectsOptions } from './techniques/shadow-effects.js';
export { csgEffects } from './techniques/csg-effects.js';
export type { FrameServices } from './techniques/frame-services.js';
export type { PassView, ColorOutput } from './techniques/pass-view.js';
export { OffsetCamera, type CameraOffset } from './techniques/offset-camera.js';
export { StandardShader } from './techniques/standard-shader.js';
export { Shader } from './techniques/shader.js';
export type { ShadingOptions } from './techniques/shading-options.js';
export { ToonShader } from './techniques/toon-shader.js';
export { BumpShader } from './techniques/bump-shader.js';
export { CSGTechnique, type CSGFrameSummary } from './techniques/csg-technique.js';
export type { PeeledSolids } from './techniques/depth-peeling-technique.js';
export type { SurfaceNormalMap } from './techniques/standard-shader.js';
export { NprShader } from './techniques/npr-shader.js';
export { EdgeEnhancementShader } from './techniques/edge-enhancement-shader.js';
export { GoochShader } from './techniques/gooch-shader.js';
export { HatchingShader } from './techniques/hatching-shader.js';
export { EdgeEnhancementTechnique } from './techniques/edge-enhancement-technique.js';
export type { DrawItemCollector } from './techniques/draw-item.js';
export type { RenderResources, FrameCounters, ModuleCache, ModuleCaches } from './techniques/render-resources.js';
export type { DrawItem } from './techniques/draw-item.js';
export { Technique, type ActivePass, type TechniqueFrame } from './techniques/technique.js';
export { TechniqueProcessor, type FrameReport, type PassReport, type ProcessorTarget } from './techniques/technique-processor.js';
/** Resource declarations for passes: `passResources.texture('shadow:sun')`, `passResources.color('add')`, … */
export * as passResources from './techniques/pass-declaration.js';
export type { ColorMode, PassCulling, PassDeclaration, PassResource, PassType } from './techniques/pass-declaration.js';
export {
  MissingResourceError, PassCycleError, PassPlanningError, StencilBudgetError, planPasses, type PassOwner,
  type PassPlan, type PassRequest, type StencilAllocation,
} from './techniques/pass-planner.js';
export {
  chooseDepthConvention, depthConvention, depthConventionNames, supportsDepthConvention,
  type DepthConvention, type DepthConventionName, type FragmentDepth,
} from './techniques/depth-convention.js';
export { IdPass, IdPassError, renderIdBuffer, type IdBuffer, type IdPassOptions } from './techniques/id-pass.js';
export {
  Picker, PickQueryError, type PickOptions, type PickQuery, type PickResult, type RayPickQuery, type ScreenPickQuery,
} from './techniques/picking.js';
export { GLDevice, assertWebGL2, type ContextHost } from './gl/device.js';
export { createBrowserDevice, type BrowserDeviceOptions } from './gl/browser-context.js';
export type { Capabilities } from './gl/capabilities.js';
export {
  defaultRenderState, mergeRenderState, RenderStateStackError,
  type BlendEquation, type BlendFactor, type ClipDepth, type CompareFunc, type RenderState, type RenderStateChange,
  type RenderStateStack, type StencilFunc, type StencilOp, type StencilOps,
} from './gl/render-state.js';
export { StateCache } from './gl/state-cache.js';
export { GpuResource, ResourceRegistry, type ResourceKind, type ResourceOwner } from './gl/resources.js';
export { GpuBuffer } from './gl/buffer.js';
export { GpuRenderbuffer, type RenderbufferFormat } from './gl/renderbuffer.js';
export { GpuTexture, type TextureFormat, type TextureOptions as GpuTextureOptions } from './gl/texture.js';
export { RenderTarget, hasStencil, type DepthFormat, type RenderTargetOptions } from './gl/framebuffer.js';
export { GpuProgram, AttributeLocation, type UniformValue } from './gl/program.js';
export { GpuVertexArray } from './gl/vertex-array.js';
export {
  ContextLostError, DisposedResourceError, FramebufferIncompleteError, GLError, ShaderCompileError, WebGL2UnavailableError,
} from './gl/errors.js';
export { chunkOfLine, composeProgram, type ChunkLines, type ComposedProgram, type ShaderChunk, type StageSource } from './shaders/composer.js';
export type { ChangeListener } from './scene/change-tracking.js';
export type { MirrorInstance } from './techniques/stencil-mirror-technique.js';
export type { EnvironmentReflector, ReflectionLookup } from './techniques/environment-mirror-technique.js';
export type { ViewLight, ViewLightBase } from './techniques/light-uniforms.js';
export type { OmissionNote } from './techniques/explain.js';
export type { ShadowMapLookup } from './techniques/shadow-lookup.js';
export type { ShadowChunks } from './shaders/standard-program.js';
export type { CasterSolids } from './techniques/caster-solids.js';
export type { MirrorView } from './techniques/frame-services.js';
export type { TargetPool } from './techniques/multi-scene-renderer.js';
export type { LightInstance, ShapeInstance } from './techniques/inspection.js';
