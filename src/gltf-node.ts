/**
 * effectgraph/gltf under Node (the package's "node" export condition): the same API
 * as `gltf.ts`, decoding PNG images with pngjs since Node has no image decoder.
 */
import { decodePngImage } from './png-decode.js';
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
export { decodePngImage } from './png-decode.js';

/**
 * Imports a glTF 2.0 file as effectgraph nodes (see `loadGLTF` in gltf.ts); PNG
 * images are decoded with pngjs, other formats need `options.decodeImage`.
 */
export function loadGLTF(source: GLTFSource, options: GLTFImportOptions = {}): Promise<GLTFImport> {
  return importGLTF(source, { ...options, decodeImage: options.decodeImage ?? decodePngImage });
}
