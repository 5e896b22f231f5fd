/**
 * glTF 2.0 / GLB import:
 * @gltf-transform/core reads the file (checked first by gltf-file.ts); this file turns
 * the chosen scene into effectgraph nodes. Each glTF node becomes a Group named like
 * the node, holding a Transform with the node's local matrix, one Shape per mesh
 * primitive, and the child nodes' groups (attributes and transforms act on the siblings
 * that follow, so the children inherit the node's frame). Cameras are returned
 * placed in the world; KHR_lights_punctual lights stand at the start of the root group
 * and take their frame from their node's Transform as a beacon, so they light
 * the whole model as glTF lights do.
 */
import {
  Logger,
  WebIO,
  type Document,
  type Mesh as GLTFMesh,
  type Node as GLTFNode,
  type Texture as GLTFTexture,
} from '@gltf-transform/core';
import { mat4, quat, type ReadonlyMat4 } from 'gl-matrix';
import type { AnimationClip } from './animation-clip.js';
import { SceneError } from './errors.js';
import { importAnimations } from './gltf-animations.js';
import type { GLTFDecoders } from './gltf-compression.js';
import type { DecodableFormats } from './gltf-image-formats.js';
import { makeLight, placeCamera, readLightDefinitions, type GLTFCamera } from './gltf-cameras-lights.js';
import type { Attribute } from './attribute.js';
import { GLTFImportError } from './gltf-errors.js';
import {
  COMPRESSION_EXTENSIONS,
  ImportBudget,
  isObject,
  list,
  readGLTFFile,
  subjectOf,
  type GLTFSource,
  type Json,
} from './gltf-file.js';
import { primitiveMesh, type MissingNormals } from './gltf-geometry.js';
import { bottomRowFirst, type GLTFImageDecoder, imageHeaderSize } from './gltf-images.js';
import { uvTransformKey } from './gltf-texture-transform.js';
import { GLTFMaterialMapper, type GLTFMaterialShading, type RawMaterial } from './gltf-materials.js';
import { applyNodeWeights, placeSkinnedShapes, type SkinnedShapes } from './gltf-skins.js';
import { Group } from './group.js';
import type { PlacedLight } from './light.js';
import type { Material } from './material.js';
import type { Mesh } from './mesh.js';
import type { SceneNode } from './node.js';
import { PBRShading } from './pbr-shading.js';
import { Shape } from './shape.js';
import { SurfaceShading } from './surface-shading.js';
import type { TexturePixels } from './texture.js';
import { matrix64, Transform } from './transform.js';

export type { GLTFCamera } from './gltf-cameras-lights.js';
export { SUPPORTED_GLTF_EXTENSIONS, type GLTFSource } from './gltf-file.js';

/** Options of `loadGLTF`. */
export interface GLTFImportOptions {
  /**
   * The files a .gltf refers to by relative URI (buffers, images), by URI as written
   * in the file: `{ 'scene.bin': bytes }`. GLB files and data: URIs need none.
   */
  resources?: Readonly<Record<string, Uint8Array>>;
  /**
   * Decodes an image to RGBA8 pixels; the entry point gives a default for the platform.
   * A decoder given here is also handed the WebP and AVIF images of EXT_texture_webp and
   * EXT_texture_avif textures in place of their fallbacks.
   */
  decodeImage?: GLTFImageDecoder;
  /**
   * Largest image side accepted, checked from the image's header before it is decoded;
   * default 16384. A texture is refused by the GPU beyond its
   * `device.capabilities.maxTextureSize` anyway; this refuses it before the pixels are allocated.
   */
  maxTextureSize?: number;
  /**
   * Bytes the import may bring in: its buffers and images as stored, and the pixels
   * its images decode to (width × height × 4), each checked before it is allocated;
   * default 1 GiB. A file past it is refused with a `GLTFImportError` naming the buffer
   * or image that would cross it.
   */
  maxBytes?: number;
  /** The scene to import, by index or name; default the file's `scene`, else the first. */
  scene?: number | string;
  /** Normals for primitives without: `flat` (glTF's rule, the default) or `smooth` (area-weighted). */
  missingNormals?: MissingNormals;
  /** Import KHR_lights_punctual lights; default true. */
  lights?: boolean;
  /** Name of the root group; default the glTF scene's name, else `glTF`. */
  name?: string;
  /**
   * How materials are shaded: `pbr` (the default) imports glTF's metallic-roughness
   * model as `PBRShading` with all its textures; `blinn-phong` maps it onto the standard
   * Blinn-Phong `Material` (see docs/gltf.md), for renderers without `pbrEffects`.
   */
  materials?: GLTFMaterialShading;
  /**
   * Decoders for KHR_draco_mesh_compression and EXT_meshopt_compression files; by
   * default the importer imports the npm packages draco3d and meshoptimizer when a
   * file needs them (and names the package when it is not installed).
   */
  decoders?: GLTFDecoders;
}

