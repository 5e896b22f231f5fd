/**
 * glTF 2.0 / GLB import (DESIGN §1, "import of real models via a well-kept library"):
 * @gltf-transform/core reads the file; this file checks it, then turns the chosen
 * scene into effectgraph nodes. Each glTF node becomes a Group named like the node,
 * holding a Transform with the node's local matrix, one Shape per mesh primitive, and
 * the child nodes' groups (attributes and transforms act on the siblings that follow,
 * §6.1, so the children inherit the node's frame). Cameras are returned placed in the
 * world; KHR_lights_punctual lights stand at the start of the root group and take
 * their frame from their node's Transform as a beacon (§5.5.1), so they light the
 * whole model as glTF lights do.
 */
import { Logger, WebIO, type Document, type JSONDocument, type Mesh as GLTFMesh, type Node as GLTFNode, type Texture as GLTFTexture } from '@gltf-transform/core';
import { mat4, quat, vec3, type ReadonlyMat4 } from 'gl-matrix';
import { OrthographicCamera, PerspectiveCamera, type Camera } from './camera.js';
import { linearToSrgb, type Color3 } from './color.js';
import { SceneError } from './errors.js';
import { GLTFImportError } from './gltf-errors.js';
import { primitiveMesh, type MissingNormals } from './gltf-geometry.js';
import { bottomRowFirst, type GLTFImageDecoder } from './gltf-images.js';
import { GLTFMaterialMapper, type RawMaterial } from './gltf-materials.js';
import { Group } from './group.js';
import { DirectionalLight, PointLight, SpotLight, type PlacedLight } from './light.js';
import type { Material } from './material.js';
import type { Mesh } from './mesh.js';
import type { SceneNode } from './node.js';
import { Shape } from './shape.js';
import type { TexturePixels } from './texture.js';
import { matrix64, Transform } from './transform.js';

/** What `loadGLTF` reads: GLB or .gltf bytes, .gltf JSON text, or the parsed JSON. */
export type GLTFSource = Uint8Array | ArrayBuffer | string | Readonly<Record<string, unknown>>;

/** Options of `loadGLTF`. */
export interface GLTFImportOptions {
  /**
   * The files a .gltf refers to by relative URI (buffers, images), by URI as written
   * in the file: `{ 'scene.bin': bytes }`. GLB files and data: URIs need none.
   */
  resources?: Readonly<Record<string, Uint8Array>>;
  /** Decodes an image to RGBA8 pixels; the entry point gives a default for the platform. */
  decodeImage?: GLTFImageDecoder;
  /** The scene to import, by index or name; default the file's `scene`, else the first. */
  scene?: number | string;
  /** Normals for primitives without: `flat` (glTF's rule, the default) or `smooth` (area-weighted). */
  missingNormals?: MissingNormals;
  /** Import KHR_lights_punctual lights; default true. */
  lights?: boolean;
  /** Name of the root group; default the glTF scene's name, else `glTF`. */
  name?: string;
}

/** A glTF camera, placed where its node puts it in the imported scene. */
export interface GLTFCamera {
  /** The glTF camera's name, else its node's. */
  readonly name: string;
  /** Placed in world space; effectgraph cameras are not nodes, so it does not follow later changes of the node. */
  readonly camera: Camera;
  /** The file's width / height, if it gives one (the renderer uses the viewport's). */
  readonly aspectRatio: number | undefined;
  /** The group of the node that holds it. */
  readonly node: Group;
}

/** What `loadGLTF` made. */
export interface GLTFImport {
  /** The scene's node hierarchy, ready to add to a `Scene`. */
  readonly root: Group;
  /** The group of each glTF node by its index in the file's `nodes`; undefined where a node is not in the imported scene. */
  readonly nodes: readonly (Group | undefined)[];
  /** Every shape, in traversal order. */
  readonly shapes: readonly Shape[];
  /** Every distinct mesh (a glTF mesh drawn by several nodes is one mesh, several shapes). */
  readonly meshes: readonly Mesh[];
  /** Every material made (one per glTF material in use; a material used with and without uvs gives two). */
  readonly materials: readonly Material[];
  /** The scene's cameras, in traversal order. */
  readonly cameras: readonly GLTFCamera[];
  /** KHR_lights_punctual lights, at the start of `root`. */
  readonly lights: readonly PlacedLight[];
  /** What the file has that was not imported or was approximated, one line each. */
  readonly warnings: readonly string[];
}

