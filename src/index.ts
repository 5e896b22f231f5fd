/**
 * effectgraph: a WebGL2 scene graph in which rendering effects are declared as
 * attributes and evaluated by cooperating multipass techniques. This entry holds what an
 * application uses: scene nodes, attributes, geometry, lights, cameras, renderers, the
 * browser device, scene files and the errors they throw (picking is `effectgraph/picking`). It is browser-safe;
 * `effectgraph/node` adds headless rendering under Node, `effectgraph/extend` the API
 * for techniques and shaders of one's own.
 */
export { type BrowserDeviceOptions, createBrowserDevice } from './gl/browser-context.js';
export type { Capabilities } from './gl/capabilities.js';
export type { GLDevice } from './gl/device.js';
export { ContextLostError, DeviceLimitError, GLError, WebGL2UnavailableError } from './gl/errors.js';
export {
  type AccumulationEffect,
  type AccumulationOptions,
  DepthOfField,
  type DepthOfFieldMode,
  type DepthOfFieldOptions,
  MotionBlur,
  type MotionBlurMode,
  type MotionBlurOptions,
  type PoseAtTime,
  Stereo,
  type StereoMode,
  type StereoOptions,
  Supersampling,
  type SupersamplingOptions,
} from './scene/accumulation-effects.js';
export { Alternative, type AlternativeOptions } from './scene/alternative.js';
export {
  type AnimatedValue,
  type AnimationChannel,
  AnimationClip,
  type AnimationClipOptions,
  AnimationError,
  type ClipChannel,
  type MorphWeightsTarget,
  propertyValue,
  type TransformChannel,
  type TransformPath,
  type ValueChannel,
  type WeightsChannel,
} from './scene/animation-clip.js';
export {
  type AnimationAction,
  type AnimationActionOptions,
  AnimationPlayer,
  type LoopMode,
} from './scene/animation-player.js';
export type { AnimationSamplerData, Interpolation, KeyframeSampler } from './scene/animation-sampler.js';
export type { Attribute } from './scene/attribute.js';
export {
  type Camera,
  type CameraOptions,
  type DepthMapping,
  OrthographicCamera,
  type OrthographicCameraOptions,
  PerspectiveCamera,
  type PerspectiveCameraOptions,
} from './scene/camera.js';
export type { ChangeListener } from './scene/change-tracking.js';
export type { Color3, Color4 } from './scene/color.js';
export {
  CSGComplement,
  type CSGComplementOptions,
  CSGIntersection,
  type CSGOperand,
  type CSGOperation,
  CSGPartialProduct,
  CSGPrimitive,
  type CSGPrimitiveOptions,
  CSGSubtraction,
  CSGUnion,
} from './scene/csg.js';
export {
  GeometryError,
  HighlightStyleError,
  InvalidValueError,
  SceneCycleError,
  SceneError,
  SceneFileError,
} from './scene/errors.js';
export { Facet, type Plane } from './scene/facet.js';
export {
  type BoxOptions,
  type ConeOptions,
  type CylinderOptions,
  type GeneratorOptions,
  type PlaneOptions,
  type SphereOptions,
  type TorusOptions,
  box,
  cone,
  cylinder,
  plane,
  sphere,
  torus,
} from './scene/generators.js';
export {
  ColorFilter,
  type ColorFilterOptions,
  type GlobalEffect,
  GreyscaleFilter,
  SepiaFilter,
} from './scene/global-effects.js';
export { Group } from './scene/group.js';
export { Halo, type HaloOptions } from './scene/halo.js';
export {
  Highlight,
  type HighlightOptions,
  HighlightStyles,
  type HighlightStylesOptions,
  type PhysicalHighlight,
} from './scene/highlight.js';
export {
  BlurFilter,
  type BlurFilterOptions,
  DepthEdgesFilter,
  type DepthEdgesFilterOptions,
  SharpenFilter,
  type SharpenFilterOptions,
  ToneMapping,
  type ToneMappingOperator,
  type ToneMappingOptions,
} from './scene/image-filters.js';
export {
  EnvironmentLight,
  type EnvironmentLightOptions,
  type EnvironmentCapture,
  type EquirectangularImage,
} from './scene/environment-light.js';
export { decodeRadianceHDR } from './scene/radiance-hdr.js';
export {
  AmbientLight,
  DirectionalLight,
  type DirectionalLightOptions,
  type Light,
  type LightOptions,
  type PlacedLight,
  type PlacedLightOptions,
  PointLight,
  type PointLightOptions,
  SpotLight,
  type SpotLightOptions,
} from './scene/light.js';
export { Material, type MaterialOptions } from './scene/material.js';
export {
  type Bounds,
  type GeneratorRecipe,
  Mesh,
  type MeshData,
  type MeshPrimitive,
  type MeshTopology,
} from './scene/mesh.js';
export type { MeshSkin, MorphTarget, MorphTargetData, SkinData } from './scene/mesh-deformation.js';
export { Skeleton, type SkeletonOptions } from './scene/skeleton.js';
export {
  EnvironmentMirror,
  type EnvironmentMirrorOptions,
  type Mirror,
  Mirrored,
  type MirroredOptions,
  PlanarMirror,
  type PlanarMirrorOptions,
  type PlanarMirrorTechnique,
} from './scene/mirror.js';
export type { NodeOptions, SceneNode } from './scene/node.js';
export {
  EdgeEnhancement,
  type EdgeEnhancementOptions,
  GoochShading,
  type GoochShadingOptions,
  HatchingShading,
  type HatchingShadingOptions,
} from './scene/npr-shading.js';
export { type PBRMapName, PBRShading, type PBRShadingOptions } from './scene/pbr-shading.js';
export {
  type JsonObject,
  type JsonValue,
  type LoadedScene,
  loadScene,
  type SceneFileImage,
  type SceneFileImageName,
  type SceneFileOptions,
  saveScene,
  sceneFileImages,
} from './scene/scene-file.js';
export { Scene, type SceneOptions } from './scene/scene.js';
export type { ShadowSettings, ShadowTechniqueName } from './scene/shadow-settings.js';
export { ShadowCasting, type ShadowRole, type ShadowRoleOptions, Shadowed } from './scene/shadow.js';
export { Shape, type ShapeOptions } from './scene/shape.js';
export { Silhouette, type SilhouetteOptions } from './scene/silhouette.js';
export {
  Bumpmap,
  type BumpmapOptions,
  type SurfaceShading,
  ToonShading,
  type ToonShadingOptions,
} from './scene/surface-shading.js';
export { Switch, type SwitchOptions } from './scene/switch.js';
export { type StrokePattern, TextureEdges, type TextureEdgesOptions } from './scene/texture-edges.js';
export {
  Texture,
  type TextureColorSpace,
  type TextureFilter,
  type TextureImage,
  type TextureOptions,
  type TexturePixels,
  type TextureSource,
  type TextureWrap,
  type TextureWrapping,
} from './scene/texture.js';
export { Transform, type TransformParts } from './scene/transform.js';
export type { TransparencySettings, TransparencyTechniqueName } from './scene/transparency-settings.js';
export type { Vector3 } from './scene/validation.js';
export { type EffectModule, type EffectModuleName, MissingEffectModuleError } from './techniques/core/effect-module.js';
export type { RequiredModule } from './scene/effect-module-name.js';
export { PassPlanningError } from './techniques/core/pass-planner.js';
export { CoreRenderer } from './techniques/core/renderer.js';
export type { CoreRendererOptions, RenderOptions, RenderStats } from './techniques/core/renderer-options.js';
export { Renderer, type RendererOptions } from './renderer.js';
export { highlightEffects } from './techniques/highlighting/effects.js';
export { mirrorEffects } from './techniques/mirrors/effects.js';
export { shadingEffects } from './techniques/shading/effects.js';
export { pbrEffects } from './techniques/shading/pbr-effects.js';
export { transparencyEffects } from './techniques/transparency/effects.js';
export { csgEffects } from './techniques/csg/effects.js';
export { shadowEffects } from './techniques/shadows/effects.js';
