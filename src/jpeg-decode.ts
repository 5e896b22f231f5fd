/** JPEG decoding for the glTF importer under Node, through the optional jpeg-js package. */
import { GLTFImportError } from './scene/gltf-errors.js';
import type { TexturePixels } from './scene/texture.js';

/**
 * Decodes a JPEG to RGBA8 pixels, top row first (a `GLTFImageDecoder`), with the npm
 * package jpeg-js (an optional peer dependency, imported the first time a JPEG is met).
 * @throws GLTFImportError naming the image when jpeg-js is not installed or the bytes are no readable JPEG.
 */
export async function decodeJpegImage(bytes: Uint8Array, subject: string): Promise<TexturePixels> {
  let jpeg: typeof import('jpeg-js');
  try {
    jpeg = await import('jpeg-js');
  } catch (error) {
    throw new GLTFImportError(
      subject,
      `is image/jpeg, and its decoder could not be loaded under Node (${(error as Error).message}); install the npm package "jpeg-js" (an optional peer dependency of effectgraph), or give options.decodeImage`,
    );
  }
  try {
    const image = jpeg.decode(bytes, { useTArray: true, formatAsRGBA: true });
    return { width: image.width, height: image.height, data: image.data };
  } catch (error) {
    throw new GLTFImportError(subject, `is not a readable JPEG (${(error as Error).message ?? String(error)})`);
  }
}
