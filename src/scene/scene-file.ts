/**
 * The JSON scene file: the scene description's vocabulary written down, so scenes
 * can be written by hand, loaded, rendered by the CLI and diffed.
 * Errors name the JSON path of the first problem, e.g.
 * `scene.children[3].material.alpha: expected number in [0,1], got "x"`; unknown
 * keys are errors so that typos never pass silently.
 */
import { mat4, quat } from 'gl-matrix';
import {
  type AnimatedValue,
  type AnimationChannel,
  AnimationClip,
  AnimationError,
  type ClipChannel,
  propertyTarget,
  propertyValue,
  type TransformPath,
} from './animation-clip.js';
import type { Interpolation } from './animation-sampler.js';
import { Attribute } from './attribute.js';
import { type Camera, OrthographicCamera, PerspectiveCamera } from './camera.js';
import { GeometryError, InvalidValueError, SceneError, SceneFileError } from './errors.js';
import { type EnvironmentCapture, EnvironmentLight, type EquirectangularImage } from './environment-light.js';
import { Facet } from './facet.js';
import { box, cone, cylinder, plane, reserveVertices, sphere, torus, withVertexBudget } from './generators.js';
import type { GlobalEffect } from './global-effects.js';
import { effectFileTypes } from './global-effect-file-types.js';
import { Group } from './group.js';
import { AmbientLight, DirectionalLight, Light, PlacedLight, PointLight, SpotLight } from './light.js';
import { Material } from './material.js';
import { IDENTITY_SPRITE_UVS, Mesh, type MeshPrimitive } from './mesh.js';
import type { MorphTargetData, SkinData } from './mesh-deformation.js';
import { SceneNode } from './node.js';
import { Scene } from './scene.js';
import { Shape } from './shape.js';
import { Skeleton } from './skeleton.js';
import { EnvironmentMirror, Mirror, Mirrored, PlanarMirror } from './mirror.js';
import { ShadowCasting, Shadowed, ShadowRole } from './shadow.js';
import { defaultShadowSettings, type ShadowSettings } from './shadow-settings.js';
import { Halo } from './halo.js';
import { Highlight, HighlightStyles, type PhysicalHighlight } from './highlight.js';
import { Silhouette } from './silhouette.js';
import { Bumpmap, ToonShading } from './surface-shading.js';
import { PBRShading, type PBRMapName } from './pbr-shading.js';
import {
  CSGComplement,
  CSGIntersection,
  CSGOperation,
  CSGPartialProduct,
  CSGPrimitive,
  CSGSubtraction,
  CSGUnion,
  type CSGOperand,
} from './csg.js';
import { Alternative } from './alternative.js';
import { defaultTransparencySettings } from './transparency-settings.js';
import { EdgeEnhancement, GoochShading, HatchingShading } from './npr-shading.js';
import { TextureEdges } from './texture-edges.js';
import { Switch } from './switch.js';
import { bottomRowFirst } from './gltf-images.js';
import {
  isTexturePixels,
  Texture,
  type TextureColorSpace,
  type TextureFilter,
  type TextureImage,
  type TexturePixels,
  type TextureSource,
  type TextureWrapping,
  texturePixelChanges,
} from './texture.js';
import { Transform, matrix64 } from './transform.js';
import { describe, direction3, finiteNumber, finiteNumbers, vector3 } from './validation.js';

/** A JSON value. */
export type JsonValue = null | boolean | number | string | JsonValue[] | { [key: string]: JsonValue };

/** A JSON object. */
export type JsonObject = { [key: string]: JsonValue };

/** What `loadScene` returns. */
export interface LoadedScene {
  /** The scene the file describes. */
  readonly scene: Scene;
  /** The file's camera, if it has one. */
  readonly camera?: Camera;
  /** The file's `animations`, in order, bound to its nodes: play them with an `AnimationPlayer`. */
  readonly clips: readonly AnimationClip[];
}

const NODE_TYPES = [
  'group',
  'switch',
  'transform',
  'shape',
  'material',
  'texture',
  'ambient-light',
  'environment-light',
  'directional-light',
  'point-light',
  'spot-light',
  'silhouette',
  'halo',
  'texture-edges',
  'highlight',
  'toon-shading',
  'gooch-shading',
  'hatching-shading',
  'edge-enhancement',
  'bumpmap',
  'pbr-shading',
  'csg-union',
  'csg-intersection',
  'csg-subtraction',
  'csg-primitive',
  'csg-partial-product',
  'csg-complement',
  'shadow-casting',
  'shadowed',
  'planar-mirror',
  'environment-mirror',
  'mirrored',
  'alternative',
  'use',
] as const;
const EFFECT_TYPES = Object.keys(effectFileTypes);
const GEOMETRY_TYPES = ['box', 'sphere', 'cylinder', 'cone', 'torus', 'plane', 'mesh'] as const;
const CAMERA_TYPES = ['perspective', 'orthographic'] as const;

const NODE_KEYS = ['type', 'id', 'name'];
const LIGHT_KEYS = [...NODE_KEYS, 'color', 'intensity'];
const KEYS: Record<string, readonly string[]> = {
  group: [...NODE_KEYS, 'children'],
  switch: [...NODE_KEYS, 'children', 'active'],
  transform: [...NODE_KEYS, 'translate', 'rotate', 'scale', 'matrix'],
  shape: [...NODE_KEYS, 'geometry', 'material', 'attributes', 'skeleton', 'morphWeights'],
  material: [...NODE_KEYS, 'diffuse', 'specular', 'shininess', 'emissive', 'alpha', 'doubleSided'],
  texture: [...NODE_KEYS, 'image', 'width', 'height', 'data', 'colorSpace', 'wrap', 'filter', 'mipmaps'],
  'ambient-light': LIGHT_KEYS,
  'environment-light': [...LIGHT_KEYS, 'equirectangular', 'capture', 'cubeSize'],
  'directional-light': [...LIGHT_KEYS, 'direction', 'beacon', 'shadow'],
  'point-light': [...LIGHT_KEYS, 'position', 'range', 'decay', 'beacon', 'shadow'],
  'spot-light': [...LIGHT_KEYS, 'position', 'range', 'decay', 'direction', 'angle', 'penumbra', 'beacon', 'shadow'],
  'shadow-casting': [...NODE_KEYS, 'light'],
  shadowed: [...NODE_KEYS, 'light'],
  'planar-mirror': [...NODE_KEYS, 'brightness', 'color', 'background', 'technique'],
  'environment-mirror': [...NODE_KEYS, 'brightness', 'color', 'size'],
  mirrored: [...NODE_KEYS, 'mirror'],
  silhouette: [...NODE_KEYS, 'color', 'width'],
  alternative: [...NODE_KEYS, 'alternative', 'alpha'],
  halo: [...NODE_KEYS, 'color', 'width', 'opacity'],
  'texture-edges': [...NODE_KEYS, 'stroke', 'color', 'width', 'period', 'creaseAngle', 'silhouettes'],
  highlight: [...NODE_KEYS, 'style'],
  'toon-shading': [...NODE_KEYS, 'bands'],
  bumpmap: [...NODE_KEYS, 'normalMap', 'strength', 'lights'],
  'pbr-shading': [
    ...NODE_KEYS,
    'metallic',
    'roughness',
    'metallicRoughnessMap',
    'occlusionMap',
    'occlusionStrength',
    'emissiveMap',
    'emissiveStrength',
    'normalMap',
    'normalScale',
    'alphaCutoff',
    'unlit',
    'uvs1Maps',
  ],
  'csg-union': [...NODE_KEYS, 'left', 'right'],
  'csg-intersection': [...NODE_KEYS, 'left', 'right'],
  'csg-subtraction': [...NODE_KEYS, 'left', 'right'],
  'csg-primitive': [...NODE_KEYS, 'children', 'convexity'],
  'csg-partial-product': NODE_KEYS,
  'csg-complement': [...NODE_KEYS, 'operation', 'convexity'],
  'gooch-shading': [...NODE_KEYS, 'warm', 'cool', 'alpha', 'beta'],
  'hatching-shading': [...NODE_KEYS, 'ink', 'paper', 'spacing'],
  'edge-enhancement': [...NODE_KEYS, 'color', 'width', 'depthThreshold', 'normalThreshold'],
  use: ['type', 'ref'],
  box: ['type', 'name', 'size', 'width', 'height', 'depth'],
  sphere: ['type', 'name', 'radius', 'widthSegments', 'heightSegments'],
  cylinder: ['type', 'name', 'radius', 'height', 'radialSegments', 'capped'],
  cone: ['type', 'name', 'radius', 'height', 'radialSegments'],
  torus: ['type', 'name', 'radius', 'tube', 'radialSegments', 'tubularSegments'],
  plane: ['type', 'name', 'width', 'height', 'widthSegments', 'heightSegments'],
  mesh: [
    'type',
    'name',
    'positions',
    'normals',
    'uvs',
    'uvs1',
    'tangents',
    'colors',
    'indices',
    'primitive',
    'pointSize',
    'spriteUvTransform',
    'facet',
    'morphTargets',
    'morphWeights',
    'skin',
  ],
  perspective: ['type', 'name', 'position', 'target', 'up', 'near', 'far', 'fovY'],
  orthographic: [
    'type',
    'name',
    'position',
    'target',
    'up',
    'near',
    'far',
    'left',
    'right',
    'bottom',
    'top',
    'adaptToAspect',
  ],
  scene: [
    '$schema',
    'name',
    'background',
    'camera',
    'effects',
    'transparency',
    'children',
    'highlightStyles',
    'skeletons',
    'animations',
  ],
  // Parts of the scene and of nodes that are not nodes themselves.
  skeleton: ['joints', 'parents', 'inverseBindMatrices'],
  animation: ['name', 'duration', 'channels'],
  channel: ['target', 'path', 'property', 'sampler'],
  sampler: ['times', 'values', 'interpolation'],
  'morph-target': ['positions', 'normals', 'tangents'],
  skin: ['joints', 'weights'],
  equirectangular: ['width', 'height', 'data'],
  capture: ['position'],
};

