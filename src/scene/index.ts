/** The scene description: nodes, attributes, geometry, cameras and the scene file. */
export { SceneNode, type NodeOptions } from './node.js';
export { Group } from './group.js';
export { Switch, type SwitchOptions } from './switch.js';
export { Transform, type TransformParts } from './transform.js';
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
} from './animation-clip.js';
export { AnimationAction, type AnimationActionOptions, AnimationPlayer, type LoopMode } from './animation-player.js';
export { type AnimationSamplerData, type Interpolation, KeyframeSampler } from './animation-sampler.js';
export { Scene, type SceneOptions } from './scene.js';
export { Shape, type ShapeOptions } from './shape.js';
export { Attribute, type AttributeCategory, type AttributeMultiplicity } from './attribute.js';
export { Material, MATERIAL_DEFAULTS, type MaterialOptions } from './material.js';
export {
  Texture,
  isTexturePixels,
  type TextureColorSpace,
  type TextureFilter,
  type TextureImage,
  type TextureOptions,
  type TexturePixels,
  type TextureSource,
  type TextureWrap,
  type TextureWrapping,
} from './texture.js';
export {
  AmbientLight,
  DirectionalLight,
  Light,
  PlacedLight,
  PointLight,
  SpotLight,
  distanceAttenuation,
  type DirectionalLightOptions,
  type LightOptions,
  type PlacedLightOptions,
  type PointLightOptions,
  type SpotLightOptions,
} from './light.js';
export {
  Camera,
  OrthographicCamera,
  PerspectiveCamera,
  openGLDepth,
  type CameraOptions,
  type DepthMapping,
  type OrthographicCameraOptions,
  type PerspectiveCameraOptions,
} from './camera.js';
export {
  Mesh,
  type Bounds,
  type GeneratorRecipe,
  type MeshData,
  type MeshPrimitive,
  type MeshTopology,
} from './mesh.js';
export type { MeshSkin, MorphTarget, MorphTargetData, SkinData } from './mesh-deformation.js';
export { Skeleton, type SkeletonOptions } from './skeleton.js';
export { type PosedVertices, posedMesh, poseVertices } from './deformation.js';
export { Facet, type Plane } from './facet.js';
export {
  box,
  cone,
  cylinder,
  plane,
  sphere,
  torus,
  type BoxOptions,
  type ConeOptions,
  type CylinderOptions,
  type GeneratorOptions,
  type PlaneOptions,
  type SphereOptions,
  type TorusOptions,
} from './generators.js';
export { linearToSrgb, srgbColorToLinear, srgbToLinear, type Color3, type Color4 } from './color.js';
export type { Vector3 } from './validation.js';
export {
  BeaconError,
  GeometryError,
  HighlightStyleError,
  InvalidValueError,
  SceneCycleError,
  SceneError,
  SceneFileError,
} from './errors.js';
export {
  loadScene,
  saveScene,
  type JsonObject,
  type JsonValue,
  type LoadedScene,
  type SceneFileImage,
  type SceneFileImageName,
  type SceneFileOptions,
  sceneFileImages,
} from './scene-file.js';
export * from './builder.js';
export { Silhouette, type SilhouetteOptions } from './silhouette.js';
export { Halo, type HaloOptions } from './halo.js';
export { TextureEdges, strokePatterns, type StrokePattern, type TextureEdgesOptions } from './texture-edges.js';
export {
  Highlight,
  HighlightStyles,
  physicalHighlightTypes,
  type HighlightOptions,
  type HighlightStylesOptions,
  type PhysicalHighlight,
} from './highlight.js';
export { ColorFilter, GlobalEffect, GreyscaleFilter, SepiaFilter, type ColorFilterOptions } from './global-effects.js';
export {
  AccumulationEffect,
  DepthOfField,
  MAX_SAMPLES,
  MotionBlur,
  Stereo,
  Supersampling,
  type AccumulationOptions,
  type DepthOfFieldMode,
  type DepthOfFieldOptions,
  type MotionBlurMode,
  type MotionBlurOptions,
  type PoseAtTime,
  type StereoMode,
  type StereoOptions,
  type SupersamplingOptions,
} from './accumulation-effects.js';
export {
  BlurFilter,
  DepthEdgesFilter,
  SharpenFilter,
  ToneMapping,
  type BlurFilterOptions,
  type DepthEdgesFilterOptions,
  type SharpenFilterOptions,
  type ToneMappingOperator,
  type ToneMappingOptions,
} from './image-filters.js';
export { PBRShading, type PBRMapName, type PBRShadingOptions } from './pbr-shading.js';
export {
  Bumpmap,
  SurfaceShading,
  ToonShading,
  type BumpmapOptions,
  type ToonShadingOptions,
} from './surface-shading.js';
export {
  EdgeEnhancement,
  GoochShading,
  HatchingShading,
  type EdgeEnhancementOptions,
  type GoochShadingOptions,
  type HatchingShadingOptions,
} from './npr-shading.js';
export { ShadowCasting, Shadowed, ShadowRole, type ShadowRoleOptions } from './shadow.js';
export {
  defaultShadowSettings,
  shadowFilterTaps,
  shadowTechniqueNames,
  type ShadowSettings,
  type ShadowTechniqueName,
} from './shadow-settings.js';
export {
  EnvironmentMirror,
  Mirror,
  Mirrored,
  PlanarMirror,
  type EnvironmentMirrorOptions,
  type MirroredOptions,
  type PlanarMirrorOptions,
  type PlanarMirrorTechnique,
} from './mirror.js';
export {
  CSGComplement,
  CSGIntersection,
  CSGOperation,
  CSGPartialProduct,
  CSGPrimitive,
  CSGSubtraction,
  CSGUnion,
  type CSGComplementOptions,
  type CSGOperand,
  type CSGOperator,
  type CSGPrimitiveOptions,
} from './csg.js';
export { csgNormalForm, type CSGLiteral, type CSGProduct } from './csg-normal-form.js';
export { Alternative, type AlternativeOptions } from './alternative.js';
export {
  MAX_PEEL_LAYERS,
  defaultTransparencySettings,
  transparencyTechniqueNames,
  type TransparencySettings,
  type TransparencyTechniqueName,
} from './transparency-settings.js';
