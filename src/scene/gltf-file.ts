/**
 * A glTF 2.0 file before @gltf-transform/core reads it: the GLB container split into
 * its chunks, the JSON parsed, and checked, naming the culprit, for what the reader
 * would otherwise trip over with a message naming nothing — the version, required
 * extensions, missing or short buffers and images, buffer views and accessors past
 * their data.
 */
import type { JSONDocument } from '@gltf-transform/core';
import { GLTFImportError } from './gltf-errors.js';
import { type DecodableFormats, pickTextureImages } from './gltf-image-formats.js';
import { checkStructure, isObject, type Json, subjectOf } from './gltf-structure.js';

/** What `loadGLTF` reads: GLB or .gltf bytes, .gltf JSON text, or the parsed JSON. */
export type GLTFSource = Uint8Array | ArrayBuffer | string | Readonly<Record<string, unknown>>;

/** The compression extensions the importer decodes (gltf-compression.ts). */
export const COMPRESSION_EXTENSIONS: readonly string[] = ['KHR_draco_mesh_compression', 'EXT_meshopt_compression'];

/** Extensions the importer honours; a file that requires another is refused. */
export const SUPPORTED_GLTF_EXTENSIONS: readonly string[] = [
  'EXT_meshopt_compression',
  'EXT_texture_avif',
  'EXT_texture_webp',
  'KHR_animation_pointer',
  'KHR_draco_mesh_compression',
  'KHR_lights_punctual',
  'KHR_materials_emissive_strength',
  'KHR_materials_unlit',
  'KHR_mesh_quantization',
  'KHR_texture_transform',
];

const GLB_MAGIC = 0x46546c67;
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;
const GLB_BUFFER = '@glb.bin';
/** Components per element and bytes per component of glTF accessors. */
const ACCESSOR_COMPONENTS: Readonly<Record<string, number>> = {
  SCALAR: 1,
  VEC2: 2,
  VEC3: 3,
  VEC4: 4,
  MAT2: 4,
  MAT3: 9,
  MAT4: 16,
};
const COMPONENT_BYTES: Readonly<Record<number, number>> = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };

/** The reader's resource map (it wants plain ArrayBuffer-backed views). */
type Resources = JSONDocument['resources'];

export { isObject, type Json, subjectOf };

/** The array `json[key]` of objects (empty when absent); throws naming `key` when it is not one. */
export function list(json: Json, key: string): Json[] {
  const value = json[key];
  if (value === undefined) return [];
  if (!Array.isArray(value)) throw new GLTFImportError(key, 'is not an array');
  return value.map((item, i) => {
    if (!isObject(item)) throw new GLTFImportError(`${key}[${i}]`, 'is not an object');
    return item;
  });
}

/** Splits a GLB into its JSON and BIN chunks, refusing a corrupt container by what is wrong with it. */
function readGLB(bytes: Uint8Array): JSONDocument {
  // The reader's typed-array views of the BIN chunk need 4-byte alignment.
  const glb = bytes.byteOffset % 4 === 0 ? bytes : bytes.slice();
  const view = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  if (glb.byteLength < 20)
    throw new GLTFImportError(
      'GLB header',
      `the file has ${glb.byteLength} bytes, fewer than a GLB header and chunk header (20)`,
    );
  const version = view.getUint32(4, true),
    length = view.getUint32(8, true);
  if (version !== 2)
    throw new GLTFImportError('GLB header', `container version ${version}; only glTF 2.0 (version 2) is read`);
  if (length > glb.byteLength)
    throw new GLTFImportError(
      'GLB header',
      `declares ${length} bytes, the file has ${glb.byteLength}: it is truncated`,
    );
  const jsonLength = view.getUint32(12, true),
    jsonType = view.getUint32(16, true);
  if (jsonType !== CHUNK_JSON) throw new GLTFImportError('GLB chunk 0', 'is not the JSON chunk a GLB must start with');
  if (20 + jsonLength > length)
    throw new GLTFImportError('GLB chunk 0', `declares ${jsonLength} bytes of JSON, past the end of the file`);
  let json: unknown;
  try {
    json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength)));
  } catch (error) {
    throw new GLTFImportError('GLB chunk 0', `is not valid JSON (${(error as Error).message})`);
  }
  if (!isObject(json)) throw new GLTFImportError('GLB chunk 0', 'does not hold a JSON object');
  const resources: Resources = {};
  const binStart = 20 + jsonLength + ((4 - (jsonLength % 4)) % 4);
  if (binStart + 8 <= length) {
    const binLength = view.getUint32(binStart, true),
      binType = view.getUint32(binStart + 4, true);
    if (binType === CHUNK_BIN) {
      if (binStart + 8 + binLength > length)
        throw new GLTFImportError(
          'GLB chunk 1',
          `declares ${binLength} bytes of binary data, past the end of the file`,
        );
      resources[GLB_BUFFER] = glb.subarray(binStart + 8, binStart + 8 + binLength) as Uint8Array<ArrayBuffer>;
    }
  }
  return { json: json as unknown as JSONDocument['json'], resources };
}

