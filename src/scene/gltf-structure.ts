/**
 * The glTF 2.0 structure the reader dereferences, checked before it runs: every
 * index in range and of the right kind, every number, array and object where the
 * format puts one. The reader itself assumes a valid file and fails on a broken one
 * with its own internals' messages ("reading 'getParentNode'"); these checks name the
 * item and the field instead.
 */
import { GLTFImportError } from './gltf-errors.js';

/** A JSON object of the file. */
export type Json = Record<string, unknown>;

/** Whether a JSON value is an object (not an array or null). */
export function isObject(value: unknown): value is Json {
  return typeof value === 'object' && value !== null && !Array.isArray(value);
}

/** `nodes[3] "wheel"` or `nodes[3]`: how messages name an item of the file. */
export function subjectOf(kind: string, index: number, name: unknown): string {
  return typeof name === 'string' && name !== '' ? `${kind}[${index}] "${name}"` : `${kind}[${index}]`;
}

/** What a field must hold. */
type Rule =
  | 'integer'
  | 'number'
  | 'string'
  | 'boolean'
  | 'object'
  | 'strings'
  | { readonly index: string }
  | { readonly indices: string }
  | { readonly numbers: number }
  | { readonly oneOf: readonly (string | number)[] }
  | { readonly fields: Schema; readonly required?: readonly string[] }
  | { readonly listOf: Schema; readonly required?: readonly string[] }
  | { readonly mapOf: Rule };

/** Fields of an object and their rules; fields not listed are not checked. */
type Schema = Readonly<Record<string, Rule>>;

const textureInfo: Rule = {
  fields: { index: { index: 'textures' }, texCoord: 'integer', scale: 'number', strength: 'number' },
  required: ['index'],
};

const TOP_LEVEL: Readonly<Record<string, Schema>> = {
  accessors: {
    bufferView: { index: 'bufferViews' },
    byteOffset: 'integer',
    componentType: { oneOf: [5120, 5121, 5122, 5123, 5125, 5126] },
    normalized: 'boolean',
    count: 'integer',
    type: { oneOf: ['SCALAR', 'VEC2', 'VEC3', 'VEC4', 'MAT2', 'MAT3', 'MAT4'] },
    max: { numbers: 0 },
    min: { numbers: 0 },
    sparse: {
      fields: {
        count: 'integer',
        indices: { fields: { bufferView: { index: 'bufferViews' }, byteOffset: 'integer', componentType: 'integer' } },
        values: { fields: { bufferView: { index: 'bufferViews' }, byteOffset: 'integer' } },
      },
    },
  },
  animations: {
    channels: {
      listOf: {
        sampler: 'integer',
        target: { fields: { node: { index: 'nodes' }, path: 'string' }, required: ['path'] },
      },
      required: ['sampler', 'target'],
    },
    samplers: {
      listOf: { input: { index: 'accessors' }, output: { index: 'accessors' }, interpolation: 'string' },
      required: ['input', 'output'],
    },
  },
  buffers: { uri: 'string', byteLength: 'integer' },
  bufferViews: {
    buffer: { index: 'buffers' },
    byteOffset: 'integer',
    byteLength: 'integer',
    byteStride: 'integer',
    target: 'integer',
  },
  cameras: {
    type: { oneOf: ['perspective', 'orthographic'] },
    perspective: { fields: { aspectRatio: 'number', yfov: 'number', zfar: 'number', znear: 'number' } },
    orthographic: { fields: { xmag: 'number', ymag: 'number', zfar: 'number', znear: 'number' } },
  },
  images: { uri: 'string', mimeType: 'string', bufferView: { index: 'bufferViews' } },
  materials: {
    pbrMetallicRoughness: {
      fields: {
        baseColorFactor: { numbers: 4 },
        baseColorTexture: textureInfo,
        metallicFactor: 'number',
        roughnessFactor: 'number',
        metallicRoughnessTexture: textureInfo,
      },
    },
    normalTexture: textureInfo,
    occlusionTexture: textureInfo,
    emissiveTexture: textureInfo,
    emissiveFactor: { numbers: 3 },
    alphaMode: { oneOf: ['OPAQUE', 'MASK', 'BLEND'] },
    alphaCutoff: 'number',
    doubleSided: 'boolean',
    extensions: {
      fields: { KHR_materials_emissive_strength: { fields: { emissiveStrength: 'number' } } },
    },
  },
  meshes: {
    primitives: {
      listOf: {
        attributes: { mapOf: { index: 'accessors' } },
        indices: { index: 'accessors' },
        material: { index: 'materials' },
        mode: { oneOf: [0, 1, 2, 3, 4, 5, 6] },
        targets: { listOf: {} },
      },
      required: ['attributes'],
    },
    weights: { numbers: 0 },
  },
  nodes: {
    camera: { index: 'cameras' },
    children: { indices: 'nodes' },
    skin: { index: 'skins' },
    matrix: { numbers: 16 },
    mesh: { index: 'meshes' },
    rotation: { numbers: 4 },
    scale: { numbers: 3 },
    translation: { numbers: 3 },
    weights: { numbers: 0 },
    extensions: { fields: { KHR_lights_punctual: { fields: { light: 'integer' } } } },
  },
  samplers: { magFilter: 'integer', minFilter: 'integer', wrapS: 'integer', wrapT: 'integer' },
  scenes: { nodes: { indices: 'nodes' } },
  skins: { inverseBindMatrices: { index: 'accessors' }, skeleton: { index: 'nodes' }, joints: { indices: 'nodes' } },
  textures: { sampler: { index: 'samplers' }, source: { index: 'images' } },
};

