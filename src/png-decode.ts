/** PNG decoding for the glTF importer under Node, where there is no browser image decoder. */
import { PNG } from 'pngjs';
import { GLTFImportError } from './scene/gltf-errors.js';
import type { TexturePixels } from './scene/texture.js';

/**
 * Decodes a PNG to RGBA8 pixels, top row first (a `GLTFImageDecoder`). Other formats
 * are refused with a `GLTFImportError` naming the image: give `decodeImage` for them.
 */
export function decodePngImage(bytes: Uint8Array, mimeType: string, subject: string): TexturePixels {
  if (mimeType !== 'image/png') {
    throw new GLTFImportError(
      subject,
      `is ${mimeType || 'of unknown type'}; under Node PNG and JPEG (with jpeg-js) are decoded, give options.decodeImage for other formats`,
    );
  }
  try {
    const png = PNG.sync.read(Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength));
    return {
      width: png.width,
      height: png.height,
      data: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.byteLength),
    };
  } catch (error) {
    throw new GLTFImportError(subject, `is not a readable PNG (${(error as Error).message})`);
  }
}
