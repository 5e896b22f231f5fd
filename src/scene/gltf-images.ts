/**
 * Images of a glTF file: decoded to RGBA8 pixels by a pluggable decoder, then stored
 * bottom row first. glTF puts uv (0, 0) at the image's top-left corner; effectgraph
 * (like OpenGL) puts v = 0 at the bottom, so the importer flips v and the rows
 * together. The picture lands where glTF puts it, and increasing v points up the
 * image, which is the +Y of glTF normal maps and of effectgraph's generated tangents.
 */
import { GLTFImportError } from './gltf-errors.js';
import type { TexturePixels } from './texture.js';

/**
 * Decodes one image of a glTF file (PNG, JPEG, …, as `mimeType` says) to RGBA8
 * pixels, top row first as image files store them, with straight (not premultiplied)
 * alpha. `subject` names the image for messages, e.g. `images[0] "albedo"`.
 */
export type GLTFImageDecoder = (
  bytes: Uint8Array,
  mimeType: string,
  subject: string,
) => TexturePixels | Promise<TexturePixels>;

/** Turns top-row-first pixels into bottom-row-first ones (a new array). */
export function bottomRowFirst(image: TexturePixels): TexturePixels {
  const { width, height, data } = image;
  const row = width * 4;
  const flipped = new Uint8Array(row * height);
  for (let y = 0; y < height; y++) flipped.set(data.subarray((height - 1 - y) * row, (height - y) * row), y * row);
  return { width, height, data: flipped };
}

/**
 * The browser's decoder: `createImageBitmap` without colour conversion, read back
 * through a 2D canvas. Canvas pixels pass through premultiplied alpha, so colours of
 * texels with alpha well below 1 lose some precision (the browser's, not ours).
 */
export async function decodeImageInBrowser(
  bytes: Uint8Array,
  mimeType: string,
  subject: string,
): Promise<TexturePixels> {
  if (typeof createImageBitmap !== 'function' || typeof OffscreenCanvas !== 'function') {
    throw new GLTFImportError(
      subject,
      'this platform has no createImageBitmap/OffscreenCanvas to decode images; give options.decodeImage (under Node, import from "effectgraph/gltf", which decodes PNG)',
    );
  }
  let bitmap: ImageBitmap;
  try {
    bitmap = await createImageBitmap(new Blob([bytes as Uint8Array<ArrayBuffer>], { type: mimeType }), {
      premultiplyAlpha: 'none',
      colorSpaceConversion: 'none',
    });
  } catch (error) {
    throw new GLTFImportError(
      subject,
      `the browser could not decode this ${mimeType} image (${(error as Error).message})`,
    );
  }
  try {
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const context = canvas.getContext('2d');
    if (!context) throw new GLTFImportError(subject, 'no 2D canvas context to read the decoded image back');
    context.drawImage(bitmap, 0, 0);
    const pixels = context.getImageData(0, 0, bitmap.width, bitmap.height);
    return {
      width: pixels.width,
      height: pixels.height,
      data: new Uint8Array(pixels.data.buffer, pixels.data.byteOffset, pixels.data.byteLength),
    };
  } finally {
    bitmap.close();
  }
}

/**
 * Width and height from a PNG, JPEG or WebP header, without decoding; undefined for
 * other or broken data. Lets an image too large for any texture be refused before its
 * pixels (4 bytes each) are allocated.
 */
export function imageHeaderSize(bytes: Uint8Array): { width: number; height: number } | undefined {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const at = (offset: number, length: number): boolean => offset + length <= bytes.byteLength;
  if (at(0, 24) && view.getUint32(0) === 0x89504e47 && view.getUint32(12) === 0x49484452) {
    return { width: view.getUint32(16), height: view.getUint32(20) };
  }
  if (at(0, 4) && view.getUint16(0) === 0xffd8) {
    // Walk the segments to the first start-of-frame (SOF0–SOF15 but DHT, JPG and DAC).
    let offset = 2;
    while (at(offset, 9) && bytes[offset] === 0xff) {
      const marker = bytes[offset + 1]!;
      if (marker >= 0xc0 && marker <= 0xcf && marker !== 0xc4 && marker !== 0xc8 && marker !== 0xcc)
        return { width: view.getUint16(offset + 7), height: view.getUint16(offset + 5) };
      offset += 2 + view.getUint16(offset + 2);
    }
    return undefined;
  }
  if (at(0, 30) && view.getUint32(0) === 0x52494646 && view.getUint32(8) === 0x57454250) {
    const chunk = view.getUint32(12);
    const u24 = (o: number): number => bytes[o]! | (bytes[o + 1]! << 8) | (bytes[o + 2]! << 16);
    if (chunk === 0x56503858) return { width: u24(24) + 1, height: u24(27) + 1 }; // VP8X
    if (chunk === 0x56503820)
      return { width: view.getUint16(26, true) & 0x3fff, height: view.getUint16(28, true) & 0x3fff }; // VP8
    if (chunk === 0x5650384c) {
      const bits = view.getUint32(21, true); // VP8L: 14 bits each, minus one
      return { width: (bits & 0x3fff) + 1, height: ((bits >> 14) & 0x3fff) + 1 };
    }
  }
  return undefined;
}