type Fields = Record<string, unknown>;

/**
 * The file's vocabulary: the node, geometry and camera types and the keys each type
 * (and the scene object, `scene`) takes. The JSON Schema and the reference page are
 * generated from it.
 */
export const sceneFileVocabulary = {
  nodeTypes: NODE_TYPES,
  geometryTypes: GEOMETRY_TYPES,
  cameraTypes: CAMERA_TYPES,
  keys: KEYS,
} as const;

const CHANNEL_PATHS: readonly string[] = ['translation', 'rotation', 'scale', 'weights', 'value'];

/**
 * Writes each key of a file's value channel, and the value halfway to the next key, through
 * the property's setter, then the rest value again, so a key the node refuses (a negative
 * intensity, an integer property between two integers) is a `SceneFileError` at load, not
 * an error in the middle of playback.
 */
function checkValueKeys(channel: ClipChannel, path: string, clip: string): void {
  const target = channel.target as AnimatedValue;
  const n = target.components;
  const { times, values, interpolation } = channel.sampler;
  const at = (k: number): Float64Array => {
    const start = (interpolation === 'CUBICSPLINE' ? 3 * k + 1 : k) * n;
    return values.subarray(start, start + n);
  };
  const rest = Float64Array.from(target.read());
  try {
    for (let k = 0; k < times.length; k++) {
      const trials: [string, Float64Array][] = [[`the key at ${times[k]} s`, at(k)]];
      if (k + 1 < times.length && interpolation !== 'STEP') {
        const next = at(k + 1);
        trials.push([
          `halfway between the keys at ${times[k]} s and ${times[k + 1]} s`,
          at(k).map((x, i) => (x + next[i]!) / 2),
        ]);
      }
      for (const [what, value] of trials) {
        try {
          target.write(value);
        } catch (error) {
          throw new SceneFileError(
            path,
            `clip "${clip}": ${target.label} refuses ${what}: ${(error as Error).message}`,
          );
        }
      }
    }
  } finally {
    target.write(rest);
  }
}

/**
 * The value channel of a file driving `property` of `node`: a property with a setter (so
 * the node validates and tracks each value) holding a number or an array of numbers.
 */
function animatedProperty(node: SceneNode, property: unknown, path: string, clip: string): AnimatedValue {
  if (typeof property !== 'string')
    throw new SceneFileError(path, `clip "${clip}": expected the name of a property, got ${describe(property)}`);
  let setter = false;
  for (let o: object | null = node; o && !setter; o = Object.getPrototypeOf(o))
    setter = Object.getOwnPropertyDescriptor(o, property)?.set !== undefined;
  const current: unknown = setter ? (node as unknown as Record<string, unknown>)[property] : undefined;
  if (
    !setter ||
    !(typeof current === 'number' || (Array.isArray(current) && current.every((x) => typeof x === 'number')))
  )
    throw new SceneFileError(
      path,
      `clip "${clip}": ${node.label()} has no settable property ${JSON.stringify(property)} holding a number or an array of numbers`,
    );
  return propertyValue(node, property as keyof SceneNode & string);
}

/** Takes the value as the constructor's option type; the constructor validates it. */
const as = <T>(value: unknown): T => value as T;

/** The texture slots of a `pbr-shading` node. */
const PBR_MAPS: readonly PBRMapName[] = ['metallicRoughnessMap', 'occlusionMap', 'emissiveMap', 'normalMap'];

/** Fields that may hold a node with an `id` besides children and attributes, and the type they imply. */
const ID_FIELDS: readonly (readonly [string, string | undefined])[] = [
  ['material', 'material'],
  ['stroke', 'texture'],
  ['metallicRoughnessMap', 'texture'],
  ['occlusionMap', 'texture'],
  ['emissiveMap', 'texture'],
  ['normalMap', 'texture'],
  ['left', undefined],
  ['right', undefined],
];

/** Node types whose `children` the loader builds. */
const NESTING_TYPES: ReadonlySet<string> = new Set([
  'group',
  'switch',
  'csg-primitive',
  'csg-union',
  'csg-intersection',
  'csg-subtraction',
]);

/** The nodes a nesting node's fields hold, each with its path below the node: children, or a CSG operation's operands. */
function nestedFields(fields: Fields): [unknown, string][] {
  if (typeof fields.type === 'string' && fields.type.startsWith('csg-') && fields.type !== 'csg-primitive') {
    // As a recursive reading goes: the left operand, and its kind checked, before the right one.
    const left = fields.left;
    if (left === undefined) return [];
    const leftType = isFields(left) ? left.type : undefined;
    const operand = typeof leftType === 'string' && (leftType.startsWith('csg-') || leftType === 'use');
    return operand && fields.right !== undefined
      ? [
          [left, '.left'],
          [fields.right, '.right'],
        ]
      : [[left, '.left']];
  }
  return Array.isArray(fields.children) ? fields.children.map((child, i) => [child, `.children[${i}]`]) : [];
}

/** An object given to `loadScene` (not parsed JSON) that contains itself. */
function cyclicObject(path: string): SceneFileError {
  return new SceneFileError(
    path,
    'contains itself (the object is cyclic); a scene file is a tree: share a node with "id" and "use"',
  );
}

function isFields(value: unknown): value is Fields {
  return typeof value === 'object' && value !== null && !Array.isArray(value);
}

function object(value: unknown, path: string): Fields {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) {
    throw new SceneFileError(path, `expected an object, got ${describe(value)}`);
  }
  return value as Fields;
}

function array(value: unknown, path: string): unknown[] {
  if (!Array.isArray(value)) throw new SceneFileError(path, `expected an array, got ${describe(value)}`);
  return value;
}

function checkKeys(fields: Fields, path: string, keys: readonly string[]): void {
  for (const [key, value] of Object.entries(fields)) {
    if (!keys.includes(key))
      throw new SceneFileError(`${path}.${key}`, `unknown key; expected one of ${keys.join(', ')}`);
    if (value === null)
      throw new SceneFileError(`${path}.${key}`, 'null is not a value here; leave the key out for the default');
  }
}

function typeOf(fields: Fields, path: string, known: readonly string[], what: string): string {
  const type = fields.type;
  if (typeof type !== 'string' || !known.includes(type)) {
    const given = type === undefined ? 'missing' : `unknown ${what} type ${describe(type)}`;
    throw new SceneFileError(`${path}.type`, `${given}; known types: ${known.join(', ')}`);
  }
  return type;
}

/** Runs a constructor, re-targeting its validation errors at the JSON path. */
function construct<T>(path: string, make: () => T): T {
  try {
    return make();
  } catch (error) {
    if (error instanceof InvalidValueError) throw new SceneFileError(`${path}.${error.property}`, error.detail);
    if (error instanceof GeometryError) throw new SceneFileError(path, error.message);
    throw error;
  }
}

function numbers(value: unknown, path: string, integers: boolean): number[] {
  const list = array(value, path);
  list.forEach((n, i) => {
    const ok = typeof n === 'number' && (integers ? Number.isInteger(n) && n >= 0 : Number.isFinite(n));
    if (!ok)
      throw new SceneFileError(
        `${path}[${i}]`,
        `expected ${integers ? 'integer ≥ 0' : 'finite number'}, got ${describe(n)}`,
      );
  });
  return list as number[];
}

/** Reads one file; all state of one load. */
class SceneLoader {
  constructor(readonly images: Readonly<Record<string, SceneFileImage>>) {}
  readonly #ids = new Map<string, { json: Fields; path: string; impliedType: string | undefined }>();
  readonly #built = new Map<Fields, SceneNode>();
  readonly #building = new Set<Fields>();
  readonly #beacons: { light: PlacedLight; ref: unknown; path: string }[] = [];
  readonly #skinned: { shape: Shape; ref: unknown; path: string }[] = [];