/** Extensions the importer honours; a file that requires another is refused. */
export const SUPPORTED_GLTF_EXTENSIONS: readonly string[] = ['KHR_lights_punctual', 'KHR_materials_emissive_strength', 'KHR_mesh_quantization'];

const GLB_MAGIC = 0x46546c67;
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;
const GLB_BUFFER = '@glb.bin';
/** Components per element and bytes per component of glTF accessors. */
const ACCESSOR_COMPONENTS: Readonly<Record<string, number>> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const COMPONENT_BYTES: Readonly<Record<number, number>> = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
/** A camera without zfar gets this many times its znear (effectgraph cameras have a far plane; depth precision keeps it cheap). */
const DEFAULT_FAR_RATIO = 1e6;

type Json = Record<string, unknown>;
/** The reader's resource map (it wants plain ArrayBuffer-backed views). */
type Resources = JSONDocument['resources'];

/** `nodes[3] "wheel"` or `nodes[3]`: how messages name an item of the file. */
function subjectOf(kind: string, index: number, name: unknown): string {
  return typeof name === 'string' && name !== '' ? `${kind}[${index}] "${name}"` : `${kind}[${index}]`;
}

function isObject(value: unknown): value is Json {
  return typeof value === 'object' && value !== null && !Array.isArray(value);
}

function list(json: Json, key: string): Json[] {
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
  // The reader views the header as 32-bit words, which needs 4-byte alignment.
  const glb = bytes.byteOffset % 4 === 0 ? bytes : bytes.slice();
  const view = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  if (glb.byteLength < 20) throw new GLTFImportError('GLB header', `the file has ${glb.byteLength} bytes, fewer than a GLB header and chunk header (20)`);
  const version = view.getUint32(4, true), length = view.getUint32(8, true);
  if (version !== 2) throw new GLTFImportError('GLB header', `container version ${version}; only glTF 2.0 (version 2) is read`);
  if (length > glb.byteLength) throw new GLTFImportError('GLB header', `declares ${length} bytes, the file has ${glb.byteLength}: it is truncated`);
  const jsonLength = view.getUint32(12, true), jsonType = view.getUint32(16, true);
  if (jsonType !== CHUNK_JSON) throw new GLTFImportError('GLB chunk 0', 'is not the JSON chunk a GLB must start with');
  if (20 + jsonLength > length) throw new GLTFImportError('GLB chunk 0', `declares ${jsonLength} bytes of JSON, past the end of the file`);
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
    const binLength = view.getUint32(binStart, true), binType = view.getUint32(binStart + 4, true);
    if (binType === CHUNK_BIN) {
      if (binStart + 8 + binLength > length) throw new GLTFImportError('GLB chunk 1', `declares ${binLength} bytes of binary data, past the end of the file`);
      resources[GLB_BUFFER] = glb.subarray(binStart + 8, binStart + 8 + binLength) as Uint8Array<ArrayBuffer>;
    }
  }
  return { json: json as unknown as JSONDocument['json'], resources };
}

