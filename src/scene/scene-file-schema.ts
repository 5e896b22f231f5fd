/**
 * A JSON Schema (draft 2020-12) of the scene file, built from the loader's own
 * vocabulary: its node, geometry, camera and global-effect types and the keys each
 * takes. Every key the loader accepts must have a value description here, so a key
 * added to the loader without one fails the generation instead of slipping past
 * editors. The schema checks structure, keys, value types, enumerations and simple
 * ranges; the loader checks the rest (references, texture sizes, mesh topology).
 */
import { effectFileTypes } from './global-effect-file-types.js';
import { type JsonObject, type JsonValue, sceneFileVocabulary } from './scene-file.js';
import { shadowFilterTaps, shadowTechniqueNames } from './shadow-settings.js';
import { strokePatterns } from './texture-edges.js';
import { MAX_PEEL_LAYERS, transparencyTechniqueNames } from './transparency-settings.js';

const ref = (name: string): JsonObject => ({ $ref: `#/$defs/${name}` });
const number = (description: string, extra: JsonObject = {}): JsonObject => ({ type: 'number', description, ...extra });
const positive = (description: string): JsonObject => number(description, { exclusiveMinimum: 0 });
const nonNegative = (description: string): JsonObject => number(description, { minimum: 0 });
const unit = (description: string): JsonObject => number(description, { minimum: 0, maximum: 1 });
const integer = (description: string, minimum: number, maximum?: number): JsonObject => ({
  type: 'integer',
  description,
  minimum,
  ...(maximum === undefined ? {} : { maximum }),
});
const boolean = (description: string): JsonObject => ({ type: 'boolean', description });
const string = (description: string): JsonObject => ({ type: 'string', description });
const choice = (description: string, values: readonly JsonValue[]): JsonObject => ({
  description,
  enum: [...values],
});
const numbers = (description: string, length?: number, item: JsonObject = { type: 'number' }): JsonObject => ({
  type: 'array',
  description,
  items: item,
  ...(length === undefined ? {} : { minItems: length, maxItems: length }),
});
const vector3 = (description: string): JsonObject => numbers(`${description} [x, y, z]`, 3);
const color3 = (description: string): JsonObject =>
  numbers(`${description}: sRGB [r, g, b], components in [0, 1]`, 3, { type: 'number', minimum: 0, maximum: 1 });
const color4 = (description: string): JsonObject =>
  numbers(`${description}: sRGB [r, g, b, a], components in [0, 1]`, 4, { type: 'number', minimum: 0, maximum: 1 });
const nodes = (description: string): JsonObject => ({ type: 'array', description, items: ref('node') });
const idOf = (what: string): JsonObject => string(`the \`id\` of the ${what}`);

/**
 * What each key's value is. A key is looked up as `type.key` first, then as `key`, so
 * one word may mean different things in different types (`width` of a box, of a line).
 */
