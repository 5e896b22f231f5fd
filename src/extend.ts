/**
 * effectgraph/extend: the API for writing techniques, shaders and effect modules of
 * one's own (see docs/extending.md) — the evaluation context, pass declarations, frame
 * services, the shader classes, GLSL composition and the base classes of the scene's
 * nodes and attributes. Applications that only declare effects need none of it.
 */
export { type ContextHost, GLDevice } from './gl/device.js';
export type { DepthFormat, RenderTargetOptions } from './gl/framebuffer.js';
export { GpuProgram, type UniformValue } from './gl/program.js';
export type {
  BlendEquation,
  BlendFactor,
  ClipDepth,
  CompareFunc,
  RenderState,
  RenderStateChange,
  RenderStateStack,
  StencilFunc,
  StencilOp,
  StencilOps,
} from './gl/render-state.js';
export type { RenderbufferFormat } from './gl/renderbuffer.js';
export type { ResourceKind, ResourceOwner } from './gl/resources.js';
export { GpuTexture, type TextureOptions as GpuTextureOptions, type TextureFormat } from './gl/texture.js';
export { AccumulationEffect, MAX_SAMPLES } from './scene/accumulation-effects.js';
export { Attribute, type AttributeCategory, type AttributeMultiplicity } from './scene/attribute.js';
export { Camera } from './scene/camera.js';
export type { CSGLiteral, CSGProduct } from './scene/csg-normal-form.js';
export { CSGOperation, type CSGOperator } from './scene/csg.js';
export { type PosedVertices, posedMesh, poseVertices } from './scene/deformation.js';
export { BeaconError } from './scene/errors.js';
export { GlobalEffect } from './scene/global-effects.js';
export { Light, PlacedLight } from './scene/light.js';
export { Mirror } from './scene/mirror.js';
export { SceneNode } from './scene/node.js';
export { defaultShadowSettings, shadowTechniqueNames } from './scene/shadow-settings.js';
export { ShadowRole } from './scene/shadow.js';
export { SurfaceShading } from './scene/surface-shading.js';
export {
  MAX_PEEL_LAYERS,
  defaultTransparencySettings,
  transparencyTechniqueNames,
} from './scene/transparency-settings.js';
export type { ShadowChunks } from './shaders/chunks/shadowed-lights.js';
export {
  type ChunkLines,
  type ComposedProgram,
  type ShaderChunk,
  type StageSource,
  composeProgram,
} from './shaders/composer.js';
export {
  type DepthConvention,
  type DepthConventionName,
  type FragmentDepth,
  chooseDepthConvention,
  depthConvention,
  depthConventionNames,
  supportsDepthConvention,
} from './techniques/core/depth-convention.js';
export { type DrawItem, DrawItemCollector } from './techniques/core/draw-item.js';
export type {
  SceneDeclarations,
  EffectDeclarations,
  EffectEvaluation,
  EffectExplanation,
  EvaluationContext,
  TechniqueSlots,
} from './techniques/core/effect-module.js';
export { type ActiveAttribute, Engine, type EngineOptions, type TraversalVisitor } from './techniques/core/engine.js';
export type { OmissionNote } from './techniques/core/explain.js';
export type { FrameServices, MirrorView } from './techniques/core/frame-services.js';
export { Inspection, type LightInstance, type ShapeInstance, inspect } from './techniques/core/inspection.js';
export * as passResources from './techniques/core/pass-declaration.js';
export type {
  ColorMode,
  PassCulling,
  PassDeclaration,
  PassResource,
  PassType,
} from './techniques/core/pass-declaration.js';
export {
  MissingResourceError,
  PassCycleError,
  StencilBudgetError,
  type PassOwner,
  type PassPlan,
  type PassRequest,
  type StencilAllocation,
} from './techniques/core/pass-planner.js';
export type { ColorOutput, PassView } from './techniques/core/pass-view.js';
export {
  type FrameCounters,
  type ModuleCache,
  type ModuleCaches,
  RenderResources,
} from './techniques/resources/render-resources.js';
export type { ShaderFactory, TechniqueFactory } from './techniques/core/renderer-options.js';
export type { FrameReport, PassReport, ProcessorTarget } from './techniques/core/technique-processor.js';
export { type ActivePass, Technique, type TechniqueFrame } from './techniques/core/technique.js';
export type { CSGFrameSummary } from './techniques/csg/technique.js';
export { TargetPool } from './techniques/global/multi-scene-renderer.js';
export { type CameraOffset, OffsetCamera } from './techniques/global/offset-camera.js';
export type { EnvironmentReflector } from './techniques/mirrors/environment-technique.js';
export type { ReflectionLookup } from './techniques/mirrors/reflection-lookup.js';
export type { MirrorInstance } from './techniques/mirrors/stencil-technique.js';
export { type IdBuffer, IdPass, type IdPassOptions } from './techniques/picking/id-pass.js';
export type { ViewLight, ViewLightBase } from './techniques/shading/light-uniforms.js';
export { NprShader } from './techniques/shading/npr-shader.js';
export type { ShadingOptions } from './techniques/shading/options.js';
export { Shader } from './techniques/shading/shader.js';
export { StandardShader, type SurfaceModelDraw, type SurfaceNormalMap } from './techniques/shading/standard-shader.js';
export type { SurfaceModel } from './shaders/standard-program.js';
export type { CasterSolids } from './techniques/shadows/caster-solids.js';
export { type ShadowEffectsOptions, shadowEffectsWith } from './techniques/shadows/effects.js';
export type { ShadowMapLookup } from './techniques/shadows/lookup.js';
export type { PeeledSolids } from './techniques/transparency/depth-peeling-technique.js';
export { ShaderCompileError } from './gl/errors.js';
export { linearToSrgb, srgbToLinear } from './scene/color.js';