/** The source as a JSON document with its resources, or a GLTFImportError saying what it is not. */
function toJSONDocument(source: GLTFSource, resources: Readonly<Record<string, Uint8Array>>): JSONDocument {
  let json: unknown = source;
  if (source instanceof ArrayBuffer || source instanceof Uint8Array) {
    const bytes = source instanceof ArrayBuffer ? new Uint8Array(source) : source;
    if (bytes.byteLength >= 4 && new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(0, true) === GLB_MAGIC) {
      const doc = readGLB(bytes);
      return { json: doc.json, resources: { ...(resources as Resources), ...doc.resources } };
    }
    json = new TextDecoder().decode(bytes);
  }
  if (typeof json === 'string') {
    if (!/^\s*\{/.test(json)) throw new GLTFImportError('file', 'is neither a GLB (it does not start with "glTF") nor glTF JSON');
    try {
      json = JSON.parse(json);
    } catch (error) {
      throw new GLTFImportError('file', `is not valid glTF JSON (${(error as Error).message})`);
    }
  }
  if (!isObject(json)) throw new GLTFImportError('file', 'expected GLB bytes, glTF JSON text or a parsed glTF object');
  return { json: structuredClone(json) as unknown as JSONDocument['json'], resources: { ...(resources as Resources) } };
}

/**
 * Checks what the reader would trip over with a message that does not name the
 * culprit: the version, required extensions, missing or short buffers and images,
 * buffer views past their buffer.
 */
function checkDocument(doc: JSONDocument, warn: (message: string) => void): void {
  const json = doc.json as unknown as Json;
  const asset = json.asset;
  const version = isObject(asset) ? asset.version : undefined;
  if (typeof version !== 'string') throw new GLTFImportError('asset.version', 'is missing; this is not a glTF 2.0 file');
  if (!version.startsWith('2.')) throw new GLTFImportError('asset.version', `is "${version}"; only glTF 2.x is read`);
  const required = Array.isArray(json.extensionsRequired) ? json.extensionsRequired.map(String) : [];
  for (const extension of required) {
    if (!SUPPORTED_GLTF_EXTENSIONS.includes(extension)) {
      throw new GLTFImportError(`extension "${extension}"`, `is required by the file and not supported (supported: ${SUPPORTED_GLTF_EXTENSIONS.join(', ')}); convert the file without it, e.g. with gltf-transform`);
    }
  }
  // The extensions are handled here, not by the reader's (unregistered) extension classes.
  delete (json as { extensionsRequired?: unknown }).extensionsRequired;
  const used = Array.isArray(json.extensionsUsed) ? json.extensionsUsed.map(String) : [];
  for (const extension of used) {
    if (!SUPPORTED_GLTF_EXTENSIONS.includes(extension)) warn(`extension "${extension}" is used by the file and not imported`);
  }
  const bufferBytes = list(json, 'buffers').map((buffer, i) => {
    const subject = subjectOf('buffers', i, buffer.name);
    const uri = buffer.uri;
    let data: Uint8Array | undefined;
    if (uri === undefined) {
      data = doc.resources[GLB_BUFFER];
      if (!data && !buffer.byteLength) return 0;
      if (!data) throw new GLTFImportError(subject, 'has no uri and the file is not a GLB with a BIN chunk');
    } else if (typeof uri !== 'string') {
      throw new GLTFImportError(subject, 'uri is not a string');
    } else if (uri.startsWith('data:')) {
      const decoded = decodeDataUri(uri, subject);
      data = decoded;
      doc.resources[`__buffer${i}`] = decoded;
      buffer.uri = `__buffer${i}`;
    } else {
      data = doc.resources[uri];
      if (!data) throw new GLTFImportError(subject, `refers to "${uri}", which was not given: pass its bytes as options.resources["${uri}"]`);
    }
    const declared = typeof buffer.byteLength === 'number' ? buffer.byteLength : NaN;
    if (!(declared <= data.byteLength)) throw new GLTFImportError(subject, `declares ${buffer.byteLength} bytes, the data has ${data.byteLength}`);
    return data.byteLength;
  });
  const views = list(json, 'bufferViews');
  views.forEach((view, i) => {
    const subject = subjectOf('bufferViews', i, view.name);
    const buffer = view.buffer;
    if (typeof buffer !== 'number' || bufferBytes[buffer] === undefined) throw new GLTFImportError(subject, `refers to buffer ${String(buffer)}, which does not exist`);
    const offset = typeof view.byteOffset === 'number' ? view.byteOffset : 0;
    const length = typeof view.byteLength === 'number' ? view.byteLength : NaN;
    if (!(offset + length <= bufferBytes[buffer]!)) throw new GLTFImportError(subject, `bytes ${offset}…${offset + length} lie outside ${subjectOf('buffers', buffer, undefined)} (${bufferBytes[buffer]} bytes)`);
  });
  list(json, 'accessors').forEach((accessor, i) => {
    if (accessor.bufferView === undefined) return;
    const subject = subjectOf('accessors', i, accessor.name);
    const view = typeof accessor.bufferView === 'number' ? views[accessor.bufferView] : undefined;
    if (!view) throw new GLTFImportError(subject, `refers to bufferView ${String(accessor.bufferView)}, which does not exist`);
    const components = ACCESSOR_COMPONENTS[String(accessor.type)], bytes = COMPONENT_BYTES[Number(accessor.componentType)];
    if (!components || !bytes) throw new GLTFImportError(subject, `has type ${String(accessor.type)} / componentType ${String(accessor.componentType)}, which glTF does not define`);
    const count = Number(accessor.count), element = components * bytes;
    const stride = typeof view.byteStride === 'number' ? view.byteStride : element;
    const end = (typeof accessor.byteOffset === 'number' ? accessor.byteOffset : 0) + (count > 0 ? (count - 1) * stride + element : 0);
    if (!(Number.isInteger(count) && count >= 0 && end <= Number(view.byteLength))) {
      throw new GLTFImportError(subject, `${accessor.count} ${accessor.type} elements need ${end} bytes of ${subjectOf('bufferViews', accessor.bufferView as number, view.name)}, which has ${String(view.byteLength)}`);
    }
  });
  list(json, 'images').forEach((image, i) => {
    const uri = image.uri;
    if (typeof uri === 'string' && !uri.startsWith('data:') && !doc.resources[uri]) {
      throw new GLTFImportError(subjectOf('images', i, image.name), `refers to "${uri}", which was not given: pass its bytes as options.resources["${uri}"]`);
    }
  });
}

function decodeDataUri(uri: string, subject: string): Uint8Array<ArrayBuffer> {
  const comma = uri.indexOf(',');
  if (comma < 0 || !/;base64$/.test(uri.slice(0, comma))) throw new GLTFImportError(subject, 'has a data: URI that is not base64');
  try {
    const text = atob(uri.slice(comma + 1));
    return Uint8Array.from(text, (c) => c.charCodeAt(0));
  } catch {
    throw new GLTFImportError(subject, 'has a data: URI whose base64 does not decode');
  }
}

/**
 * Imports a glTF 2.0 file (GLB, or .gltf JSON with its resources) as effectgraph
 * nodes. Asynchronous because images are decoded asynchronously in the browser.
 * Throws `GLTFImportError` naming the node, mesh, buffer or extension at fault; the
 * `decodeImage` option is required here (the `effectgraph/gltf` entry supplies one).
 */
export async function importGLTF(source: GLTFSource, options: GLTFImportOptions & { decodeImage: GLTFImageDecoder }): Promise<GLTFImport> {
  const warnings: string[] = [];
  const warn = (message: string) => warnings.push(message);
  const jsonDoc = toJSONDocument(source, options.resources ?? {});
  checkDocument(jsonDoc, warn);
  const json = jsonDoc.json as unknown as Json;
  let document: Document;
  try {
    // The reader's warnings (unregistered extensions) are ours to give, in `warnings`.
    document = await new WebIO().setLogger(new Logger(Logger.Verbosity.ERROR)).readJSON(jsonDoc);
  } catch (error) {
    throw new GLTFImportError('file', `could not be read: ${(error as Error).message}`);
  }
  const root = document.getRoot();
  const gltfNodes = root.listNodes();
  const rawNodes = list(json, 'nodes');
  const nodeIndex = new Map(gltfNodes.map((n, i) => [n, i] as const));
  const meshIndex = new Map(root.listMeshes().map((m, i) => [m, i] as const));
  const rawMaterials = list(json, 'materials');
  const materialSubjects = new Map(root.listMaterials().map((m, i) => [m, subjectOf('materials', i, m.getName())] as const));
  const materialJson = new Map(root.listMaterials().map((m, i) => [m, (rawMaterials[i] ?? {}) as RawMaterial] as const));
  const textureSubjects = new Map(root.listTextures().map((t, i) => [t, subjectOf('images', i, t.getName() || t.getURI())] as const));

  if (root.listAnimations().length > 0) warn(`${root.listAnimations().length} animations are not imported; the scene is in its rest pose`);
  if (root.listSkins().length > 0) warn(`${root.listSkins().length} skins are not imported; skinned meshes are drawn in their bind pose`);

  // Decode every image a material uses, up front (decoders may be asynchronous).
  const used = new Set<GLTFTexture>();
  for (const m of root.listMaterials()) for (const t of [m.getBaseColorTexture(), m.getNormalTexture(), m.getEmissiveTexture()]) if (t) used.add(t);
  const pixels = new Map<GLTFTexture, TexturePixels>();
  for (const texture of used) {
    const subject = textureSubjects.get(texture)!;
    const image = texture.getImage();
    if (!image) throw new GLTFImportError(subject, 'has no image data');
    const decoded = await options.decodeImage(image, texture.getMimeType(), subject);
    if (!(decoded.width > 0 && decoded.height > 0 && decoded.data.length === decoded.width * decoded.height * 4)) {
      throw new GLTFImportError(subject, `the decoder returned ${decoded.width}×${decoded.height} with ${decoded.data.length} bytes; expected RGBA8`);
    }
    pixels.set(texture, bottomRowFirst(decoded));
  }
  const materials = new GLTFMaterialMapper((t) => pixels.get(t)!, materialSubjects, materialJson, warn);

  const scenes = root.listScenes();
  let scene: (typeof scenes)[number] | undefined = scenes[0];
  if (options.scene !== undefined) {
    scene = typeof options.scene === 'number' ? scenes[options.scene] : scenes.find((s) => s.getName() === options.scene);
    if (!scene) throw new GLTFImportError('scenes', `has no scene ${JSON.stringify(options.scene)} (the file has ${scenes.length}: ${scenes.map((s, i) => subjectOf('scenes', i, s.getName())).join(', ')})`);
  } else if (typeof json.scene === 'number') {
    scene = scenes[json.scene];
  }
  const rootGroup = new Group([], { name: options.name ?? (scene?.getName() || 'glTF') });
  const groups: (Group | undefined)[] = new Array(gltfNodes.length).fill(undefined);
  const shapes: Shape[] = [];
  const meshes = new Map<string, Mesh>();
  const cameras: GLTFCamera[] = [];
  const lights: PlacedLight[] = [];
  const lightDefs = readLightDefinitions(json);
  const wantLights = options.lights ?? true;
  const ancestors = new Set<GLTFNode>();

  const meshShapes = (mesh: GLTFMesh, nodeName: string): Shape[] => {
    const index = meshIndex.get(mesh)!;
    const primitives = mesh.listPrimitives();
    return primitives.map((primitive, p) => {
      const meshName = mesh.getName() || `meshes[${index}]`;
      const subject = `${subjectOf('meshes', index, mesh.getName())} primitives[${p}]`;
      const material = primitive.getMaterial();
      const { uvSet } = materials.uvsOf(material);
      const key = `${index}/${p}/${uvSet}`;
      let geometry = meshes.get(key);
      if (!geometry) {
        geometry = primitiveMesh({
          primitive, subject, uvSet, missingNormals: options.missingNormals ?? 'flat',
          name: primitives.length === 1 ? meshName : `${meshName} primitives[${p}]`,
        }, warn);
        meshes.set(key, geometry);
      }
      const shape = new Shape(geometry, {
        name: p === 0 ? nodeName : `${nodeName} primitives[${p}]`,
        attributes: materials.attributesFor(material, geometry.uvs !== undefined),
      });
      shapes.push(shape);
      return shape;
    });
  };

  const build = (node: GLTFNode, parentWorld: ReadonlyMat4): Group => {
    const index = nodeIndex.get(node)!;
    const raw = rawNodes[index] ?? {};
    const subject = subjectOf('nodes', index, node.getName());
    if (ancestors.has(node)) throw new GLTFImportError(subject, 'is its own ancestor: the node hierarchy has a cycle');
    if (groups[index]) throw new GLTFImportError(subject, 'has two parents; glTF node hierarchies are trees');
    const name = node.getName() || `nodes[${index}]`;
    const local = localMatrix(node, raw, subject);
    const world = mat4.multiply(matrix64(), parentWorld, local);
    const transform = new Transform(local, { name });
    const group = new Group([transform], { name });
    groups[index] = group;
    ancestors.add(node);
    const mesh = node.getMesh();
    if (mesh) group.add(...meshShapes(mesh, name));
    const camera = node.getCamera();
    if (camera) cameras.push(placeCamera(camera, name, world, group, subject));
    const lightRef = isObject(raw.extensions) && isObject(raw.extensions.KHR_lights_punctual) ? raw.extensions.KHR_lights_punctual.light : undefined;
    if (lightRef !== undefined && wantLights) {
      const def = typeof lightRef === 'number' ? lightDefs[lightRef] : undefined;
      if (!def) throw new GLTFImportError(subject, `refers to KHR_lights_punctual light ${String(lightRef)}, which does not exist`);
      lights.push(makeLight(def.json, def.subject, name, transform));
    }
    for (const child of node.listChildren()) group.add(build(child, world));
    ancestors.delete(node);
    return group;
  };

  const children: SceneNode[] = [];
  for (const node of scene?.listChildren() ?? []) children.push(build(node, mat4.identity(matrix64())));
  rootGroup.add(...lights, ...children);
  return { root: rootGroup, nodes: groups, shapes, meshes: [...new Set(meshes.values())], materials: materials.materials, cameras, lights, warnings };
}

/** The node's local matrix: its JSON `matrix` when it has one (exact, even with shear), else T × R × S. */
function localMatrix(node: GLTFNode, raw: Json, subject: string): mat4 {
  const wrap = <T>(make: () => T): T => {
    try {
      return make();
    } catch (error) {
      if (error instanceof SceneError) throw new GLTFImportError(subject, error.message);
      throw error;
    }
  };
  if (Array.isArray(raw.matrix)) return wrap(() => Float64Array.from(new Transform(raw.matrix as number[]).matrix));
  const t = node.getTranslation(), r = node.getRotation(), s = node.getScale();
  return wrap(() => Float64Array.from(Transform.compose({ translation: [t[0], t[1], t[2]], rotation: quat.fromValues(r[0], r[1], r[2], r[3]), scale: [s[0], s[1], s[2]] }).matrix));
}

function placeCamera(camera: ReturnType<GLTFNode['getCamera']> & object, nodeName: string, world: ReadonlyMat4, node: Group, subject: string): GLTFCamera {
  const name = camera.getName() || nodeName;
  // A glTF camera looks down its node's −Z with +Y up.
  const position = vec3.transformMat4(vec3.create(), [0, 0, 0], world);
  const target = vec3.transformMat4(vec3.create(), [0, 0, -1], world);
  const upPoint = vec3.transformMat4(vec3.create(), [0, 1, 0], world);
  const up = vec3.subtract(vec3.create(), upPoint, position);
  const near = camera.getZNear();
  const far = camera.getType() === 'perspective' ? camera.getZFar() ?? near * DEFAULT_FAR_RATIO : camera.getZFar();
  const placement = { name, position: [...position] as [number, number, number], target: [...target] as [number, number, number], up: [...up] as [number, number, number], near, far };
  try {
    if (camera.getType() === 'orthographic') {
      const x = camera.getXMag(), y = camera.getYMag();
      return { name, camera: new OrthographicCamera({ ...placement, left: -x, right: x, bottom: -y, top: y }), aspectRatio: x / y, node };
    }
    return { name, camera: new PerspectiveCamera({ ...placement, fovY: camera.getYFov() }), aspectRatio: camera.getAspectRatio() ?? undefined, node };
  } catch (error) {
    if (error instanceof SceneError) throw new GLTFImportError(`${subject} camera`, error.message);
    throw error;
  }
}

interface LightDefinition {
  readonly json: Json;
  readonly subject: string;
}

function readLightDefinitions(json: Json): LightDefinition[] {
  const ext = isObject(json.extensions) ? json.extensions.KHR_lights_punctual : undefined;
  const defs = isObject(ext) && Array.isArray(ext.lights) ? ext.lights : [];
  return defs.map((def, i) => ({ json: isObject(def) ? def : {}, subject: `extension "KHR_lights_punctual" ${subjectOf('lights', i, isObject(def) ? def.name : undefined)}` }));
}

/** A KHR_lights_punctual light: it shines down its node's −Z, which `beacon` supplies. */
function makeLight(def: Json, subject: string, nodeName: string, beacon: Transform): PlacedLight {
  const name = typeof def.name === 'string' && def.name ? def.name : nodeName;
  const rgb = Array.isArray(def.color) ? def.color : [1, 1, 1];
  const color = rgb.map((c) => linearToSrgb(Math.min(1, Math.max(0, Number(c))))) as unknown as Color3;
  const intensity = def.intensity ?? 1;
  const range = def.range ?? 0;
  try {
    switch (def.type) {
      case 'directional':
        return new DirectionalLight({ name, color, intensity: intensity as number, direction: [0, 0, -1], beacon });
      case 'point':
        return new PointLight({ name, color, intensity: intensity as number, range: range as number, beacon });
      case 'spot': {
        const spot = isObject(def.spot) ? def.spot : {};
        const outer = Math.min(Number(spot.outerConeAngle ?? Math.PI / 4), Math.PI / 2 - 1e-6);
        const inner = Math.min(Number(spot.innerConeAngle ?? 0), outer);
        return new SpotLight({ name, color, intensity: intensity as number, range: range as number, beacon, direction: [0, 0, -1], angle: outer, penumbra: outer > 0 ? (outer - inner) / outer : 0 });
      }
      default:
        throw new GLTFImportError(subject, `has type ${JSON.stringify(def.type)}; expected "directional", "point" or "spot"`);
    }
  } catch (error) {
    if (error instanceof SceneError && !(error instanceof GLTFImportError)) throw new GLTFImportError(subject, error.message);
    throw error;
  }
}
