/**
 * effectgraph/gltf: glTF 2.0 / GLB import, an entry point of its own so that the main
 * bundle does not carry @gltf-transform/core. In browsers images are decoded with
 * `createImageBitmap`; under Node this entry resolves to `gltf-node.js`, which decodes
 * PNG with pngjs. See docs/gltf.md.
 */
import { decodeImageInBrowser } from './scene/gltf-images.js';
import { importGLTF, type GLTFImport, type GLTFImportOptions, type GLTFSource } from './scene/gltf-import.js';

export { GLTFImportError } from './scene/gltf-errors.js';
export type { GLTFMaterialShading } from './scene/gltf-materials.js';
export { decodeImageInBrowser, type GLTFImageDecoder } from './scene/gltf-images.js';
export type { GLTFDecoders } from './scene/gltf-compression.js';
export type { MissingNormals } from './scene/gltf-geometry.js';
export {
  SUPPORTED_GLTF_EXTENSIONS,
  type GLTFCamera,
  type GLTFImport,
  type GLTFImportOptions,
  type GLTFSource,
} from './scene/gltf-import.js';

/** What browsers' `createImageBitmap` decodes of glTF's image formats (WebP and AVIF in every current engine). */
const BROWSER_IMAGE_FORMATS = ['image/png', 'image/jpeg', 'image/webp', 'image/avif'];

/**
 * Imports a glTF 2.0 file — GLB bytes, .gltf bytes or text, or the parsed JSON (with
 * `options.resources` for the files it refers to) — as effectgraph nodes:
 *
 * ```ts
 * const model = await loadGLTF(new Uint8Array(await (await fetch('bunny.glb')).arrayBuffer()));
 * scene.add(model.root);
 * ```
 *
 * Rejects with a `GLTFImportError` that names the node, mesh, buffer or extension at fault.
 */
export function loadGLTF(source: GLTFSource, options: GLTFImportOptions = {}): Promise<GLTFImport> {
  return importGLTF(source, {
    ...options,
    decodeImage: options.decodeImage ?? decodeImageInBrowser,
    decodes: options.decodeImage ? 'any' : BROWSER_IMAGE_FORMATS,
  });
}
