/**
 * effectgraph/gltf under Node (the package's "node" export condition): the same API
 * as `gltf.ts`, decoding PNG images with pngjs and JPEG images with jpeg-js (when
 * installed), since Node has no image decoder.
 */
import { decodeJpegImage } from './jpeg-decode.js';
import { decodePngImage } from './png-decode.js';
import type { TexturePixels } from './scene/texture.js';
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

/** PNG with pngjs, JPEG with jpeg-js; other formats refused naming the image. */
function decodeNodeImage(bytes: Uint8Array, mimeType: string, subject: string): TexturePixels | Promise<TexturePixels> {
  return mimeType === 'image/jpeg' ? decodeJpegImage(bytes, subject) : decodePngImage(bytes, mimeType, subject);
}

/**
 * Imports a glTF 2.0 file as effectgraph nodes (see `loadGLTF` in gltf.ts); PNG
 * images are decoded with pngjs, JPEG images with the optional package jpeg-js, other
 * formats need `options.decodeImage`.
 */
export function loadGLTF(source: GLTFSource, options: GLTFImportOptions = {}): Promise<GLTFImport> {
  return importGLTF(source, {
    ...options,
    decodeImage: options.decodeImage ?? decodeNodeImage,
    decodes: options.decodeImage ? 'any' : ['image/png', 'image/jpeg'],
  });
}
