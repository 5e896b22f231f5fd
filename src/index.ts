/**
 * effectgraph: a WebGL2 scene graph in which rendering effects are declared as
 * attributes and evaluated by cooperating multipass techniques. This entry point
 * is browser-safe; `effectgraph/node` adds headless rendering under Node.
 */
export * from './scene/index.js';
export { Engine, type ActiveAttribute, type EngineOptions, type TraversalVisitor } from './techniques/engine.js';
export { inspect, type Inspection } from './techniques/inspection.js';
export { StandardRenderer, type DrawItem, type RenderOptions, type RenderStats, type StandardRendererOptions } from './techniques/standard-renderer.js';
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
export { GpuTexture, type TextureFormat, type TextureOptions as GpuTextureOptions } from './gl/texture.js';
export { RenderTarget, hasStencil, type DepthFormat, type RenderTargetOptions } from './gl/framebuffer.js';
export { GpuProgram, AttributeLocation, type UniformValue } from './gl/program.js';
export { GpuVertexArray } from './gl/vertex-array.js';
export {
  ContextLostError, DisposedResourceError, FramebufferIncompleteError, GLError, ShaderCompileError, WebGL2UnavailableError,
} from './gl/errors.js';
export { composeProgram, type ComposedProgram, type StageSource } from './shaders/composer.js';