  load(json: unknown): LoadedScene {
    const root = object(json, 'scene');
    checkKeys(root, 'scene', KEYS.scene!);
    const list = root.children === undefined ? [] : array(root.children, 'scene.children');
    this.#collectIds(list, 'scene.children');
    if (typeof root.highlightStyles === 'object' && root.highlightStyles !== null) {
      for (const [style, styleList] of Object.entries(root.highlightStyles))
        this.#collectIds(styleList, `scene.highlightStyles.${style}`);
    }
    const children = list.map((child, i) => this.#node(child, `scene.children[${i}]`));
    this.#poseSkinnedShapes(root.skeletons);
    const clips =
      root.animations === undefined
        ? []
        : array(root.animations, 'scene.animations').map((c, i) => this.#clip(c, `scene.animations[${i}]`));
    const effects =
      root.effects === undefined
        ? []
        : array(root.effects, 'scene.effects').map((e, i) => this.#effect(e, `scene.effects[${i}]`));
    const highlightStyles =
      root.highlightStyles === undefined
        ? undefined
        : this.#highlightStyles(root.highlightStyles, 'scene.highlightStyles');
    const scene = construct(
      'scene',
      () =>
        new Scene(children, {
          name: as(root.name),
          background: as(root.background),
          effects,
          transparency: as(root.transparency),
          ...(highlightStyles ? { highlightStyles } : {}),
        }),
    );
    for (const { light, ref, path } of this.#beacons) {
      const node = this.#reference(ref, path);
      light.beacon = node;
    }
    const camera = root.camera === undefined ? undefined : this.#camera(root.camera, 'scene.camera');
    return camera ? { scene, camera, clips } : { scene, clips };
  }

  /** Builds the file's skeletons (their joints may be anywhere in the file) and gives each skinned shape its own. */
  #poseSkinnedShapes(json: unknown): void {
    const path = 'scene.skeletons';
    const given = json === undefined ? {} : object(json, path);
    const skeletons = new Map<string, Skeleton>();
    for (const { shape, ref, path: at } of this.#skinned) {
      if (typeof ref !== 'string')
        throw new SceneFileError(at, `expected the name of a skeleton (a string), got ${describe(ref)}`);
      if (!Object.hasOwn(given, ref)) {
        const known =
          Object.keys(given)
            .map((n) => JSON.stringify(n))
            .join(', ') || 'none';
        throw new SceneFileError(
          at,
          `no skeleton is named ${describe(ref)} in scene.skeletons; skeletons in this file: ${known}`,
        );
      }
      let skeleton = skeletons.get(ref);
      if (!skeleton) {
        skeleton = this.#skeleton(ref, given[ref], `${path}.${ref}`);
        skeletons.set(ref, skeleton);
      }
      construct(at.slice(0, -'.skeleton'.length), () => {
        shape.skeleton = skeleton;
      });
    }
    // A skeleton no shape names is checked all the same, so that its typos do not pass silently.
    for (const name of Object.keys(given))
      if (!skeletons.has(name)) this.#skeleton(name, given[name], `${path}.${name}`);
  }

  #skeleton(name: string, json: unknown, path: string): Skeleton {
    const f = object(json, path);
    checkKeys(f, path, KEYS.skeleton!);
    if (f.joints === undefined)
      throw new SceneFileError(`${path}.joints`, 'missing; give the ids of the transforms that are the joints');
    const joints = array(f.joints, `${path}.joints`).map((ref, k) => {
      const node = this.#reference(ref, `${path}.joints[${k}]`);
      if (!(node instanceof Transform))
        throw new SceneFileError(`${path}.joints[${k}]`, `expected a transform (a joint), got ${node.label()}`);
      return node;
    });
    const inverseBindMatrices =
      f.inverseBindMatrices === undefined
        ? undefined
        : numbers(f.inverseBindMatrices, `${path}.inverseBindMatrices`, false);
    const parents = f.parents === undefined ? undefined : array(f.parents, `${path}.parents`);
    parents?.forEach((p, k) => {
      if (typeof p !== 'number' || !Number.isInteger(p))
        throw new SceneFileError(
          `${path}.parents[${k}]`,
          `expected an integer (a joint's index, or -1), got ${describe(p)}`,
        );
    });
    return construct(
      path,
      () =>
        new Skeleton({
          name,
          joints,
          ...(parents ? { parents: parents as number[] } : {}),
          ...(inverseBindMatrices ? { inverseBindMatrices } : {}),
        }),
    );
  }

  /** One of the file's `animations`; errors name the clip, the channel and the node it drives. */
  #clip(json: unknown, path: string): AnimationClip {
    const f = object(json, path);
    checkKeys(f, path, KEYS.animation!);
    if (f.name !== undefined && typeof f.name !== 'string')
      throw new SceneFileError(`${path}.name`, `expected string, got ${describe(f.name)}`);
    const name = f.name ?? path.slice('scene.'.length);
    if (f.channels === undefined)
      throw new SceneFileError(`${path}.channels`, 'missing; give the channels, each { target, path, sampler }');
    const channels = array(f.channels, `${path}.channels`).map((c, k): AnimationChannel => {
      const at = `${path}.channels[${k}]`;
      const cf = object(c, at);
      checkKeys(cf, at, KEYS.channel!);
      const property = cf.path;
      if (typeof property !== 'string' || !CHANNEL_PATHS.includes(property))
        throw new SceneFileError(
          `${at}.path`,
          `clip "${name}": expected one of ${CHANNEL_PATHS.join(', ')}, got ${describe(property)}`,
        );
      if (cf.target === undefined)
        throw new SceneFileError(`${at}.target`, `clip "${name}": missing; give the id of the node the channel drives`);
      const target = this.#reference(cf.target, `${at}.target`);
      const id = JSON.stringify(cf.target);
      if (property === 'weights' && !(target instanceof Shape && target.geometry.morphTargets.length > 0))
        throw new SceneFileError(
          `${at}.target`,
          `clip "${name}": ${id} is ${target.label()}; a weights channel drives a shape whose mesh has morph targets`,
        );
      if (property === 'value') {
        if (cf.property === undefined)
          throw new SceneFileError(
            `${at}.property`,
            `clip "${name}": missing; a value channel names the property of ${id} it drives, e.g. "intensity"`,
          );
      } else if (cf.property !== undefined)
        throw new SceneFileError(`${at}.property`, `clip "${name}": only a value channel names a property`);
      if (property !== 'weights' && property !== 'value' && !(target instanceof Transform))
        throw new SceneFileError(
          `${at}.target`,
          `clip "${name}": ${id} is ${target.label()}; a ${property} channel drives a transform`,
        );
      if (cf.sampler === undefined)
        throw new SceneFileError(`${at}.sampler`, `clip "${name}": missing; give { times, values, interpolation }`);
      const sf = object(cf.sampler, `${at}.sampler`);
      checkKeys(sf, `${at}.sampler`, KEYS.sampler!);
      const keys = (key: 'times' | 'values'): number[] => {
        if (sf[key] === undefined)
          throw new SceneFileError(`${at}.sampler.${key}`, `clip "${name}": missing; a sampler needs times and values`);
        return numbers(sf[key], `${at}.sampler.${key}`, false);
      };
      const sampler = {
        times: keys('times'),
        values: keys('values'),
        interpolation: as<Interpolation>(sf.interpolation),
      };
      if (property === 'value')
        return { target: animatedProperty(target, cf.property, `${at}.property`, name), path: 'value', sampler };
      return property === 'weights'
        ? { target: target as Shape, path: 'weights', sampler }
        : { target: target as Transform, path: property as TransformPath, sampler };
    });
    try {
      const clip = new AnimationClip(channels, {
        name,
        ...(f.duration === undefined ? {} : { duration: as(f.duration) }),
      });
      for (const [k, channel] of clip.channels.entries())
        if (channel.path === 'value') checkValueKeys(channel, `${path}.channels[${k}].sampler.values`, name);
      return clip;
    } catch (error) {
      if (!(error instanceof AnimationError)) throw error;
      const at = error.channel >= 0 ? `${path}.channels[${error.channel}]` : path;
      const driven =
        error.channel >= 0 ? `, target ${JSON.stringify((f.channels as Fields[])[error.channel]!.target)}` : '';
      throw new SceneFileError(at, `clip "${name}"${driven}: ${error.detail}`);
    }
  }