/** Fields glTF requires of each top-level item (those the reader dereferences). */
const REQUIRED: Readonly<Record<string, readonly string[]>> = {
  accessors: ['componentType', 'count', 'type'],
  animations: ['channels', 'samplers'],
  bufferViews: ['buffer', 'byteLength'],
  cameras: ['type'],
  meshes: ['primitives'],
  skins: ['joints'],
};

const LIGHTS: Schema = {
  type: { oneOf: ['directional', 'point', 'spot'] },
  color: { numbers: 3 },
  intensity: 'number',
  range: 'number',
  spot: { fields: { innerConeAngle: 'number', outerConeAngle: 'number' } },
};

/** Throws `GLTFImportError` naming the first field of the file that breaks its rule. */
export function checkStructure(json: Json): void {
  const counts = new Map<string, number>();
  for (const key of Object.keys(TOP_LEVEL)) {
    const value = json[key];
    if (value === undefined) continue;
    if (!Array.isArray(value)) throw new GLTFImportError(key, 'is not an array');
    counts.set(key, value.length);
  }
  const check = (value: unknown, rule: Rule, subject: string): void => {
    if (value === undefined) return;
    const fail = (expected: string): never => {
      throw new GLTFImportError(subject, `is ${describe(value)}; expected ${expected}`);
    };
    if (rule === 'integer') {
      if (!Number.isInteger(value) || (value as number) < 0) fail('an integer ≥ 0');
    } else if (rule === 'number') {
      if (typeof value !== 'number' || !Number.isFinite(value)) fail('a finite number');
    } else if (rule === 'string' || rule === 'boolean') {
      if (typeof value !== rule) fail(`a ${rule}`);
    } else if (rule === 'strings') {
      if (!Array.isArray(value) || !value.every((v) => typeof v === 'string')) fail('an array of strings');
    } else if (rule === 'object') {
      if (!isObject(value)) fail('an object');
    } else if ('index' in rule) {
      const n = counts.get(rule.index) ?? 0;
      if (!Number.isInteger(value) || (value as number) < 0 || (value as number) >= n)
        fail(`the index of one of the file's ${n} ${rule.index}`);
    } else if ('indices' in rule) {
      if (!Array.isArray(value)) fail(`an array of ${rule.indices} indices`);
      (value as unknown[]).forEach((v, i) => {
        check(v, { index: rule.indices }, `${subject}[${i}]`);
      });
    } else if ('numbers' in rule) {
      const ok =
        Array.isArray(value) &&
        (rule.numbers === 0 || value.length === rule.numbers) &&
        value.every((v) => typeof v === 'number' && Number.isFinite(v));
      if (!ok) fail(rule.numbers === 0 ? 'an array of finite numbers' : `${rule.numbers} finite numbers`);
    } else if ('oneOf' in rule) {
      if (!rule.oneOf.includes(value as string | number))
        fail(`one of ${rule.oneOf.map((v) => JSON.stringify(v)).join(', ')}`);
    } else if ('fields' in rule) {
      if (!isObject(value)) fail('an object');
      checkObject(value as Json, rule.fields, subject, rule.required);
    } else if ('listOf' in rule) {
      if (!Array.isArray(value)) fail('an array');
      (value as unknown[]).forEach((item, i) => {
        if (!isObject(item)) throw new GLTFImportError(`${subject}[${i}]`, `is ${describe(item)}; expected an object`);
        checkObject(item, rule.listOf, `${subject}[${i}]`, rule.required);
      });
    } else if ('mapOf' in rule) {
      if (!isObject(value)) fail('an object');
      for (const [key, v] of Object.entries(value as Json)) check(v, rule.mapOf, `${subject}.${key}`);
    }
  };
  const checkObject = (object: Json, schema: Schema, subject: string, required: readonly string[] = []): void => {
    for (const field of required)
      if (object[field] === undefined) throw new GLTFImportError(`${subject}.${field}`, 'is missing; glTF requires it');
    for (const [field, rule] of Object.entries(schema)) check(object[field], rule, `${subject}.${field}`);
  };
  for (const [key, schema] of Object.entries(TOP_LEVEL)) {
    const items = json[key];
    if (!Array.isArray(items)) continue;
    items.forEach((item, i) => {
      if (!isObject(item)) throw new GLTFImportError(`${key}[${i}]`, `is ${describe(item)}; expected an object`);
      const subject = subjectOf(key, i, item.name);
      checkObject(item, schema, subject, REQUIRED[key]);
      if (key === 'images' && item.uri === undefined && item.bufferView === undefined)
        throw new GLTFImportError(subject, 'has neither a uri nor a bufferView; glTF requires one');
      // A camera carries the projection its type names.
      if (key === 'cameras' && !isObject(item[item.type as string]))
        throw new GLTFImportError(
          `${subject}.${String(item.type)}`,
          `is missing; a ${String(item.type)} camera needs it`,
        );
    });
  }
  check(json.scene, { index: 'scenes' }, 'scene');
  check(json.extensionsUsed, 'strings', 'extensionsUsed');
  check(json.extensionsRequired, 'strings', 'extensionsRequired');
  const lights = isObject(json.extensions) ? json.extensions.KHR_lights_punctual : undefined;
  if (lights !== undefined)
    check(lights, { fields: { lights: { listOf: LIGHTS, required: ['type'] } } }, 'KHR_lights_punctual');
  checkTrees(json);
}