const values: Record<string, JsonObject> = {
  type: string('the node type'),
  id: string('names this node so that `use`, `light`, `mirror` and `beacon` can refer to it'),
  name: string('a label shown in errors and `explain()`'),
  children: nodes('the nodes of the group, in order: an attribute or transform affects the siblings after it'),
  active: integer('index of the one child evaluated, or -1 for none; default 0', -1),
  translate: vector3('translation'),
  rotate: {
    type: 'object',
    description: 'rotation by `angle` radians about `axis`',
    properties: { angle: number('radians'), axis: vector3('non-zero rotation axis') },
    required: ['angle', 'axis'],
    additionalProperties: false,
  },
  scale: { description: 'scale factor, uniform or per axis', anyOf: [{ type: 'number' }, vector3('scale')] },
  matrix: numbers('a 4×4 matrix in column-major order (instead of translate/rotate/scale)', 16),
  geometry: ref('geometry'),
  'shape.material': {
    description: 'the shape’s material (the `type` may be left out) or a `use` of one',
    anyOf: [ref('material-shorthand'), ref('node-use')],
  },
  attributes: nodes('attributes that apply to this shape only'),
  diffuse: color3('diffuse colour'),
  specular: color3('specular colour'),
  shininess: nonNegative('Blinn-Phong exponent'),
  emissive: color3('emitted colour'),
  'material.alpha': unit('opacity; below 1 the shape is drawn transparent'),
  doubleSided: boolean('light and draw both faces'),
  image: string(
    'the name of an image file (PNG or JPEG) in place of width, height and data, shown upright; loadSceneFile and loadSceneFromURL read it relative to the scene file, loadScene takes it decoded in options.images',
  ),
  'texture.width': integer('width in pixels', 1),
  'texture.height': integer('height in pixels', 1),
  data: numbers('width × height × 4 RGBA bytes, row by row', undefined, { type: 'integer', minimum: 0, maximum: 255 }),
  colorSpace: choice('how the bytes are read; normal maps are "linear"', ['srgb', 'linear']),
  wrap: {
    description: 'what lies outside [0, 1]: one mode for both axes, or [u, v], one per axis',
    anyOf: [
      choice('both axes', ['repeat', 'clamp', 'mirror']),
      numbers('[u, v]', 2, choice('one axis', ['repeat', 'clamp', 'mirror'])),
    ],
  },
  filter: choice('texture filtering', ['linear', 'nearest']),
  mipmaps: boolean('build mipmaps'),
  color: color3('colour'),
  intensity: nonNegative('brightness; three.js intensities divided by π'),
  direction: vector3('non-zero direction the light shines in'),
  position: vector3('position'),
  range: nonNegative('distance beyond which the light has no effect; 0 for none'),
  decay: nonNegative('falloff exponent: 1/d^decay, default 2, 0 for none'),
  angle: positive('half-angle of the cone in radians'),
  penumbra: unit('fraction of the cone that fades out'),
  beacon: idOf('node whose place the light takes'),
  shadow: ref('shadow-settings'),
  light: idOf('light whose shadow is meant'),
  mirror: idOf('planar-mirror or environment-mirror whose reflection is meant'),
  brightness: unit('how much of the reflection shows'),
  'planar-mirror.color': color3('tint of the reflection'),
  'environment-mirror.color': color3('tint of the reflection'),
  background: color4('background colour'),
  technique: choice('how the reflection is rendered', ['auto', 'stencil', 'texture']),
  'environment-mirror.size': integer('cube-map face size in texels', 1),
  'silhouette.width': positive('line width in pixels'),
  'halo.width': positive('glow width in pixels'),
  opacity: unit('glow opacity at the shape'),
  stroke: {
    description: 'a stroke pattern name, or a texture (the `type` may be left out) or a `use` of one',
    anyOf: [choice('a stroke pattern', strokePatterns), ref('texture-shorthand'), ref('node-use')],
  },
  'texture-edges.width': positive('stroke width in pixels'),
  period: positive('stroke texture period in pixels'),
  creaseAngle: number('edges sharper than this angle (radians) are drawn', { minimum: 0, maximum: Math.PI }),
  silhouettes: boolean('draw silhouette edges too'),
  style: string('the highlight style named in the scene’s style sheet'),
  bands: integer('number of flat diffuse bands', 2, 8),
  normalMap: {
    description: 'a texture (colorSpace "linear", the `type` may be left out) or a `use` of one',
    anyOf: [ref('texture-shorthand'), ref('node-use')],
  },
  strength: nonNegative('bump strength'),
  lights: {
    type: 'array',
    description: 'the `id`s of the lights that see the bumps (default: every light)',
    items: idOf('directional, point or spot light'),
    minItems: 1,
  },
  metallic: unit('0 for a dielectric, 1 for a metal'),
  roughness: unit('microfacet roughness: 0 mirror-like, 1 fully rough'),
  metallicRoughnessMap: {
    description:
      'glTF metallic-roughness texture (B metallic, G roughness; the `type` may be left out) or a `use` of one',
    anyOf: [ref('texture-shorthand'), ref('node-use')],
  },
  occlusionMap: {
    description: 'ambient-occlusion texture (R; the `type` may be left out) or a `use` of one',
    anyOf: [ref('texture-shorthand'), ref('node-use')],
  },
  occlusionStrength: unit('how much of the occlusion map applies'),
  emissiveMap: {
    description: 'emitted-colour texture (sRGB; the `type` may be left out) or a `use` of one',
    anyOf: [ref('texture-shorthand'), ref('node-use')],
  },
  emissiveStrength: nonNegative('factor on the emitted colour'),
  normalScale: number('factor on the normal map’s x and y', { minimum: 0, maximum: 8 }),
  alphaCutoff: unit('alpha below which the surface is cut away (glTF MASK)'),
  unlit: boolean('show the base colour whatever the lights (glTF KHR_materials_unlit)'),
  uvs1Maps: {
    type: 'array',
    description: "the maps placed by the mesh's second uv set (uvs1, glTF TEXCOORD_1) instead of its uvs",
    items: choice('a map name', ['metallicRoughnessMap', 'occlusionMap', 'emissiveMap', 'normalMap']),
  },
  'csg-union.left': ref('csg-operand'),
  'csg-union.right': ref('csg-operand'),
  'csg-intersection.left': ref('csg-operand'),
  'csg-intersection.right': ref('csg-operand'),
  'csg-subtraction.left': ref('csg-operand'),
  'csg-subtraction.right': ref('csg-operand'),
  convexity: integer('the most front faces a ray through the primitive can cross', 1, 64),
  operation: choice('what the complement does', ['intersection', 'subtraction']),
  warm: color3('warm tone'),
  cool: color3('cool tone'),
  'gooch-shading.alpha': unit('how much of the diffuse colour the warm tone takes'),
  beta: unit('how much of the diffuse colour the cool tone takes'),
  ink: color3('ink colour'),
  paper: color3('paper colour'),
  spacing: number('hatching line spacing in pixels', { minimum: 3, maximum: 64 }),
  'edge-enhancement.width': positive('line width in pixels'),
  depthThreshold: nonNegative('depth jump that makes a line'),
  normalThreshold: nonNegative('normal change that makes a line'),
  alternative: string('the design alternative this shape belongs to'),
  'alternative.alpha': unit('opacity of the alternative'),
  ref: idOf('node used again here'),
  // geometry
  size: positive('edge length of all three sides'),
  width: positive('extent along x'),
  height: positive('extent along y'),
  depth: positive('extent along z'),
  radius: positive('radius'),
  tube: positive('radius of the tube'),
  widthSegments: integer('segments around', 1),
  heightSegments: integer('segments from pole to pole or along y', 1),
  radialSegments: integer('segments around', 3),
  tubularSegments: integer('segments along the tube', 3),
  capped: boolean('close the ends'),
  positions: numbers('x, y, z per vertex'),
  normals: numbers('x, y, z per vertex'),
  uvs: numbers('u, v per vertex'),
  uvs1: numbers('a second set of u, v per vertex, for the maps a PBRShading places by uvs1Maps'),
  tangents: numbers('x, y, z, w per vertex'),
  colors: numbers('linear r, g, b, a per vertex, multiplied into the diffuse colour and alpha'),
  indices: numbers(
    'three vertex indices per triangle (two per segment for lines, one per point for points)',
    undefined,
    {
      type: 'integer',
      minimum: 0,
    },
  ),
  'mesh.primitive': choice('what the mesh draws; default triangles. Lines (1 px) and points are drawn unlit', [
    'triangles',
    'lines',
    'points',
  ]),
  pointSize: {
    type: 'number',
    exclusiveMinimum: 0,
    description: 'diameter of each point in pixels, for primitive points; default 1',
  },
  spriteUvTransform: numbers(
    'for points without uvs: the uvs of each point’s square (x right, y up, 0…1) as [a, b, c, d, e, f], u = a·x + c·y + e, v = b·x + d·y + f; default [1, 0, 0, 1, 0, 0]',
    6,
  ),
  facet: boolean('the mesh is a planar facet (a mirror surface)'),
  morphTargets: {
    type: 'array',
    description: 'per-vertex deltas blended by the shape’s morph weights',
    items: ref('morph-target'),
  },
  'mesh.morphWeights': numbers('one weight per morph target where a shape gives none; default all 0'),
  skin: ref('skin'),
  'morph-target.positions': numbers('position deltas, x, y, z per vertex'),
  'morph-target.normals': numbers('normal deltas, x, y, z per vertex'),
  'morph-target.tangents': numbers('tangent deltas (the handedness stays), x, y, z per vertex'),
  'skin.joints': numbers('4 or 8 joint indices per vertex, into the joints of the shape’s skeleton', undefined, {
    type: 'integer',
    minimum: 0,
  }),
  'skin.weights': numbers('as many weights per vertex as joints, ≥ 0; each vertex’s are scaled to sum to 1'),
  'shape.skeleton': string('the name of the skeleton in the scene’s `skeletons` that poses the mesh’s skin'),
  'shape.morphWeights': numbers('one weight per morph target of the mesh'),
  // skeletons and animations
  'skeleton.joints': {
    type: 'array',
    description: 'the `id`s of the transforms that are the joints, in the order the skin indexes them',
    items: idOf('transform'),
    minItems: 1,
  },
  parents: numbers('for each joint the index of its parent joint, or -1 for a root; default all roots', undefined, {
    type: 'integer',
    minimum: -1,
  }),
  inverseBindMatrices: numbers('16 numbers (column-major) per joint: bind-pose mesh space → joint space'),
  'animation.name': string('the clip’s name, shown in errors; default its place, e.g. "animations[0]"'),
  duration: nonNegative('length in seconds; default the time of the last key'),
  channels: { type: 'array', description: 'the animated properties', items: ref('channel') },
  'channel.target': idOf(
    'transform (translation, rotation, scale), shape with morph targets (weights) or any node (value) driven',
  ),
  'channel.path': choice('the property driven', ['translation', 'rotation', 'scale', 'weights', 'value']),
  'channel.property': string(
    'for a value channel: the node’s property it drives, a number or an array of numbers, e.g. "intensity" of a light or "diffuse" of a material',
  ),
  sampler: ref('sampler'),
  times: numbers('key times in seconds, ≥ 0 and strictly increasing'),
  values: numbers(
    '3 (translation, scale), 4 (rotation, a unit quaternion [x, y, z, w]), one per morph target (weights) or the property’s length (value) per key; CUBICSPLINE: in-tangent, value, out-tangent per key',
  ),
  interpolation: choice('how keys are interpolated, as in glTF; default LINEAR', ['STEP', 'LINEAR', 'CUBICSPLINE']),
  // environment lights
  'environment-light.color': color3('tint of the radiance'),
  'environment-light.intensity': nonNegative('factor on the radiance'),
  equirectangular: {
    description:
      'the radiance: inline, or the name of a Radiance .hdr file, read as a texture’s image is (loadSceneFile, loadSceneFromURL, or loadScene’s options.images)',
    anyOf: [ref('equirectangular'), { type: 'string' }],
  },
  capture: ref('capture'),
  cubeSize: choice('texels per side of the prefiltered cube map’s largest face', [32, 64, 128, 256, 512, 1024]),
  'equirectangular.width': integer('texels per row (360° of longitude)', 1),
  'equirectangular.height': integer('rows (180° of latitude), the top row looking up (+y)', 1),
  'equirectangular.data': numbers(
    'linear radiance, RGB or RGBA per texel (alpha ignored), rows top to bottom',
    undefined,
    {
      type: 'number',
      minimum: 0,
    },
  ),
  'capture.position': vector3('the point the scene is captured from, in the frame where the light stands'),
  // cameras
  target: vector3('the point looked at'),
  up: vector3('the up direction'),
  near: positive('near plane distance'),
  far: positive('far plane distance'),
  fovY: positive('vertical field of view in radians'),
  left: number('left edge of the view volume'),
  right: number('right edge of the view volume'),
  bottom: number('bottom edge of the view volume'),
  top: number('top edge of the view volume'),
  adaptToAspect: boolean('widen left/right to the canvas aspect'),
  // the scene
  $schema: string(
    'where editors find this schema, e.g. "./node_modules/effectgraph/schema/effectgraph-scene.schema.json"',
  ),
  camera: ref('camera'),
  effects: { type: 'array', description: 'global effects, applied in order', items: ref('effect') },
  transparency: ref('transparency-settings'),
  highlightStyles: {
    type: 'object',
    description: 'style name → the silhouette, halo and texture-edges nodes it stands for',
    additionalProperties: nodes('the physical highlights of the style'),
  },
  skeletons: {
    type: 'object',
    description: 'skeleton name → its joints, parents and inverse bind matrices; a shape’s `skeleton` names one',
    additionalProperties: ref('skeleton'),
  },
  animations: {
    type: 'array',
    description: 'animation clips driving the file’s transforms and morph weights, played by an AnimationPlayer',
    items: ref('animation'),
  },
  // global effects
  amount: unit('strength of the filter'),
  aperture: nonNegative('lens radius'),
  focusDistance: positive('distance of the sharp plane'),
  'depth-of-field.mode': choice('how depth of field is computed', ['accumulation', 'image']),
  'motion-blur.mode': choice('how motion blur is computed', ['accumulation', 'geometry']),
  'stereo.mode': choice('how the two eyes are shown', ['anaglyph', 'side-by-side']),
  samples: integer('sub-frames', 1),
  progressive: boolean('add samples over frames while the scene stands still'),
  maxSamples: integer('the most samples a progressive effect takes', 1),
  eyeSeparation: nonNegative('distance between the eyes'),
  convergence: positive('distance at which the eyes converge'),
  shutter: nonNegative('shutter time'),
  'blur.radius': positive('blur radius in pixels'),
  'depth-edges.color': color4('line colour'),
  threshold: nonNegative('depth jump that makes a line'),
  operator: choice('tone-mapping operator', ['aces', 'reinhard', 'agx', 'neutral']),
  exposure: positive('exposure factor'),
};