  #effect(json: unknown, path: string): GlobalEffect {
    const f = object(json, path);
    const type = f.type;
    const fileType =
      typeof type === 'string' && Object.hasOwn(effectFileTypes, type) ? effectFileTypes[type] : undefined;
    if (!fileType) {
      throw new SceneFileError(
        `${path}.type`,
        `${type === undefined ? 'missing' : `unknown global effect ${describe(type)}`}; known types: ${EFFECT_TYPES.join(', ')}`,
      );
    }
    checkKeys(f, path, ['type', 'name', ...fileType.keys]);
    return construct(path, () => fileType.make(f));
  }

  /** A style sheet: style name → list of silhouette, halo and texture-edges nodes. */
  #highlightStyles(json: unknown, path: string): HighlightStyles {
    const f = object(json, path);
    // Defined, not assigned: a style named `__proto__` must be a style, not a prototype.
    const styles: Record<string, PhysicalHighlight[]> = {};
    for (const [style, list] of Object.entries(f)) {
      const value = array(list, `${path}.${style}`).map((a, i) => {
        const node = this.#node(a, `${path}.${style}[${i}]`);
        if (!(node instanceof Silhouette || node instanceof Halo || node instanceof TextureEdges)) {
          throw new SceneFileError(
            `${path}.${style}[${i}]`,
            `expected a silhouette, halo or texture-edges, got ${node.label()}`,
          );
        }
        return node;
      });
      Object.defineProperty(styles, style, { value, enumerable: true, writable: true, configurable: true });
    }
    return construct(path, () => new HighlightStyles(styles));
  }

  /** Finds every `id` first, so `use` and `beacon` may refer forwards; a loop, so any depth works. */
  #collectIds(list: unknown, path: string): void {
    const pending: { item: unknown; path: string; impliedType?: string }[] = [];
    const pushList = (items: unknown, at: string): void => {
      if (!Array.isArray(items)) return;
      for (let i = items.length - 1; i >= 0; i--) pending.push({ item: items[i], path: `${at}[${i}]` });
    };
    pushList(list, path);
    // A caller's object (not parsed JSON) may contain itself: each object is read once.
    const seen = new Set<Fields>();
    while (pending.length > 0) {
      const { item, path: at, impliedType } = pending.pop()!;
      if (!isFields(item) || seen.has(item)) continue;
      seen.add(item);
      if (typeof item.id === 'string') {
        const earlier = this.#ids.get(item.id);
        if (earlier)
          throw new SceneFileError(`${at}.id`, `duplicate id ${describe(item.id)} (first used at ${earlier.path})`);
        this.#ids.set(item.id, { json: item, path: at, impliedType });
      }
      // Last pushed, first visited: children, attributes, then the fields in ID_FIELDS' order.
      for (let k = ID_FIELDS.length - 1; k >= 0; k--) {
        const [key, impliedType] = ID_FIELDS[k]!;
        if (item[key] !== undefined) pending.push({ item: item[key], path: `${at}.${key}`, impliedType });
      }
      pushList(item.attributes, `${at}.attributes`);
      pushList(item.children, `${at}.children`);
    }
  }

  #reference(ref: unknown, path: string): SceneNode {
    if (typeof ref !== 'string')
      throw new SceneFileError(path, `expected the id of a node (a string), got ${describe(ref)}`);
    const entry = this.#ids.get(ref);
    if (!entry) {
      const known = [...this.#ids.keys()].map((id) => JSON.stringify(id)).join(', ') || 'none';
      throw new SceneFileError(path, `no node has id ${describe(ref)}; ids in this file: ${known}`);
    }
    if (this.#building.has(entry.json)) {
      throw new SceneFileError(
        path,
        `${describe(ref)} (${entry.path}) contains this reference, so using it here would create a cycle`,
      );
    }
    return this.#node(entry.json, entry.path, entry.impliedType);
  }

  /** `impliedType` is the type a shorthand may leave out (a shape's `material`). */
  #node(json: unknown, path: string, impliedType?: string): SceneNode {
    const fields = object(json, path);
    const type = fields.type === undefined && impliedType ? impliedType : typeOf(fields, path, NODE_TYPES, 'node');
    checkKeys(fields, path, KEYS[type]!);
    if (type === 'use') return this.#reference(fields.ref, `${path}.ref`);
    const built = this.#built.get(fields);
    if (built) return built;
    if (this.#building.has(fields)) throw cyclicObject(path);
    if (fields.id !== undefined && typeof fields.id !== 'string') {
      throw new SceneFileError(`${path}.id`, `expected string, got ${describe(fields.id)}`);
    }
    if (NESTING_TYPES.has(type)) this.#buildChildren(fields, path);
    this.#building.add(fields);
    const node = this.#build(type, fields, path);
    this.#building.delete(fields);
    this.#built.set(fields, node);
    return node;
  }

  #build(type: string, f: Fields, path: string): SceneNode {
    const name = as<string | undefined>(f.name);
    switch (type) {
      case 'group':
        return construct(path, () => new Group(this.#children(f, path), { name }));
      case 'switch': {
        const children = this.#children(f, path);
        return construct(path, () => new Switch(children, { name, active: as(f.active) }));
      }
      case 'transform':
        return construct(path, () => new Transform(transformMatrix(f), { name }));
      case 'shape':
        return this.#shape(f, path);
      case 'material':
        return construct(path, () => new Material({ ...f, type: undefined, id: undefined } as never));
      case 'texture':
        return this.#texture(f, path);
      case 'ambient-light':
        return construct(path, () => new AmbientLight({ name, color: as(f.color), intensity: as(f.intensity) }));
      case 'environment-light':
        return this.#environmentLight(f, path);
      case 'silhouette':
        return construct(path, () => new Silhouette({ name, color: as(f.color), width: as(f.width) }));
      case 'halo':
        return construct(
          path,
          () => new Halo({ name, color: as(f.color), width: as(f.width), opacity: as(f.opacity) }),
        );
      case 'texture-edges': {
        // A pattern name, or a texture node (inline, where "type" may be left out, or a "use").
        const stroke =
          typeof f.stroke === 'object' && f.stroke !== null
            ? this.#node(f.stroke, `${path}.stroke`, 'texture')
            : f.stroke;
        if (typeof stroke === 'object' && !(stroke instanceof Texture))
          throw new SceneFileError(
            `${path}.stroke`,
            `expected a pattern name or a texture, got ${(stroke as SceneNode).label()}`,
          );
        return construct(
          path,
          () =>
            new TextureEdges({
              name,
              stroke: as(stroke),
              color: as(f.color),
              width: as(f.width),
              period: as(f.period),
              creaseAngle: as(f.creaseAngle),
              silhouettes: as(f.silhouettes),
            }),
        );
      }
      case 'highlight':
        return construct(path, () => new Highlight({ name, style: as(f.style) }));
      case 'toon-shading':
        return construct(path, () => new ToonShading({ name, bands: as(f.bands) }));
      case 'csg-union':
      case 'csg-intersection':
      case 'csg-subtraction': {
        const operand = (side: 'left' | 'right'): CSGOperand => {
          if (f[side] === undefined)
            throw new SceneFileError(`${path}.${side}`, 'missing; a CSG operation has two operands: left and right');
          const node = this.#node(f[side], `${path}.${side}`);
          if (!(node instanceof CSGOperation) && !(node instanceof CSGPrimitive))
            throw new SceneFileError(
              `${path}.${side}`,
              `expected a csg-primitive or a CSG operation, got ${node.label()}`,
            );
          return node;
        };
        const left = operand('left'),
          right = operand('right');
        return construct(path, () =>
          type === 'csg-union'
            ? new CSGUnion(left, right, { name })
            : type === 'csg-intersection'
              ? new CSGIntersection(left, right, { name })
              : new CSGSubtraction(left, right, { name }),
        );
      }
      case 'csg-primitive': {
        const children = this.#children(f, path);
        return construct(path, () => new CSGPrimitive(children, { name, convexity: as(f.convexity) }));
      }
      case 'csg-partial-product':
        return construct(path, () => new CSGPartialProduct({ name }));
      case 'csg-complement':
        return construct(
          path,
          () => new CSGComplement({ name, operation: as(f.operation), convexity: as(f.convexity) }),
        );
      case 'bumpmap': {
        if (f.normalMap === undefined)
          throw new SceneFileError(
            `${path}.normalMap`,
            'missing; give a texture (colorSpace "linear") holding the tangent-space normals',
          );
        // The shorthand may leave out `"type": "texture"`.
        const normalMap = this.#node(f.normalMap, `${path}.normalMap`, 'texture');
        if (!(normalMap instanceof Texture))
          throw new SceneFileError(`${path}.normalMap`, `expected a texture, got ${normalMap.label()}`);
        let lights: PlacedLight[] | undefined;
        if (f.lights !== undefined) {
          if (!Array.isArray(f.lights) || f.lights.length === 0)
            throw new SceneFileError(`${path}.lights`, 'expected a non-empty array of light ids');
          lights = f.lights.map((ref, k) => {
            const light = this.#reference(ref, `${path}.lights[${k}]`);
            if (!(light instanceof PlacedLight))
              throw new SceneFileError(
                `${path}.lights[${k}]`,
                `expected a directional, point or spot light, got ${light.label()}`,
              );
            return light;
          });
        }
        return construct(
          path,
          () => new Bumpmap({ name, normalMap, strength: as(f.strength), ...(lights ? { lights } : {}) }),
        );
      }
      case 'pbr-shading': {
        const maps: Partial<Record<PBRMapName, Texture>> = {};
        for (const slot of PBR_MAPS) {
          if (f[slot] === undefined) continue;
          // The shorthand may leave out `"type": "texture"`.
          const map = this.#node(f[slot], `${path}.${slot}`, 'texture');
          if (!(map instanceof Texture))
            throw new SceneFileError(`${path}.${slot}`, `expected a texture, got ${map.label()}`);
          maps[slot] = map;
        }
        return construct(
          path,
          () =>
            new PBRShading({
              name,
              metallic: as(f.metallic),
              roughness: as(f.roughness),
              occlusionStrength: as(f.occlusionStrength),
              emissiveStrength: as(f.emissiveStrength),
              normalScale: as(f.normalScale),
              alphaCutoff: as(f.alphaCutoff),
              unlit: as(f.unlit),
              uvs1Maps: as(f.uvs1Maps),
              ...maps,
            }),
        );
      }
      case 'alternative':
        // The file's key is "alternative" ("id" names nodes for "use"), so errors about the option "id" point there.
        try {
          return new Alternative({ name, id: as(f.alternative), alpha: as(f.alpha) });
        } catch (error) {
          if (error instanceof InvalidValueError)
            throw new SceneFileError(
              `${path}.${error.property === 'id' ? 'alternative' : error.property}`,
              error.detail,
            );
          throw error;
        }
      case 'gooch-shading':
        return construct(
          path,
          () => new GoochShading({ name, warm: as(f.warm), cool: as(f.cool), alpha: as(f.alpha), beta: as(f.beta) }),
        );
      case 'hatching-shading':
        return construct(
          path,
          () => new HatchingShading({ name, ink: as(f.ink), paper: as(f.paper), spacing: as(f.spacing) }),
        );
      case 'edge-enhancement':
        return construct(
          path,
          () =>
            new EdgeEnhancement({
              name,
              color: as(f.color),
              width: as(f.width),
              depthThreshold: as(f.depthThreshold),
              normalThreshold: as(f.normalThreshold),
            }),
        );
      case 'shadow-casting':
      case 'shadowed': {
        if (f.light === undefined)
          throw new SceneFileError(`${path}.light`, 'missing; give the id of the light whose shadow is meant');
        const light = this.#reference(f.light, `${path}.light`);
        if (!(light instanceof PlacedLight))
          throw new SceneFileError(
            `${path}.light`,
            `expected a directional, point or spot light, got ${light.label()}`,
          );
        return construct(path, () =>
          type === 'shadowed' ? new Shadowed({ name, light }) : new ShadowCasting({ name, light }),
        );
      }
      case 'planar-mirror':
        return construct(
          path,
          () =>
            new PlanarMirror({
              name,
              brightness: as(f.brightness),
              color: as(f.color),
              background: as(f.background),
              technique: as(f.technique),
            }),
        );
      case 'environment-mirror':
        return construct(
          path,
          () => new EnvironmentMirror({ name, brightness: as(f.brightness), color: as(f.color), size: as(f.size) }),
        );
      case 'mirrored': {
        if (f.mirror === undefined)
          throw new SceneFileError(
            `${path}.mirror`,
            'missing; give the id of the planar-mirror or environment-mirror whose reflection is meant',
          );
        const mirror = this.#reference(f.mirror, `${path}.mirror`);
        if (!(mirror instanceof Mirror))
          throw new SceneFileError(
            `${path}.mirror`,
            `expected a planar-mirror or environment-mirror, got ${mirror.label()}`,
          );
        return construct(path, () => new Mirrored({ name, mirror }));
      }
      default:
        return this.#placedLight(type, f, path);
    }
  }

  /**
   * Builds the children of `fields` (a group, switch or CSG primitive; a CSG
   * operation's operands), and theirs,
   * by a loop instead of recursion, so any depth of nesting loads. The order is a
   * recursive reading's: children in file order, each nested node's own checks
   * (type, keys, id) before its children, and the nodes on the way down count as
   * being built, so a `use` of one of them from below is refused as a cycle.
   */
  #buildChildren(fields: Fields, path: string): void {
    const stack: { fields: Fields; path: string; nested: [unknown, string][]; next: number }[] = [
      { fields, path, nested: nestedFields(fields), next: 0 },
    ];
    this.#building.add(fields);
    try {
      while (stack.length > 0) {
        const top = stack[stack.length - 1]!;
        if (top.next < top.nested.length) {
          const [child, suffix] = top.nested[top.next++]!;
          const at = `${top.path}${suffix}`;
          if (isFields(child) && NESTING_TYPES.has(child.type as string) && !this.#built.has(child)) {
            if (this.#building.has(child)) throw cyclicObject(at);
            checkKeys(child, at, KEYS[child.type as string]!);
            if (child.id !== undefined && typeof child.id !== 'string')
              throw new SceneFileError(`${at}.id`, `expected string, got ${describe(child.id)}`);
            this.#building.add(child);
            stack.push({ fields: child, path: at, nested: nestedFields(child), next: 0 });
          } else {
            this.#node(child, at);
          }
          continue;
        }
        stack.pop();
        if (stack.length > 0) {
          // Its children are built: building it now recurses one level only.
          this.#building.delete(top.fields);
          this.#node(top.fields, top.path);
        }
      }
    } finally {
      for (const frame of stack) this.#building.delete(frame.fields);
      this.#building.delete(fields);
    }
  }

  #children(f: Fields, path: string): SceneNode[] {
    if (f.children === undefined) return [];
    return array(f.children, `${path}.children`).map((child, i) => this.#node(child, `${path}.children[${i}]`));
  }

  #shape(f: Fields, path: string): Shape {
    if (f.geometry === undefined) throw new SceneFileError(`${path}.geometry`, 'missing; a shape needs a geometry');
    const geometry = loadGeometry(f.geometry, `${path}.geometry`);
    const attributes =
      f.attributes === undefined
        ? []
        : array(f.attributes, `${path}.attributes`).map((a, i) => {
            const node = this.#node(a, `${path}.attributes[${i}]`);
            if (!(node instanceof Attribute))
              throw new SceneFileError(`${path}.attributes[${i}]`, `expected an attribute, got ${node.label()}`);
            return node;
          });
    if (f.material !== undefined) {
      // The shorthand may leave out `"type": "material"`.
      const material = this.#node(f.material, `${path}.material`, 'material');
      if (!(material instanceof Material))
        throw new SceneFileError(`${path}.material`, `expected a material, got ${material.label()}`);
      attributes.push(material);
    }
    const shape = construct(
      path,
      () => new Shape(geometry, { name: as(f.name), attributes, morphWeights: as(f.morphWeights) }),
    );
    // Posed once every node is built: a skeleton's joints may come later in the file.
    if (f.skeleton !== undefined) this.#skinned.push({ shape, ref: f.skeleton, path: `${path}.skeleton` });
    return shape;
  }

  /** The image the file names at `path`, as the application gave it. */
  #image(name: unknown, path: string): SceneFileImage {
    if (typeof name !== 'string' || name === '')
      throw new SceneFileError(path, `expected the name of an image file, got ${describe(name)}`);
    if (!Object.hasOwn(this.images, name))
      throw new SceneFileError(
        path,
        `image ${JSON.stringify(name)} was not given: pass it in loadScene's options.images (sceneFileImages lists what a file names), or load the file with loadSceneFile (Node) or loadSceneFromURL (browser)`,
      );
    return this.images[name]!;
  }

  #texture(f: Fields, path: string): Texture {
    const options = {
      name: as<string>(f.name),
      colorSpace: as<TextureColorSpace>(f.colorSpace),
      wrap: as<TextureWrapping>(f.wrap),
      filter: as<TextureFilter>(f.filter),
      mipmaps: as<boolean>(f.mipmaps),
    };
    if (f.image !== undefined) {
      const given = ['width', 'height', 'data'].find((key) => f[key] !== undefined);
      if (given)
        throw new SceneFileError(
          `${path}.${given}`,
          'a texture gives an image or its width, height and data, not both',
        );
      const image = this.#image(f.image, `${path}.image`);
      if ((image as { data?: unknown }).data instanceof Float32Array)
        throw new SceneFileError(
          `${path}.image`,
          `image ${JSON.stringify(f.image)} holds float radiances (an environment image); a texture needs 8-bit RGBA pixels or a browser image`,
        );
      // Decoders give the top row first; a texture stores the row at v = 0 (the bottom) first.
      const source = isTexturePixels(image as TextureSource) ? bottomRowFirst(image as TexturePixels) : image;
      const texture = construct(path, () => new Texture(source as TextureSource, options));
      imageNames.set(texture, {
        name: f.image as string,
        image: texture.source,
        changes: texturePixelChanges(texture),
      });
      return texture;
    }
    const width = as<number>(f.width),
      height = as<number>(f.height);
    const bytes = f.data === undefined ? undefined : array(f.data, `${path}.data`);
    bytes?.forEach((b, i) => {
      if (typeof b !== 'number' || !Number.isInteger(b) || b < 0 || b > 255) {
        throw new SceneFileError(`${path}.data[${i}]`, `expected integer in [0,255], got ${describe(b)}`);
      }
    });
    if (!bytes) throw new SceneFileError(`${path}.data`, 'missing; give width × height × 4 RGBA bytes');
    const data = Uint8Array.from(bytes as number[]);
    return construct(path, () => new Texture({ width, height, data }, options));
  }

  #environmentLight(f: Fields, path: string): EnvironmentLight {
    let equirectangular: EquirectangularImage | undefined;
    if (typeof f.equirectangular === 'string') {
      const image = this.#image(f.equirectangular, `${path}.equirectangular`);
      if (!((image as { data?: unknown }).data instanceof Float32Array))
        throw new SceneFileError(
          `${path}.equirectangular`,
          `image ${JSON.stringify(f.equirectangular)} is not float radiance; an environment light needs linear radiances (decodeRadianceHDR reads a .hdr file)`,
        );
      equirectangular = image as EquirectangularImage;
    } else if (f.equirectangular !== undefined) {
      const at = `${path}.equirectangular`;
      const image = object(f.equirectangular, at);
      checkKeys(image, at, KEYS.equirectangular!);
      if (image.data === undefined)
        throw new SceneFileError(`${at}.data`, 'missing; give width × height × 3 (RGB) or × 4 (RGBA) linear radiances');
      const data = Float32Array.from(numbers(image.data, `${at}.data`, false));
      equirectangular = { width: as(image.width), height: as(image.height), data };
    }
    let capture: EnvironmentCapture | undefined;
    if (f.capture !== undefined) {
      const fields = object(f.capture, `${path}.capture`);
      checkKeys(fields, `${path}.capture`, KEYS.capture!);
      capture = { position: as(fields.position) };
    }
    const light = construct(
      path,
      () =>
        new EnvironmentLight({
          name: as(f.name),
          color: as(f.color),
          intensity: as(f.intensity),
          cubeSize: as(f.cubeSize),
          ...(equirectangular ? { equirectangular } : {}),
          ...(capture ? { capture } : {}),
        }),
    );
    if (typeof f.equirectangular === 'string')
      imageNames.set(light, { name: f.equirectangular, image: light.equirectangular!, changes: 0 });
    return light;
  }

  #placedLight(type: string, f: Fields, path: string): PlacedLight {
    const common = {
      name: as<string>(f.name),
      color: as<[number, number, number]>(f.color),
      intensity: as<number>(f.intensity),
      shadow: as<Partial<ShadowSettings>>(f.shadow),
    };
    const light = construct(path, (): PlacedLight => {
      if (type === 'directional-light') return new DirectionalLight({ ...common, direction: as(f.direction) });
      if (type === 'point-light')
        return new PointLight({ ...common, position: as(f.position), range: as(f.range), decay: as(f.decay) });
      return new SpotLight({
        ...common,
        position: as(f.position),
        range: as(f.range),
        decay: as(f.decay),
        direction: as(f.direction),
        angle: as(f.angle),
        penumbra: as(f.penumbra),
      });
    });
    if (f.beacon !== undefined) this.#beacons.push({ light, ref: f.beacon, path: `${path}.beacon` });
    return light;
  }

  #camera(json: unknown, path: string): Camera {
    const f = object(json, path);
    const type = typeOf(f, path, CAMERA_TYPES, 'camera');
    checkKeys(f, path, KEYS[type]!);
    const options = { ...f, type: undefined } as never;
    return construct(path, () =>
      type === 'perspective' ? new PerspectiveCamera(options) : new OrthographicCamera(options),
    );
  }
}