/** What `loadGLTF` made. */
export interface GLTFImport {
  /** The scene's node hierarchy, ready to add to a `Scene`. */
  readonly root: Group;
  /** The group of each glTF node by its index in the file's `nodes`; undefined where a node is not in the imported scene. */
  readonly nodes: readonly (Group | undefined)[];
  /** The Transform of each glTF node by its index (the first child of its group); undefined as in `nodes`. */
  readonly transforms: readonly (Transform | undefined)[];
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
  /** The file's animations, one clip each, bound to the imported nodes; play them with an `AnimationPlayer`. */
  readonly animations: readonly AnimationClip[];
  /** What the file has that was not imported or was approximated, one line each. */
  readonly warnings: readonly string[];
}

const DEFAULT_MAX_TEXTURE_SIZE = 16384;
const DEFAULT_MAX_BYTES = 2 ** 30;

/**
 * Imports a glTF 2.0 file (GLB, or .gltf JSON with its resources) as effectgraph
 * nodes. Asynchronous because images are decoded asynchronously in the browser.
 * Throws `GLTFImportError` naming the node, mesh, buffer or extension at fault; the
 * `decodeImage` option is required here (the `effectgraph/gltf` entry supplies one), and
 * `decodes` lists the image formats it reads.
 */
export async function importGLTF(
  source: GLTFSource,
  options: GLTFImportOptions & { decodeImage: GLTFImageDecoder; decodes: DecodableFormats },
): Promise<GLTFImport> {
  const warnings: string[] = [];
  const warn = (message: string) => warnings.push(message);
  const maxBytes = options.maxBytes ?? DEFAULT_MAX_BYTES;
  if (typeof maxBytes !== 'number' || !(maxBytes >= 0))
    throw new GLTFImportError('options.maxBytes', `expected a number of bytes ≥ 0, got ${String(maxBytes)}`);
  const budget = new ImportBudget(maxBytes);
  const jsonDoc = readGLTFFile(source, options.resources ?? {}, warn, budget, options.decodes);
  const json = jsonDoc.json as unknown as Json;
  const extensionsUsed = Array.isArray(json.extensionsUsed) ? json.extensionsUsed.map(String) : [];
  // Imported only for a compressed file: the readers and decoders stay out of other imports.
  const compression = extensionsUsed.some((extension) => COMPRESSION_EXTENSIONS.includes(extension))
    ? await (await import('./gltf-compression.js')).compressionReaders(extensionsUsed, options.decoders ?? {})
    : { extensions: [], dependencies: {} };
  let document: Document;
  try {
    // The reader's warnings (unregistered extensions) are ours to give, in `warnings`.
    document = await new WebIO()
      .setLogger(new Logger(Logger.Verbosity.ERROR))
      .registerExtensions(compression.extensions)
      .registerDependencies(compression.dependencies)
      .readJSON(jsonDoc);
  } catch (error) {
    throw new GLTFImportError('file', `could not be read: ${(error as Error).message}`);
  }
  const root = document.getRoot();
  const gltfNodes = root.listNodes();
  const rawNodes = list(json, 'nodes');
  const nodeIndex = new Map(gltfNodes.map((n, i) => [n, i] as const));
  const meshIndex = new Map(root.listMeshes().map((m, i) => [m, i] as const));
  const rawMaterials = list(json, 'materials');
  const materialSubjects = new Map(
    root.listMaterials().map((m, i) => [m, subjectOf('materials', i, m.getName())] as const),
  );
  const materialJson = new Map(
    root.listMaterials().map((m, i) => [m, (rawMaterials[i] ?? {}) as RawMaterial] as const),
  );
  const textureSubjects = new Map(
    root.listTextures().map((t, i) => [t, subjectOf('images', i, t.getName() || t.getURI())] as const),
  );

  // Decode every image a material uses, up front (decoders may be asynchronous).
  const used = new Set<GLTFTexture>();
  const pbr = (options.materials ?? 'pbr') === 'pbr';
  for (const m of root.listMaterials()) {
    const textures = [m.getBaseColorTexture(), m.getNormalTexture(), m.getEmissiveTexture()];
    // The Blinn-Phong mapping has no use for the metallic-roughness and occlusion images.
    if (pbr) textures.push(m.getMetallicRoughnessTexture(), m.getOcclusionTexture());
    for (const t of textures) if (t) used.add(t);
  }
  const maxTextureSize = options.maxTextureSize ?? DEFAULT_MAX_TEXTURE_SIZE;
  const tooLarge = (subject: string, size: { width: number; height: number }) =>
    new GLTFImportError(
      subject,
      `is ${size.width}×${size.height} pixels, more than maxTextureSize (${maxTextureSize}) on a side; scale it down, or raise the option to your GPU's limit (device.capabilities.maxTextureSize)`,
    );
  const pixels = new Map<GLTFTexture, TexturePixels>();
  for (const texture of used) {
    const subject = textureSubjects.get(texture)!;
    const image = texture.getImage();
    if (!image) throw new GLTFImportError(subject, 'has no image data');
    const header = imageHeaderSize(image);
    if (header && (header.width > maxTextureSize || header.height > maxTextureSize)) throw tooLarge(subject, header);
    if (header) budget.charge(subject, header.width * header.height * 4, 'decodes to');
    const decoded = await options.decodeImage(image, texture.getMimeType(), subject);
    if (decoded.width > maxTextureSize || decoded.height > maxTextureSize) throw tooLarge(subject, decoded);
    if (!header) budget.charge(subject, decoded.data.length, 'decoded to');
    if (!(decoded.width > 0 && decoded.height > 0 && decoded.data.length === decoded.width * decoded.height * 4)) {
      throw new GLTFImportError(
        subject,
        `the decoder returned ${decoded.width}×${decoded.height} with ${decoded.data.length} bytes; expected RGBA8`,
      );
    }
    pixels.set(texture, bottomRowFirst(decoded));
  }
  const materials = new GLTFMaterialMapper(
    (t) => pixels.get(t)!,
    materialSubjects,
    materialJson,
    warn,
    options.materials ?? 'pbr',
  );

  const scenes = root.listScenes();
  let scene: (typeof scenes)[number] | undefined = scenes[0];
  if (options.scene !== undefined) {
    scene =
      typeof options.scene === 'number' ? scenes[options.scene] : scenes.find((s) => s.getName() === options.scene);
    if (!scene)
      throw new GLTFImportError(
        'scenes',
        `has no scene ${JSON.stringify(options.scene)} (the file has ${scenes.length}: ${scenes.map((s, i) => subjectOf('scenes', i, s.getName())).join(', ')})`,
      );
  } else if (json.scene !== undefined) {
    scene = typeof json.scene === 'number' ? scenes[json.scene] : undefined;
    if (!scene)
      throw new GLTFImportError('scene', `is ${JSON.stringify(json.scene)}, but the file has ${scenes.length} scenes`);
  }
  if (!scene) warn('the file has no scene: nothing to import (a glTF library file?)');
  const rootGroup = new Group([], { name: options.name ?? (scene?.getName() || 'glTF') });
  const groups: (Group | undefined)[] = new Array(gltfNodes.length).fill(undefined);
  const transforms: (Transform | undefined)[] = new Array(gltfNodes.length).fill(undefined);
  // Each node's shapes, wherever they hang (a skinned mesh's hang at its joints' common ancestor).
  const nodeShapes: (readonly Shape[] | undefined)[] = new Array(gltfNodes.length).fill(undefined);
  const skinned: SkinnedShapes[] = [];
  const shapes: Shape[] = [];
  const meshes = new Map<string, Mesh>();
  const cameras: GLTFCamera[] = [];
  /** The cameras made of each glTF camera, for animation pointers. */
  const camerasByIndex = new Map<number, GLTFCamera[]>();
  const cameraIndex = new Map(root.listCameras().map((c, i) => [c, i] as const));
  const lights: PlacedLight[] = [];
  /** The lights made of each KHR_lights_punctual light, for animation pointers. */
  const lightsByIndex = new Map<number, PlacedLight[]>();
  const lightDefs = readLightDefinitions(json);
  const wantLights = options.lights ?? true;
  const ancestors = new Set<GLTFNode>();
  /** The Transforms from the root down to the node being built, for cameras that follow their node. */
  const chain: Transform[] = [];

  const meshShapes = (mesh: GLTFMesh, nodeName: string): Shape[] => {
    const index = meshIndex.get(mesh)!;
    const primitives = mesh.listPrimitives();
    return primitives.map((primitive, p) => {
      const meshName = mesh.getName() || `meshes[${index}]`;
      const subject = `${subjectOf('meshes', index, mesh.getName())} primitives[${p}]`;
      const material = primitive.getMaterial();
      const { uvSet, transform, uvSet1, transform1 } = materials.uvsOf(material);
      const key = `${index}/${p}/${uvSet}/${uvTransformKey(transform)}/${uvSet1}/${uvTransformKey(transform1)}`;
      let geometry = meshes.get(key);
      if (!geometry) {
        geometry = primitiveMesh(
          {
            primitive,
            subject,
            uvSet,
            ...(transform ? { uvTransform: transform } : {}),
            ...(uvSet1 !== undefined ? { uvSet1 } : {}),
            ...(transform1 ? { uvTransform1: transform1 } : {}),
            missingNormals: options.missingNormals ?? 'flat',
            name: primitives.length === 1 ? meshName : `${meshName} primitives[${p}]`,
            weights: mesh.getWeights(),
          },
          warn,
        );
        meshes.set(key, geometry);
      }
      // Points without uvs take the texture across each point.
      const textured = geometry.uvs !== undefined || geometry.primitive === 'points';
      const attributes = materials.attributesFor(material, textured, geometry.uvs1 !== undefined, geometry.isSurface);
      const shape = new Shape(geometry, {
        name: p === 0 ? nodeName : `${nodeName} primitives[${p}]`,
        // Lines and points are drawn unlit (three.js: LineBasicMaterial, PointsMaterial): material and texture
        // only, and a MASK material's shading for its alpha cutoff (three.js: alphaTest).
        attributes: geometry.isSurface ? attributes : attributes.filter(unlitAttribute),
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
    chain.push(transform);
    transforms[index] = transform;
    const mesh = node.getMesh();
    if (mesh) {
      const made = meshShapes(mesh, name);
      nodeShapes[index] = made;
      applyNodeWeights(made, node.getWeights(), subject);
      const skin = node.getSkin();
      // Placed once every node exists: a skinned mesh hangs where its joints' common ancestor is.
      if (skin) skinned.push({ skin, shapes: made, subject, group });
      else group.add(...made);
    }
    const camera = node.getCamera();
    if (camera) {
      const placed = placeCamera(camera, name, world, [...chain], group, subject);
      cameras.push(placed);
      const c = cameraIndex.get(camera)!;
      camerasByIndex.set(c, [...(camerasByIndex.get(c) ?? []), placed]);
    }
    const lightRef =
      isObject(raw.extensions) && isObject(raw.extensions.KHR_lights_punctual)
        ? raw.extensions.KHR_lights_punctual.light
        : undefined;
    if (lightRef !== undefined && wantLights) {
      const def = typeof lightRef === 'number' ? lightDefs[lightRef] : undefined;
      if (!def)
        throw new GLTFImportError(
          subject,
          `refers to KHR_lights_punctual light ${String(lightRef)}, which does not exist`,
        );
      const light = makeLight(def.json, def.subject, name, transform);
      lights.push(light);
      lightsByIndex.set(lightRef as number, [...(lightsByIndex.get(lightRef as number) ?? []), light]);
    }
    for (const child of node.listChildren()) group.add(build(child, world));
    ancestors.delete(node);
    chain.pop();
    return group;
  };

  const children: SceneNode[] = [];
  for (const node of scene?.listChildren() ?? []) children.push(build(node, mat4.identity(matrix64())));
  rootGroup.add(...lights, ...children);
  const skinIndex = new Map(root.listSkins().map((skin, i) => [skin, i] as const));
  placeSkinnedShapes(skinned, {
    groupOf: (node) => groups[nodeIndex.get(node)!],
    transformOf: (node) => transforms[nodeIndex.get(node)!],
    root: rootGroup,
    skinSubject: (skin) => subjectOf('skins', skinIndex.get(skin)!, skin.getName()),
  });
  return {
    root: rootGroup,
    nodes: groups,
    transforms,
    shapes,
    meshes: [...new Set(meshes.values())],
    materials: materials.materials,
    cameras,
    lights,
    animations: importAnimations(
      document,
      nodeIndex,
      { transforms, shapes: nodeShapes },
      { document, materials, lights: lightsByIndex, cameras: camerasByIndex, json },
      warn,
    ),
    warnings,
  };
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
  const t = node.getTranslation(),
    r = node.getRotation(),
    s = node.getScale();
  return wrap(() =>
    Float64Array.from(
      Transform.compose({
        translation: [t[0], t[1], t[2]],
        rotation: quat.fromValues(r[0], r[1], r[2], r[3]),
        scale: [s[0], s[1], s[2]],
      }).matrix,
    ),
  );
}

/** Whether a line or point shape keeps `attribute`: all but surface shadings, bar a PBR one that cuts alpha. */
function unlitAttribute(attribute: Attribute): boolean {
  return (
    !(attribute instanceof SurfaceShading) || (attribute instanceof PBRShading && attribute.alphaCutoff !== undefined)
  );
}