/** glTF's nodes form disjoint trees: no node is the child of two parents or its own ancestor. */
function checkTrees(json: Json): void {
  const nodes = (Array.isArray(json.nodes) ? json.nodes : []) as Json[];
  const parent = new Map<number, number>();
  nodes.forEach((node, i) => {
    for (const child of (node.children as number[] | undefined) ?? []) {
      const earlier = parent.get(child);
      if (earlier !== undefined || child === i) {
        throw new GLTFImportError(
          `${subjectOf('nodes', i, node.name)}.children`,
          child === i
            ? 'lists the node itself'
            : `lists node ${child}, which is already a child of node ${earlier}; glTF nodes form trees`,
        );
      }
      parent.set(child, i);
    }
  });
  // Each node has one parent at most, so walking up from every node finds any loop;
  // a node once walked past is not walked again, which keeps this linear.
  const cleared = new Set<number>();
  for (const start of parent.keys()) {
    const walk = new Set<number>();
    for (let at: number | undefined = start; at !== undefined && !cleared.has(at); at = parent.get(at)) {
      if (walk.has(at))
        throw new GLTFImportError(
          subjectOf('nodes', at, nodes[at]?.name),
          'is its own ancestor; glTF nodes form trees',
        );
      walk.add(at);
    }
    for (const n of walk) cleared.add(n);
  }
}

function describe(value: unknown): string {
  if (value === null) return 'null';
  if (Array.isArray(value)) return `an array of ${value.length}`;
  if (typeof value === 'object') return 'an object';
  if (typeof value === 'string') return JSON.stringify(value.length > 40 ? `${value.slice(0, 40)}…` : value);
  return String(value);
}