/** translate × rotate × scale, or a full matrix. */
function transformMatrix(f: Fields): mat4 {
  if (f.matrix !== undefined) {
    const other = ['translate', 'rotate', 'scale'].find((k) => f[k] !== undefined);
    if (other)
      throw new InvalidValueError(
        'transform',
        'matrix',
        `cannot be combined with "${other}"; give either a matrix or translate/rotate/scale`,
      );
    return Float64Array.from(finiteNumbers('transform', 'matrix', f.matrix, 16));
  }
  const t = f.translate === undefined ? [0, 0, 0] : [...vector3('transform', 'translate', f.translate)];
  const r = quat.create();
  if (f.rotate !== undefined) {
    const rotate = f.rotate;
    if (typeof rotate !== 'object' || rotate === null || Array.isArray(rotate)) {
      throw new InvalidValueError(
        'transform',
        'rotate',
        `expected {"angle": radians, "axis": [x, y, z]}, got ${describe(rotate)}`,
      );
    }
    const fields = rotate as Fields;
    const extra = Object.keys(fields).find((k) => k !== 'angle' && k !== 'axis');
    if (extra) throw new InvalidValueError('transform', `rotate.${extra}`, 'unknown key; expected one of angle, axis');
    quat.setAxisAngle(
      r,
      direction3('transform', 'rotate.axis', fields.axis),
      finiteNumber('transform', 'rotate.angle', fields.angle),
    );
  }
  const s =
    f.scale === undefined
      ? [1, 1, 1]
      : typeof f.scale === 'number'
        ? [...vector3('transform', 'scale', [f.scale, f.scale, f.scale])]
        : [...vector3('transform', 'scale', f.scale)];
  return mat4.fromRotationTranslationScale(matrix64(), r, t, s);
}