const shadowSettings: JsonObject = {
  type: 'object',
  description: 'how the light’s shadow is computed',
  properties: {
    technique: choice('shadow technique', shadowTechniqueNames),
    mapSize: choice('shadow-map size in texels (a power of two)', [256, 512, 1024, 2048, 4096, 8192]),
    filterTaps: choice('percentage-closer filter taps', shadowFilterTaps),
    slopeBias: number('depth bias by slope', { minimum: 0, maximum: 16 }),
    normalBias: number('bias along the normal in texels', { minimum: 0, maximum: 16 }),
    lightSize: nonNegative('size of the light for soft shadows'),
  },
  additionalProperties: false,
};

const transparencySettings: JsonObject = {
  type: 'object',
  description: 'how shapes with material alpha below 1 are drawn',
  properties: {
    technique: choice('transparency technique', transparencyTechniqueNames),
    layers: {
      description: 'depth layers peeled per frame, or "adaptive"',
      anyOf: [integer('layers', 1, MAX_PEEL_LAYERS), { const: 'adaptive' }],
    },
    maxLayers: integer('the most layers adaptive peeling takes', 1, MAX_PEEL_LAYERS),
  },
  additionalProperties: false,
};

/** Parts of a scene file that are objects of their own but not nodes, with what each is. */
export const SCENE_PARTS = [
  'skeleton',
  'animation',
  'channel',
  'sampler',
  'morph-target',
  'skin',
  'equirectangular',
  'capture',
] as const;