/**
 * The bytes a glTF import may bring in — its buffers and images as stored, and the
 * pixels they decode to — charged before each is allocated, so a file cannot ask for
 * more memory than the caller allows.
 */
export class ImportBudget {
  #used = 0;

  constructor(
    /** `maxBytes`. */
    readonly limit: number,
  ) {}

  /** Counts `bytes` for `subject`, or throws `GLTFImportError` naming it when they would pass the limit. */
  charge(subject: string, bytes: number, what: string): void {
    if (this.#used + bytes > this.limit)
      throw new GLTFImportError(
        subject,
        `${what} ${bytes} bytes, which would bring the import to ${this.#used + bytes}, more than maxBytes (${this.limit}); raise the option for a file you trust`,
      );
    this.#used += bytes;
  }
}

/** The source as a JSON document with its resources, or a GLTFImportError saying what it is not. */
function toJSONDocument(source: GLTFSource, resources: Readonly<Record<string, Uint8Array>>): JSONDocument {
  let json: unknown = source;
  if (source instanceof ArrayBuffer || source instanceof Uint8Array) {
    const bytes = source instanceof ArrayBuffer ? new Uint8Array(source) : source;
    if (
      bytes.byteLength >= 4 &&
      new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(0, true) === GLB_MAGIC
    ) {
      const doc = readGLB(bytes);
      return { json: doc.json, resources: { ...(resources as Resources), ...doc.resources } };
    }
    json = new TextDecoder().decode(bytes);
  }
  if (typeof json === 'string') {
    if (!/^\s*\{/.test(json))
      throw new GLTFImportError('file', 'is neither a GLB (it does not start with "glTF") nor glTF JSON');
    try {
      json = JSON.parse(json);
    } catch (error) {
      throw new GLTFImportError('file', `is not valid glTF JSON (${(error as Error).message})`);
    }
  }
  if (!isObject(json)) throw new GLTFImportError('file', 'expected GLB bytes, glTF JSON text or a parsed glTF object');
  // The checks rewrite the JSON (embedded buffers become resources): a caller's object is
  // copied first; one parsed here is not, which would double the memory of a large file.
  const own = typeof source === 'string' || source instanceof ArrayBuffer || source instanceof Uint8Array;
  return {
    json: (own ? json : structuredClone(json)) as unknown as JSONDocument['json'],
    resources: { ...(resources as Resources) },
  };
}

/**
 * Checks what the reader would trip over with a message that does not name the
 * culprit: the version, required extensions, missing or short buffers and images,
 * buffer views past their buffer.
 */
function checkDocument(
  doc: JSONDocument,
  warn: (message: string) => void,
  budget: ImportBudget,
  formats: DecodableFormats,
): void {
  const json = doc.json as unknown as Json;
  const asset = json.asset;
  const version = isObject(asset) ? asset.version : undefined;
  if (typeof version !== 'string')
    throw new GLTFImportError('asset.version', 'is missing; this is not a glTF 2.0 file');
  if (!version.startsWith('2.')) throw new GLTFImportError('asset.version', `is "${version}"; only glTF 2.x is read`);
  checkStructure(json);
  pickTextureImages(json, formats);
  const required = Array.isArray(json.extensionsRequired) ? json.extensionsRequired.map(String) : [];
  for (const extension of required) {
    if (extension === 'KHR_texture_basisu')
      throw new GLTFImportError(
        `extension "${extension}"`,
        'is required by the file: its KTX2 (Basis Universal) textures need a transcoder, which effectgraph does not have; convert the textures to PNG or JPEG, e.g. with gltf-transform (`gltf-transform png in.glb out.glb`)',
      );
    if (extension === 'KHR_meshopt_compression')
      throw new GLTFImportError(
        `extension "${extension}"`,
        'is required by the file: its geometry is compressed with the ratified successor of EXT_meshopt_compression, which the glTF reader effectgraph uses (@gltf-transform/extensions 4.5) does not decode yet; re-encode the file with EXT_meshopt_compression (`gltf-transform meshopt in.glb out.glb`) or without compression',
      );
    if (!SUPPORTED_GLTF_EXTENSIONS.includes(extension)) {
      throw new GLTFImportError(
        `extension "${extension}"`,
        `is required by the file and not supported (supported: ${SUPPORTED_GLTF_EXTENSIONS.join(', ')}); convert the file without it, e.g. with gltf-transform`,
      );
    }
  }
  // The extensions are handled here, not by the reader's (unregistered) extension
  // classes, except the compression ones, whose reader classes decode the geometry.
  const decoded = required.filter((extension) => COMPRESSION_EXTENSIONS.includes(extension));
  if (decoded.length > 0) json.extensionsRequired = decoded;
  else delete (json as { extensionsRequired?: unknown }).extensionsRequired;
  const used = Array.isArray(json.extensionsUsed) ? json.extensionsUsed.map(String) : [];
  for (const extension of used) {
    if (!SUPPORTED_GLTF_EXTENSIONS.includes(extension))
      warn(`extension "${extension}" is used by the file and not imported`);
  }
  const bufferBytes = list(json, 'buffers').map((buffer, i) => {
    const subject = subjectOf('buffers', i, buffer.name);
    const uri = buffer.uri;
    let data: Uint8Array | undefined;
    // An EXT_meshopt_compression fallback buffer may have no data: its views are decoded.
    if (uri === undefined && isMeshoptFallback(buffer)) return Number(buffer.byteLength);
    if (uri === undefined) {
      data = doc.resources[GLB_BUFFER];
      if (!data && !buffer.byteLength) return 0;
      if (!data) throw new GLTFImportError(subject, 'has no uri and the file is not a GLB with a BIN chunk');
    } else if (typeof uri !== 'string') {
      throw new GLTFImportError(subject, 'uri is not a string');
    } else if (uri.startsWith('data:')) {
      const decoded = decodeDataUri(uri, subject, budget);
      data = decoded;
      doc.resources[`__buffer${i}`] = decoded;
      buffer.uri = `__buffer${i}`;
    } else {
      data = resolveResource(doc, uri, warn);
      if (!data)
        throw new GLTFImportError(
          subject,
          `refers to "${uri}", which was not given: pass its bytes as options.resources["${uri}"]`,
        );
    }
    if (uri === undefined || !uri.startsWith('data:')) budget.charge(subject, data.byteLength, 'holds');
    const declared = typeof buffer.byteLength === 'number' ? buffer.byteLength : NaN;
    if (!(declared <= data.byteLength))
      throw new GLTFImportError(subject, `declares ${buffer.byteLength} bytes, the data has ${data.byteLength}`);
    return data.byteLength;
  });
  const views = list(json, 'bufferViews');
  views.forEach((view, i) => {
    const subject = subjectOf('bufferViews', i, view.name);
    const buffer = view.buffer;
    if (typeof buffer !== 'number' || bufferBytes[buffer] === undefined)
      throw new GLTFImportError(subject, `refers to buffer ${String(buffer)}, which does not exist`);
    const offset = typeof view.byteOffset === 'number' ? view.byteOffset : 0;
    const length = typeof view.byteLength === 'number' ? view.byteLength : NaN;
    if (!(offset + length <= bufferBytes[buffer]!))
      throw new GLTFImportError(
        subject,
        `bytes ${offset}…${offset + length} lie outside ${subjectOf('buffers', buffer, undefined)} (${bufferBytes[buffer]} bytes)`,
      );
  });
  list(json, 'accessors').forEach((accessor, i) => {
    if (accessor.bufferView === undefined) return;
    const subject = subjectOf('accessors', i, accessor.name);
    const view = typeof accessor.bufferView === 'number' ? views[accessor.bufferView] : undefined;
    if (!view)
      throw new GLTFImportError(subject, `refers to bufferView ${String(accessor.bufferView)}, which does not exist`);
    const components = ACCESSOR_COMPONENTS[String(accessor.type)],
      bytes = COMPONENT_BYTES[Number(accessor.componentType)];
    if (!components || !bytes)
      throw new GLTFImportError(
        subject,
        `has type ${String(accessor.type)} / componentType ${String(accessor.componentType)}, which glTF does not define`,
      );
    const count = Number(accessor.count),
      element = components * bytes;
    const stride = typeof view.byteStride === 'number' ? view.byteStride : element;
    const end =
      (typeof accessor.byteOffset === 'number' ? accessor.byteOffset : 0) +
      (count > 0 ? (count - 1) * stride + element : 0);
    if (!(Number.isInteger(count) && count >= 0 && end <= Number(view.byteLength))) {
      throw new GLTFImportError(
        subject,
        `${accessor.count} ${accessor.type} elements need ${end} bytes of ${subjectOf('bufferViews', accessor.bufferView as number, view.name)}, which has ${String(view.byteLength)}`,
      );
    }
  });
  list(json, 'images').forEach((image, i) => {
    const uri = image.uri;
    if (typeof uri !== 'string') return;
    const subject = subjectOf('images', i, image.name);
    // The reader decodes an image's data: URI itself; its bytes are about ¾ of the text after the comma.
    if (uri.startsWith('data:'))
      budget.charge(subject, Math.floor(((uri.length - uri.indexOf(',') - 1) * 3) / 4), 'holds about');
    else {
      const bytes = resolveResource(doc, uri, warn);
      if (!bytes)
        throw new GLTFImportError(
          subject,
          `refers to "${uri}", which was not given: pass its bytes as options.resources["${uri}"]`,
        );
      budget.charge(subject, bytes.byteLength, 'holds');
    }
  });
}

/** Whether a buffer is an EXT_meshopt_compression fallback, whose views are decoded from compressed ones. */
function isMeshoptFallback(buffer: Json): boolean {
  const extension = isObject(buffer.extensions) ? buffer.extensions.EXT_meshopt_compression : undefined;
  return isObject(extension) && extension.fallback === true;
}

/**
 * The bytes given for `uri`: under the URI as written, else its percent-decoded form
 * (URIs in glTF are encoded: `my%20bark.png`), else its last path segment (files
 * dropped on a page come without their folders). Found under another key, they are
 * filed under the URI too, where the reader looks.
 */
function resolveResource(doc: JSONDocument, uri: string, warn: (message: string) => void): Uint8Array | undefined {
  // Own keys only: a URI named `constructor` must not find Object.prototype's.
  const given = (key: string): Resources[string] | undefined =>
    Object.hasOwn(doc.resources, key) ? doc.resources[key] : undefined;
  if (given(uri)) return given(uri);
  let decoded = uri;
  try {
    decoded = decodeURIComponent(uri);
  } catch {
    // A malformed escape: the URI is only looked up as written.
  }
  const segment = decoded.slice(decoded.lastIndexOf('/') + 1);
  let found = given(decoded);
  if (!found && segment !== decoded && given(segment)) {
    found = given(segment);
    // Another folder's file of the same name would be taken as silently: say which was used.
    warn(`"${uri}" was not given; the resource named "${segment}" was used for it`);
  }
  if (found) doc.resources[uri] = found;
  return found;
}

/** Base64 digit values by character code; -1 for characters that are not digits. */
const BASE64_DIGITS = (() => {
  const table = new Int8Array(128).fill(-1);
  const digits = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
  for (let i = 0; i < digits.length; i++) table[digits.charCodeAt(i)] = i;
  return table;
})();

/**
 * Decodes the URI's base64 straight into bytes: no intermediate string or array per
 * byte, so a large embedded buffer costs its own size in memory and no more.
 */
function decodeDataUri(uri: string, subject: string, budget: ImportBudget): Uint8Array<ArrayBuffer> {
  const comma = uri.indexOf(',');
  if (comma < 0 || !/;base64$/.test(uri.slice(0, comma)))
    throw new GLTFImportError(subject, 'has a data: URI that is not base64');
  // ASCII whitespace is skipped, as atob does: data URIs are sometimes wrapped.
  const isSpace = (code: number): boolean => code === 32 || code === 9 || code === 10 || code === 12 || code === 13;
  let end = uri.length;
  while (end > comma + 1 && (uri.charCodeAt(end - 1) === 61 /* = */ || isSpace(uri.charCodeAt(end - 1)))) end--;
  let digits = 0;
  for (let i = comma + 1; i < end; i++) if (!isSpace(uri.charCodeAt(i))) digits++;
  if (digits % 4 === 1)
    throw new GLTFImportError(
      subject,
      'has a data: URI whose base64 does not decode (its length is not a base64 length)',
    );
  budget.charge(subject, (digits * 3) >> 2, 'decodes to');
  const bytes = new Uint8Array((digits * 3) >> 2);
  let value = 0;
  let bits = 0;
  let out = 0;
  for (let i = comma + 1; i < end; i++) {
    const code = uri.charCodeAt(i);
    if (isSpace(code)) continue;
    const digit = code < 128 ? BASE64_DIGITS[code]! : -1;
    if (digit < 0)
      throw new GLTFImportError(
        subject,
        `has a data: URI whose base64 does not decode (character ${JSON.stringify(uri[i])} at ${i})`,
      );
    value = ((value << 6) | digit) & 0xffffff;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes[out++] = (value >> bits) & 0xff;
    }
  }
  return bytes;
}

/**
 * The file as a JSON document with its resources, checked; `warn` hears of extensions
 * the file uses and the importer does not, `budget` is charged for its buffers and images. Throws `GLTFImportError` naming the culprit.
 */
export function readGLTFFile(
  source: GLTFSource,
  resources: Readonly<Record<string, Uint8Array>>,
  warn: (message: string) => void,
  budget: ImportBudget,
  formats: DecodableFormats,
): JSONDocument {
  const doc = toJSONDocument(source, resources);
  checkDocument(doc, warn, budget, formats);
  return doc;
}