function loadGeometry(json: unknown, path: string): Mesh {
  const f = object(json, path);
  const type = typeOf(f, path, GEOMETRY_TYPES, 'geometry');
  checkKeys(f, path, KEYS[type]!);
  const o = { ...f, type: undefined } as never;
  switch (type) {
    case 'box':
      return construct(path, () => box(o));
    case 'sphere':
      return construct(path, () => sphere(o));
    case 'cylinder':
      return construct(path, () => cylinder(o));
    case 'cone':
      return construct(path, () => cone(o));
    case 'torus':
      return construct(path, () => torus(o));
    case 'plane':
      return construct(path, () => plane(o));
    default: {
      if (f.positions === undefined) throw new SceneFileError(`${path}.positions`, 'missing; a mesh needs positions');
      const read = (key: string): number[] | undefined =>
        f[key] === undefined ? undefined : numbers(f[key], `${path}.${key}`, false);
      const positions = read('positions')!;
      construct(path, () => reserveVertices('mesh', 'positions', positions, Math.floor(positions.length / 3)));
      const data = {
        name: as<string | undefined>(f.name),
        positions,
        normals: read('normals'),
        uvs: read('uvs'),
        uvs1: read('uvs1'),
        tangents: read('tangents'),
        colors: read('colors'),
        indices: f.indices === undefined ? undefined : numbers(f.indices, `${path}.indices`, true),
        primitive: as<MeshPrimitive | undefined>(f.primitive),
        pointSize: as<number | undefined>(f.pointSize),
        spriteUvTransform: read('spriteUvTransform'),
        morphTargets: f.morphTargets === undefined ? undefined : morphTargets(f.morphTargets, `${path}.morphTargets`),
        morphWeights: read('morphWeights'),
        skin: f.skin === undefined ? undefined : skin(f.skin, `${path}.skin`),
      };
      if (f.facet !== undefined && typeof f.facet !== 'boolean') {
        throw new SceneFileError(`${path}.facet`, `expected boolean, got ${describe(f.facet)}`);
      }
      return construct(path, () => (f.facet ? new Facet(data) : new Mesh(data)));
    }
  }
}

function morphTargets(json: unknown, path: string): MorphTargetData[] {
  return array(json, path).map((t, i) => {
    const at = `${path}[${i}]`;
    const f = object(t, at);
    checkKeys(f, at, KEYS['morph-target']!);
    if (f.positions === undefined)
      throw new SceneFileError(`${at}.positions`, 'missing; a morph target moves positions');
    const target: MorphTargetData = { positions: numbers(f.positions, `${at}.positions`, false) };
    if (f.normals !== undefined) target.normals = numbers(f.normals, `${at}.normals`, false);
    if (f.tangents !== undefined) target.tangents = numbers(f.tangents, `${at}.tangents`, false);
    return target;
  });
}

function skin(json: unknown, path: string): SkinData {
  const f = object(json, path);
  checkKeys(f, path, KEYS.skin!);
  for (const key of ['joints', 'weights'])
    if (f[key] === undefined) throw new SceneFileError(`${path}.${key}`, 'missing; a skin has joints and weights');
  return { joints: numbers(f.joints, `${path}.joints`, true), weights: numbers(f.weights, `${path}.weights`, false) };
}

/** Limits of one `loadScene`, checked before anything is allocated. */
export interface SceneFileOptions {
  /**
   * Most vertices the file's meshes may have in all, generated or listed; default
   * 1,048,576. A file over it is refused with a `SceneFileError` naming the mesh.
   */
  maxVertices?: number;
  /**
   * The image files the scene file names, by the name it gives them: a texture's
   * `"image": "bricks.png"` and an environment light's `"equirectangular": "sky.hdr"`.
   * `sceneFileImages` lists them; `loadSceneFile` (Node) and `loadSceneFromURL`
   * (browser) read and decode them for you.
   */
  images?: Readonly<Record<string, SceneFileImage>>;
}

/**
 * A decoded image named by a scene file: for a texture, RGBA8 pixels with the top row
 * first (as image decoders give them; the texture shows the picture upright) or a
 * browser image; for an environment light, linear radiances (`decodeRadianceHDR`).
 */
export type SceneFileImage = TexturePixels | TextureImage | EquirectangularImage;

/** An image file a scene file names, and what it is for. */
export interface SceneFileImageName {
  /** The name as the file gives it, e.g. `"textures/bricks.png"`. */
  readonly name: string;
  /** `texture`: 8-bit pixels or a browser image; `environment`: linear radiances. */
  readonly kind: 'texture' | 'environment';
  /** JSON path of its first mention, e.g. `scene.children[2].image`. */
  readonly path: string;
}

/**
 * The image each loaded texture or environment light was made from, by name, so saving
 * writes the name again while the node still shows that very image.
 */
const imageNames = new WeakMap<
  SceneNode,
  { readonly name: string; readonly image: object; readonly changes: number }
>();

/** The name `node` was loaded from, if it still shows the image of that name. */
function imageName(node: Texture | EnvironmentLight): string | undefined {
  const named = imageNames.get(node);
  if (!named) return undefined;
  if (node instanceof Texture)
    return node.source === named.image && texturePixelChanges(node) === named.changes ? named.name : undefined;
  return node.equirectangular === named.image ? named.name : undefined;
}

/**
 * The image files `json` (a parsed scene file) names, each once, in the order they
 * first appear, so an application can read them before `loadScene`. Values that are
 * not names (malformed files) are left to `loadScene` to report.
 */
export function sceneFileImages(json: unknown): SceneFileImageName[] {
  const found = new Map<string, SceneFileImageName>();
  const note = (name: unknown, kind: SceneFileImageName['kind'], path: string): void => {
    if (typeof name === 'string' && name !== '' && !found.has(name)) found.set(name, { name, kind, path });
  };
  // Only objects and arrays are queued, so a mesh's million numbers cost one scan and no paths.
  const pending: [object, string][] = [[json as object, 'scene']];
  const queue = (value: unknown, path: () => string): void => {
    if (typeof value === 'object' && value !== null) pending.push([value, path()]);
  };
  while (pending.length > 0) {
    const [value, path] = pending.pop()!;
    if (Array.isArray(value)) {
      for (let i = value.length - 1; i >= 0; i--) queue(value[i], () => `${path}[${i}]`);
      continue;
    }
    if (typeof value !== 'object' || value === null) continue;
    const f = value as Fields;
    note(f.image, 'texture', `${path}.image`);
    if (f.type === 'environment-light') note(f.equirectangular, 'environment', `${path}.equirectangular`);
    const keys = Object.keys(f);
    for (let i = keys.length - 1; i >= 0; i--) queue(f[keys[i]!], () => `${path}.${keys[i]}`);
  }
  return [...found.values()];
}

const DEFAULT_MAX_VERTICES = 1 << 20;

/**
 * Reads a scene file (parsed JSON). Throws `SceneFileError` naming the JSON path of
 * the first problem.
 */
export function loadScene(json: unknown, options: SceneFileOptions = {}): LoadedScene {
  const limit = options.maxVertices ?? DEFAULT_MAX_VERTICES;
  if (!Number.isInteger(limit) || limit < 0)
    throw new InvalidValueError('loadScene', 'maxVertices', `expected integer ≥ 0, got ${describe(limit)}`);
  return withVertexBudget(limit, () => new SceneLoader(options.images ?? {}).load(json));
}

/** Writes one scene; all state of one save. */
class SceneWriter {
  readonly #ids = new Map<SceneNode, string>();
  readonly #written = new Set<SceneNode>();
  /** Each skinned shape's skeleton under the name the file gives it in `skeletons`. */
  readonly skeletons = new Map<Skeleton, string>();