const PART_DESCRIPTIONS: Record<(typeof SCENE_PARTS)[number], string> = {
  skeleton: 'an entry of the scene’s `skeletons`: the joints that pose skinned shapes',
  animation: 'an entry of the scene’s `animations`: a clip, its channels played together',
  channel: 'one animated property of one node',
  sampler: 'the keys of a channel, interpolated as glTF defines it',
  'morph-target': 'one morph target of a mesh',
  skin: 'the joints and weights of each vertex of a mesh',
  equirectangular: 'a latitude-longitude image of linear radiance; the centre column looks along −z',
  capture: 'an environment captured from the scene on the GPU',
};

function valueSchema(type: string, key: string): JsonObject {
  const value = values[`${type}.${key}`] ?? values[key];
  if (!value) throw new Error(`scene-file schema: no value description for "${key}" of "${type}"`);
  return value;
}

/** An object schema for one type of the loader's vocabulary. */
function entry(type: string, keys: readonly string[], typeRequired = true): JsonObject {
  const properties: JsonObject = {};
  for (const key of keys) properties[key] = key === 'type' ? { const: type } : valueSchema(type, key);
  return {
    type: 'object',
    properties,
    ...(typeRequired ? { required: ['type'] } : {}),
    additionalProperties: false,
  };
}

