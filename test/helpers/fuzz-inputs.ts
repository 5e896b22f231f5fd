/**
 * Seeded inputs for the fuzz tests: a small PRNG and mutations of JSON documents
 * that keep them JSON (values swapped for odd ones, keys dropped or added, subtrees
 * copied, types exchanged), so that every input reaches the loaders' checks.
 */

/** mulberry32: a fast 32-bit PRNG, good enough to pick mutations. */
export function random(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

type Json = null | boolean | number | string | Json[] | { [key: string]: Json };

/** Names a loader looks up in tables, and names that are properties of every object. */
const PROTOTYPE_NAMES = ['constructor', '__proto__', 'toString', 'hasOwnProperty', 'valueOf', 'length'];

/** Values that are valid JSON and wrong, or right, almost anywhere. */
const ODD_VALUES: Json[] = [
  null,
  true,
  false,
  0,
  -1,
  1,
  0.5,
  -0.5,
  2,
  3,
  255,
  256,
  65536,
  1e9,
  -1e9,
  1e308,
  -1e308,
  5e-324,
  1e-7,
  1.5,
  '',
  'x',
  '0',
  'sun',
  ...PROTOTYPE_NAMES,
  [],
  [0],
  [1, 2],
  [0, 0, 0],
  [1, 1, 1],
  [0, 0, 0, 0],
  [1e308, 1e308, 1e308],
  [-1, 0, 0],
  {},
  { type: 'box' },
];

/** Picks one element. */
export function pick<T>(rng: () => number, list: readonly T[]): T {
  return list[Math.floor(rng() * list.length)]!;
}

function clone(value: Json): Json {
  return JSON.parse(JSON.stringify(value)) as Json;
}

/** Every object and array inside `root` with the key that leads to it (root first). */
function containers(root: Json): (Json[] | { [key: string]: Json })[] {
  const found: (Json[] | { [key: string]: Json })[] = [];
  const pending: Json[] = [root];
  while (pending.length > 0) {
    const value = pending.pop()!;
    if (value === null || typeof value !== 'object') continue;
    found.push(value);
    pending.push(...(Array.isArray(value) ? value : Object.values(value)));
  }
  return found;
}

/**
 * One to four mutations of a copy of `document`. `types` are the type names the
 * format knows (swapping them in makes inputs that pass the type check and fail
 * later); `keys` are its known keys.
 */
export function mutate(document: Json, rng: () => number, types: readonly string[], keys: readonly string[]): Json {
  const root = clone(document);
  const count = 1 + Math.floor(rng() * 4);
  for (let m = 0; m < count; m++) {
    const all = containers(root);
    const target = pick(rng, all);
    const entries = Array.isArray(target) ? target.map((_, i) => String(i)) : Object.keys(target);
    const key = entries.length > 0 ? pick(rng, entries) : undefined;
    const get = (k: string): Json => (Array.isArray(target) ? target[Number(k)]! : target[k]!);
    const set = (k: string, v: Json): void => {
      if (Array.isArray(target)) target[Number(k)] = v;
      // Defined, so that `__proto__` becomes an own key as JSON.parse would make it.
      else Object.defineProperty(target, k, { value: v, enumerable: true, writable: true, configurable: true });
    };
    switch (Math.floor(rng() * 9)) {
      case 0:
        if (key !== undefined) set(key, clone(pick(rng, ODD_VALUES)));
        break;
      case 1:
        if (key !== undefined && !Array.isArray(target)) delete target[key];
        else if (key !== undefined && Array.isArray(target)) target.splice(Number(key), 1);
        break;
      case 2:
        if (!Array.isArray(target)) set(pick(rng, [...keys, ...PROTOTYPE_NAMES]), clone(pick(rng, ODD_VALUES)));
        break;
      case 3:
        if (!Array.isArray(target) && 'type' in target) target.type = pick(rng, [...types, ...PROTOTYPE_NAMES]);
        break;
      case 4: {
        // A subtree copied elsewhere: shared ids, misplaced nodes.
        const donor = pick(rng, all);
        if (key !== undefined && donor !== target) set(key, clone(donor));
        break;
      }
      case 5:
        if (key !== undefined && typeof get(key) === 'number')
          set(key, (get(key) as number) * pick(rng, [-1, 0, 1e6, 1e-6, 1e300]));
        break;
      case 6:
        if (Array.isArray(target)) target.push(clone(pick(rng, ODD_VALUES)));
        break;
      case 7:
        if (key !== undefined && typeof get(key) === 'string') set(key, pick(rng, [...types, ...PROTOTYPE_NAMES, '']));
        break;
      default:
        if (key !== undefined && Array.isArray(get(key)))
          set(key, (get(key) as Json[]).slice(0, Math.floor(rng() * 3)));
    }
  }
  return root;
}

/** The rotating seed: the UTC day, so every run of a day repeats the same inputs. */
export function daySeed(): number {
  return Math.floor(Date.now() / 86_400_000);
}

/**
 * A small glTF with most of what the importer reads: a hierarchy with TRS and matrix
 * nodes, an indexed mesh with normals and uvs, a textured material with a sampler, a
 * second material with emissive strength, a camera and a punctual light; buffers
 * and the image embedded as data: URIs.
 */
export function sampleGLTF(png: Uint8Array): Json {
  const positions = [-0.5, -0.5, 0, 0.5, -0.5, 0, 0.5, 0.5, 0, -0.5, 0.5, 0];
  const normals = [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1];
  const uvs = [0, 1, 1, 1, 1, 0, 0, 0];
  const indices = [0, 1, 2, 0, 2, 3];
  const floats = new Float32Array([...positions, ...normals, ...uvs]);
  const bytes = new Uint8Array(floats.byteLength + indices.length * 2);
  bytes.set(new Uint8Array(floats.buffer));
  new Uint16Array(bytes.buffer, floats.byteLength, indices.length).set(indices);
  const base64 = (data: Uint8Array): string => Buffer.from(data).toString('base64');
  return {
    asset: { version: '2.0', generator: 'effectgraph fuzz corpus' },
    extensionsUsed: ['KHR_lights_punctual', 'KHR_materials_emissive_strength'],
    extensions: {
      KHR_lights_punctual: {
        lights: [
          { type: 'spot', color: [1, 0.9, 0.8], intensity: 5, spot: { innerConeAngle: 0.2, outerConeAngle: 0.6 } },
        ],
      },
    },
    buffers: [{ byteLength: bytes.byteLength, uri: `data:application/octet-stream;base64,${base64(bytes)}` }],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: 48, target: 34962 },
      { buffer: 0, byteOffset: 48, byteLength: 48, target: 34962 },
      { buffer: 0, byteOffset: 96, byteLength: 32, target: 34962 },
      { buffer: 0, byteOffset: 128, byteLength: 12, target: 34963 },
    ],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 4, type: 'VEC3', min: [-0.5, -0.5, 0], max: [0.5, 0.5, 0] },
      { bufferView: 1, componentType: 5126, count: 4, type: 'VEC3' },
      { bufferView: 2, componentType: 5126, count: 4, type: 'VEC2' },
      { bufferView: 3, componentType: 5123, count: 6, type: 'SCALAR' },
    ],
    images: [{ uri: `data:image/png;base64,${base64(png)}` }],
    samplers: [{ magFilter: 9728, minFilter: 9987, wrapS: 33648, wrapT: 10497 }],
    textures: [{ source: 0, sampler: 0 }],
    materials: [
      {
        name: 'tiles',
        pbrMetallicRoughness: { baseColorTexture: { index: 0 }, metallicFactor: 0.1, roughnessFactor: 0.7 },
        doubleSided: true,
      },
      {
        name: 'lamp',
        emissiveFactor: [1, 0.5, 0.2],
        extensions: { KHR_materials_emissive_strength: { emissiveStrength: 3 } },
        alphaMode: 'BLEND',
        pbrMetallicRoughness: { baseColorFactor: [1, 1, 1, 0.5] },
      },
    ],
    meshes: [
      {
        name: 'quad',
        primitives: [{ attributes: { POSITION: 0, NORMAL: 1, TEXCOORD_0: 2 }, indices: 3, material: 0, mode: 4 }],
      },
      { name: 'glow', primitives: [{ attributes: { POSITION: 0 }, indices: 3, material: 1 }] },
    ],
    cameras: [{ type: 'perspective', perspective: { yfov: 0.8, znear: 0.1, zfar: 100, aspectRatio: 1.5 } }],
    nodes: [
      {
        name: 'root',
        children: [1, 2, 3, 4],
        translation: [0, 1, 0],
        rotation: [0, 0.38268343, 0, 0.92387953],
        scale: [1, 2, 1],
      },
      { name: 'tile', mesh: 0 },
      { name: 'lamp', mesh: 1, matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 2, 0, 0, 1] },
      { name: 'eye', camera: 0, translation: [0, 0, 3] },
      {
        name: 'light',
        extensions: { KHR_lights_punctual: { light: 0 } },
        rotation: [-Math.SQRT1_2, 0, 0, Math.SQRT1_2],
      },
    ],
    scenes: [{ nodes: [0] }],
    scene: 0,
  };
}