  constructor(scene: Scene, clips: readonly AnimationClip[] = []) {
    const seen = new Map<SceneNode, number>();
    const beacons: SceneNode[] = [];
    const referenced: SceneNode[] = [];
    // Joints and animated nodes: named by a skeleton or a clip, so they need ids.
    const driven: SceneNode[] = [];
    // Counted in traversal order by a loop (depth-first, children before later siblings), so any depth saves.
    const pending: SceneNode[] = [];
    const visit = (nodes: readonly SceneNode[]): void => {
      for (let i = nodes.length - 1; i >= 0; i--) pending.push(nodes[i]!);
      while (pending.length > 0) {
        const node = pending.pop()!;
        const n = (seen.get(node) ?? 0) + 1;
        seen.set(node, n);
        if (n > 1) continue;
        if (node instanceof PlacedLight && node.beacon) beacons.push(node.beacon);
        if (node instanceof ShadowRole) referenced.push(node.light);
        if (node instanceof Bumpmap) for (const light of node.lights ?? []) referenced.push(light);
        if (node instanceof Mirrored) referenced.push(node.mirror);
        if (node instanceof Shape && node.skeleton && !this.skeletons.has(node.skeleton)) {
          let name = node.skeleton.name || `skeleton-${this.skeletons.size + 1}`;
          while ([...this.skeletons.values()].includes(name)) name += "'";
          this.skeletons.set(node.skeleton, name);
          for (const joint of node.skeleton.joints) driven.push(joint);
        }
        // Indexed, not spread: a group of 200,000 children would overflow the argument list.
        const parts: SceneNode[] = [];
        if (node instanceof Group) for (const child of node.children) parts.push(child);
        if (node instanceof Shape) for (const attribute of node.attributes) parts.push(attribute);
        if (node instanceof TextureEdges && node.stroke instanceof Texture) parts.push(node.stroke);
        if (node instanceof Bumpmap) parts.push(node.normalMap);
        if (node instanceof PBRShading) for (const slot of PBR_MAPS) if (node.map(slot)) parts.push(node.map(slot)!);
        for (let i = parts.length - 1; i >= 0; i--) pending.push(parts[i]!);
      }
    };
    visit(scene.children);
    const sheet = scene.givenHighlightStyles;
    if (sheet) for (const style of sheet.styles) visit(sheet.get(style)!);
    for (const beacon of beacons) {
      if (!seen.has(beacon)) throw new SceneError(`cannot save: beacon ${beacon.label()} is not in the scene`);
    }
    for (const light of referenced) {
      if (!seen.has(light))
        throw new SceneError(
          `cannot save: ${light.label()}, named by a ShadowCasting, Shadowed, Mirrored or Bumpmap, is not in the scene`,
        );
    }
    for (const [skeleton] of this.skeletons) {
      for (const joint of skeleton.joints)
        if (!seen.has(joint))
          throw new SceneError(`cannot save: ${joint.label()}, a joint of ${skeleton.label()}, is not in the scene`);
    }
    for (const clip of clips) {
      for (const [k, channel] of clip.channels.entries()) {
        const driving = channel.path === 'value' ? propertyTarget(channel.target as AnimatedValue) : undefined;
        if (channel.path === 'value' && !(driving?.owner instanceof SceneNode))
          throw new SceneError(
            `cannot save: AnimationClip "${clip.name}" channels[${k}] drives ${(channel.target as AnimatedValue).label}, ${driving ? 'a property of an object that is not a scene node' : 'a value written by functions of its own'}; a scene file holds value channels made by propertyValue(node, property) of a node in the scene`,
          );
        const target = (driving?.owner ?? channel.target) as SceneNode;
        if (!seen.has(target))
          throw new SceneError(
            `cannot save: AnimationClip "${clip.name}" channels[${k}] drives ${channel.path === 'weights' && !(target instanceof Shape) ? 'an object that is not a shape' : target.label()}, which is not in the scene`,
          );
        driven.push(target);
      }
    }
    referenced.push(...driven);
    // Ids follow traversal order, so saving a loaded file again gives the same text.
    const used = new Set<string>();
    for (const [node, n] of seen) {
      if (n < 2 && !beacons.includes(node) && !referenced.includes(node)) continue;
      let id = node.name && !used.has(node.name) ? node.name : `${node.kind.toLowerCase()}-${used.size + 1}`;
      while (used.has(id)) id += "'";
      used.add(id);
      this.#ids.set(node, id);
    }
  }

  /** The node as JSON. Children are written by a loop in traversal order, so any depth of nesting saves. */
  node(root: SceneNode): JsonObject {
    let written: JsonObject | undefined;
    const pending: { node: SceneNode; put: (json: JsonObject) => void }[] = [
      { node: root, put: (json) => (written = json) },
    ];
    while (pending.length > 0) {
      const { node, put } = pending.pop()!;
      const json = this.#one(node);
      put(json);
      if (json.type === 'use') continue;
      if (node instanceof CSGOperation) {
        // Right pushed first, so the left operand is written (and takes its ids) first.
        pending.push({ node: node.right, put: (operand) => (json.right = operand) });
        pending.push({ node: node.left, put: (operand) => (json.left = operand) });
      } else if (node instanceof Group) {
        const children = json.children as JsonValue[];
        for (let i = node.children.length - 1; i >= 0; i--)
          pending.push({ node: node.children[i]!, put: (child) => children.push(child) });
      }
    }
    return written!;
  }