/** The JSON Schema (draft 2020-12) of effectgraph scene files. */
export function sceneFileSchema(): JsonObject {
  const { nodeTypes, geometryTypes, cameraTypes, keys } = sceneFileVocabulary;
  const defs: JsonObject = {};
  for (const type of nodeTypes) defs[`node-${type}`] = entry(type, keys[type]!);
  defs.node = { description: 'a scene node', anyOf: nodeTypes.map((t) => ref(`node-${t}`)) };
  defs['material-shorthand'] = entry('material', keys.material!, false);
  defs['texture-shorthand'] = entry('texture', keys.texture!, false);
  defs['csg-operand'] = {
    description: 'a csg-primitive, a CSG operation, or a `use` of one',
    anyOf: ['csg-primitive', 'csg-union', 'csg-intersection', 'csg-subtraction', 'use'].map((t) => ref(`node-${t}`)),
  };
  for (const type of geometryTypes) defs[`geometry-${type}`] = entry(type, keys[type]!);
  defs.geometry = { description: 'a shape’s geometry', anyOf: geometryTypes.map((t) => ref(`geometry-${t}`)) };
  for (const type of cameraTypes) defs[`camera-${type}`] = entry(type, keys[type]!);
  defs.camera = { description: 'the camera', anyOf: cameraTypes.map((t) => ref(`camera-${t}`)) };
  const effectTypes = Object.keys(effectFileTypes);
  for (const type of effectTypes)
    defs[`effect-${type}`] = entry(type, ['type', 'name', ...effectFileTypes[type]!.keys]);
  defs.effect = { description: 'a global effect', anyOf: effectTypes.map((t) => ref(`effect-${t}`)) };
  for (const part of SCENE_PARTS)
    defs[part] = { ...entry(part, keys[part]!, false), description: PART_DESCRIPTIONS[part] };
  defs['shadow-settings'] = shadowSettings;
  defs['transparency-settings'] = transparencySettings;
  const scene = entry('scene', keys.scene!, false);
  return {
    $schema: 'https://json-schema.org/draft/2020-12/schema',
    title: 'effectgraph scene file',
    description:
      'A scene for effectgraph: nodes, attributes, lights, effects and a camera. Load it with loadScene or render it with `effectgraph render`.',
    ...scene,
    $defs: defs,
  };
}