  /** One node, a group with its `children` still empty, a CSG operation with its operands still null. */
  #one(node: SceneNode): JsonObject {
    const id = this.#ids.get(node);
    if (id !== undefined && this.#written.has(node)) return { type: 'use', ref: id };
    this.#written.add(node);
    const head: JsonObject = { type: typeName(node) };
    if (id !== undefined) head.id = id;
    if (node.name) head.name = node.name;
    return { ...head, ...this.#body(node) };
  }

  #body(node: SceneNode): JsonObject {
    if (node instanceof Switch) return { active: node.active, children: [] };
    if (node instanceof CSGOperation) return { left: null, right: null };
    if (node instanceof CSGPrimitive) return { convexity: node.convexity, children: [] };
    if (node instanceof Group) return { children: [] };
    if (node instanceof Transform) return { matrix: Array.from(node.matrix) };
    if (node instanceof Shape) {
      const body: JsonObject = { geometry: saveGeometry(node.geometry) };
      if (node.attributes.length > 0) body.attributes = node.attributes.map((a) => this.node(a));
      if (node.skeleton) body.skeleton = this.skeletons.get(node.skeleton)!;
      const weights = node.morphWeights;
      if (weights.some((w, i) => w !== node.geometry.defaultMorphWeights[i])) body.morphWeights = Array.from(weights);
      return body;
    }
    if (node instanceof Material) {
      return {
        diffuse: [...node.diffuse],
        specular: [...node.specular],
        shininess: node.shininess,
        emissive: [...node.emissive],
        alpha: node.alpha,
        doubleSided: node.doubleSided,
      };
    }
    if (node instanceof Texture) {
      const source = node.source;
      const named = imageName(node);
      if (named !== undefined)
        return {
          image: named,
          colorSpace: node.colorSpace,
          wrap: typeof node.wrap === 'string' ? node.wrap : [...node.wrap],
          filter: node.filter,
          mipmaps: node.mipmaps,
        };
      if (!isTexturePixels(source)) {
        throw new SceneError(
          `cannot save ${node.label()}: its source is a browser image; the scene file holds RGBA8 pixels only`,
        );
      }
      return {
        width: source.width,
        height: source.height,
        data: Array.from(source.data),
        colorSpace: node.colorSpace,
        wrap: typeof node.wrap === 'string' ? node.wrap : [...node.wrap],
        filter: node.filter,
        mipmaps: node.mipmaps,
      };
    }
    if (node instanceof EnvironmentLight) {
      const body: JsonObject = { color: [...node.color], intensity: node.intensity, cubeSize: node.cubeSize };
      const image = node.equirectangular;
      const named = imageName(node);
      if (named !== undefined) body.equirectangular = named;
      else if (image) body.equirectangular = { width: image.width, height: image.height, data: Array.from(image.data) };
      if (node.capture) body.capture = { position: [...node.capture.position] };
      return body;
    }
    if (node instanceof Light) return this.#light(node);
    if (node instanceof Silhouette) return { color: [...node.color], width: node.width };
    if (node instanceof Halo) return { color: [...node.color], width: node.width, opacity: node.opacity };
    if (node instanceof TextureEdges) {
      return {
        stroke: node.stroke instanceof Texture ? this.node(node.stroke) : node.stroke,
        color: [...node.color],
        width: node.width,
        period: node.period,
        creaseAngle: node.creaseAngle,
        silhouettes: node.silhouettes,
      };
    }
    if (node instanceof Highlight) return { style: node.style };
    if (node instanceof ToonShading) return { bands: node.bands };
    if (node instanceof CSGPartialProduct) return {};
    if (node instanceof CSGComplement) return { operation: node.operation, convexity: node.convexity };
    if (node instanceof Bumpmap)
      return {
        normalMap: this.node(node.normalMap),
        strength: node.strength,
        ...(node.lights ? { lights: node.lights.map((l) => this.#ids.get(l)!) } : {}),
      };
    if (node instanceof PBRShading) {
      const fields: JsonObject = {
        metallic: node.metallic,
        roughness: node.roughness,
        occlusionStrength: node.occlusionStrength,
        emissiveStrength: node.emissiveStrength,
        normalScale: node.normalScale,
      };
      if (node.alphaCutoff !== undefined) fields.alphaCutoff = node.alphaCutoff;
      if (node.unlit) fields.unlit = true;
      if (node.uvs1Maps.length > 0) fields.uvs1Maps = [...node.uvs1Maps];
      for (const slot of PBR_MAPS) if (node.map(slot)) fields[slot] = this.node(node.map(slot)!);
      return fields;
    }
    if (node instanceof Alternative) return { alternative: node.alternativeId, alpha: node.alpha };
    if (node instanceof GoochShading)
      return { warm: [...node.warm], cool: [...node.cool], alpha: node.alpha, beta: node.beta };
    if (node instanceof HatchingShading) return { ink: [...node.ink], paper: [...node.paper], spacing: node.spacing };
    if (node instanceof EdgeEnhancement) {
      return {
        color: [...node.color],
        width: node.width,
        depthThreshold: node.depthThreshold,
        normalThreshold: node.normalThreshold,
      };
    }
    if (node instanceof ShadowRole) return { light: this.#ids.get(node.light)! };
    if (node instanceof Mirrored) return { mirror: this.#ids.get(node.mirror)! };
    if (node instanceof EnvironmentMirror)
      return { brightness: node.brightness, color: [...node.color], size: node.size };
    if (node instanceof PlanarMirror) {
      const common = { brightness: node.brightness, color: [...node.color], technique: node.technique };
      return node.background ? { ...common, background: [...node.background] } : common;
    }
    throw new SceneError(`cannot save ${node.label()}: the scene file has no type for ${node.kind}`);
  }

  /** The file's `skeletons`: joints by id. */
  skeletonsJson(): JsonObject {
    const json: JsonObject = {};
    for (const [skeleton, name] of this.skeletons) {
      const inverse: number[] = [];
      for (let j = 0; j < skeleton.joints.length; j++) inverse.push(...skeleton.inverseBindMatrix(j));
      json[name] = {
        joints: skeleton.joints.map((joint) => this.#ids.get(joint)!),
        parents: [...skeleton.parents],
        inverseBindMatrices: inverse,
      };
    }
    return json;
  }

  /** A clip as an entry of `animations`, its channels' targets by id. */
  clip(clip: AnimationClip): JsonObject {
    return {
      name: clip.name,
      duration: clip.duration,
      channels: clip.channels.map((channel) => {
        const driving = channel.path === 'value' ? propertyTarget(channel.target as AnimatedValue)! : undefined;
        return {
          target: this.#ids.get((driving?.owner ?? channel.target) as SceneNode)!,
          path: channel.path,
          ...(driving ? { property: driving.property } : {}),
          sampler: {
            times: Array.from(channel.sampler.times),
            values: Array.from(channel.sampler.values),
            interpolation: channel.sampler.interpolation,
          },
        };
      }),
    };
  }

  highlightStyles(sheet: HighlightStyles): JsonObject {
    const json: JsonObject = {};
    for (const style of sheet.styles) json[style] = sheet.get(style)!.map((a) => this.node(a));
    return json;
  }

  #light(light: Light): JsonObject {
    const body: JsonObject = { color: [...light.color], intensity: light.intensity };
    if (light instanceof PointLight)
      Object.assign(body, { position: [...light.position], range: light.range, decay: light.decay });
    if (light instanceof DirectionalLight || light instanceof SpotLight) body.direction = [...light.direction];
    if (light instanceof SpotLight) Object.assign(body, { angle: light.angle, penumbra: light.penumbra });
    if (light instanceof PlacedLight && light.beacon) body.beacon = this.#ids.get(light.beacon)!;
    if (light instanceof PlacedLight && light.shadow !== defaultShadowSettings) body.shadow = { ...light.shadow };
    return body;
  }
}

function typeName(node: SceneNode): string {
  if (node instanceof Switch) return 'switch';
  if (node instanceof CSGUnion) return 'csg-union';
  if (node instanceof CSGIntersection) return 'csg-intersection';
  if (node instanceof CSGSubtraction) return 'csg-subtraction';
  if (node instanceof CSGPrimitive) return 'csg-primitive';
  if (node instanceof CSGPartialProduct) return 'csg-partial-product';
  if (node instanceof CSGComplement) return 'csg-complement';
  if (node instanceof Group) return 'group';
  if (node instanceof Transform) return 'transform';
  if (node instanceof Shape) return 'shape';
  if (node instanceof Material) return 'material';
  if (node instanceof Texture) return 'texture';
  if (node instanceof AmbientLight) return 'ambient-light';
  if (node instanceof EnvironmentLight) return 'environment-light';
  if (node instanceof Silhouette) return 'silhouette';
  if (node instanceof Halo) return 'halo';
  if (node instanceof TextureEdges) return 'texture-edges';
  if (node instanceof Highlight) return 'highlight';
  if (node instanceof ToonShading) return 'toon-shading';
  if (node instanceof Bumpmap) return 'bumpmap';
  if (node instanceof PBRShading) return 'pbr-shading';
  if (node instanceof Alternative) return 'alternative';
  if (node instanceof GoochShading) return 'gooch-shading';
  if (node instanceof HatchingShading) return 'hatching-shading';
  if (node instanceof EdgeEnhancement) return 'edge-enhancement';
  if (node instanceof ShadowCasting) return 'shadow-casting';
  if (node instanceof Shadowed) return 'shadowed';
  if (node instanceof PlanarMirror) return 'planar-mirror';
  if (node instanceof EnvironmentMirror) return 'environment-mirror';
  if (node instanceof Mirrored) return 'mirrored';
  if (node instanceof DirectionalLight) return 'directional-light';
  if (node instanceof SpotLight) return 'spot-light';
  if (node instanceof PointLight) return 'point-light';
  throw new SceneError(`cannot save ${node.label()}: the scene file has no type for ${node.kind}`);
}

function saveEffect(effect: GlobalEffect): JsonObject {
  const entry = Object.entries(effectFileTypes).find(([, t]) => t.is(effect));
  if (!entry) throw new SceneError(`cannot save ${effect.label()}: the scene file has no type for ${effect.kind}`);
  return { type: entry[0], ...(effect.name ? { name: effect.name } : {}), ...entry[1].save(effect) };
}

function saveGeometry(mesh: Mesh): JsonObject {
  const recipe = mesh.generator;
  if (recipe) {
    const json: JsonObject = { type: recipe.type, ...recipe.options };
    if (mesh.name !== recipe.type) json.name = mesh.name;
    return json;
  }
  const json: JsonObject = { type: 'mesh' };
  if (mesh.name) json.name = mesh.name;
  json.positions = Array.from(mesh.positions);
  if (mesh.normals) json.normals = Array.from(mesh.normals);
  if (mesh.uvs) json.uvs = Array.from(mesh.uvs);
  if (mesh.uvs1) json.uvs1 = Array.from(mesh.uvs1);
  if (mesh.tangents) json.tangents = Array.from(mesh.tangents);
  if (mesh.colors) json.colors = Array.from(mesh.colors);
  if (mesh.indices) json.indices = Array.from(mesh.indices);
  if (!mesh.isSurface) json.primitive = mesh.primitive;
  if (mesh.primitive === 'points' && mesh.pointSize !== 1) json.pointSize = mesh.pointSize;
  if (mesh.spriteUvTransform !== IDENTITY_SPRITE_UVS) json.spriteUvTransform = [...mesh.spriteUvTransform];
  if (mesh instanceof Facet) json.facet = true;
  if (mesh.morphTargets.length > 0) {
    json.morphTargets = mesh.morphTargets.map((t) => {
      const target: JsonObject = { positions: Array.from(t.positions) };
      if (t.normals) target.normals = Array.from(t.normals);
      if (t.tangents) target.tangents = Array.from(t.tangents);
      return target;
    });
    if (mesh.defaultMorphWeights.some((w) => w !== 0)) json.morphWeights = Array.from(mesh.defaultMorphWeights);
  }
  if (mesh.skin) json.skin = { joints: Array.from(mesh.skin.joints), weights: Array.from(mesh.skin.weights) };
  return json;
}

function saveCamera(camera: Camera): JsonObject {
  const json: JsonObject = { type: camera.orthographic ? 'orthographic' : 'perspective' };
  if (camera.name) json.name = camera.name;
  Object.assign(json, {
    position: [...camera.position],
    target: [...camera.target],
    up: [...camera.up],
    near: camera.near,
    far: camera.far,
  });
  if (camera instanceof PerspectiveCamera) json.fovY = camera.fovY;
  if (camera instanceof OrthographicCamera) {
    Object.assign(json, {
      left: camera.left,
      right: camera.right,
      bottom: camera.bottom,
      top: camera.top,
      adaptToAspect: camera.adaptToAspect,
    });
  }
  return json;
}

/**
 * Writes a scene (and camera, and animation clips) as a JSON object that `loadScene`
 * reads back to an equivalent scene: shared nodes are written once with an `id` and
 * then `use`d, beacons, joints and animated nodes get ids, skinned shapes' skeletons
 * go to `skeletons`, the clips to `animations`, generated meshes are written as their
 * generator call. Throws `SceneError` for what the format cannot hold (browser images,
 * unknown node kinds, a joint or animated node outside the scene).
 */
export function saveScene(scene: Scene, camera?: Camera, clips: readonly AnimationClip[] = []): JsonObject {
  const writer = new SceneWriter(scene, clips);
  const json: JsonObject = {};
  if (scene.name) json.name = scene.name;
  json.background = [...scene.background];
  if (camera) json.camera = saveCamera(camera);
  if (scene.effects.length > 0) json.effects = scene.effects.map(saveEffect);
  if (scene.transparency !== defaultTransparencySettings) json.transparency = { ...scene.transparency };
  json.children = scene.children.map((c) => writer.node(c));
  if (writer.skeletons.size > 0) json.skeletons = writer.skeletonsJson();
  if (clips.length > 0) json.animations = clips.map((clip) => writer.clip(clip));
  // After the children, as the loader reads it; a scene that was given no sheet uses the defaults, and saving leaves it so.
  const sheet = scene.givenHighlightStyles;
  const styles = sheet && writer.highlightStyles(sheet);
  if (
    styles &&
    JSON.stringify(styles) !== JSON.stringify(new SceneWriter(new Scene()).highlightStyles(HighlightStyles.defaults()))
  )
    json.highlightStyles = styles;
  return json;
}
