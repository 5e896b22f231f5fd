/**
 * Scene files under Node: reads a scene file and the image files it names (PNG with
 * pngjs, JPEG with the optional jpeg-js, Radiance .hdr), relative to the scene file.
 */
import { readFile } from 'node:fs/promises';
import { dirname, resolve } from 'node:path';
import { decodeJpegImage } from './jpeg-decode.js';
import { decodePngImage } from './png-decode.js';
import { SceneFileError } from './scene/errors.js';
import { decodeRadianceHDR } from './scene/radiance-hdr.js';
import {
  type LoadedScene,
  loadScene,
  type SceneFileImage,
  type SceneFileImageName,
  type SceneFileOptions,
  sceneFileImages,
} from './scene/scene-file.js';

/**
 * Reads the scene file at `file` and every image file it names, each resolved against
 * the scene file's folder, and loads the scene (see `loadScene`). Textures may name PNG
 * or JPEG files (JPEG needs the npm package jpeg-js), environment lights Radiance .hdr
 * files. Throws `SceneFileError` naming the JSON path of an image that cannot be read
 * or decoded, and of the first problem of the file itself.
 */
export async function loadSceneFile(
  file: string,
  options: Omit<SceneFileOptions, 'images'> = {},
): Promise<LoadedScene> {
  let text: string;
  try {
    text = await readFile(file, 'utf8');
  } catch (error) {
    throw new SceneFileError('scene', `cannot be read: ${(error as Error).message}`);
  }
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (error) {
    throw new SceneFileError('scene', `not JSON (${(error as Error).message})`);
  }
  const images: Record<string, SceneFileImage> = {};
  for (const image of sceneFileImages(json)) images[image.name] = await readImage(image, dirname(file));
  return loadScene(json, { ...options, images });
}

async function readImage(image: SceneFileImageName, folder: string): Promise<SceneFileImage> {
  const file = resolve(folder, image.name);
  const fail = (detail: string): never => {
    throw new SceneFileError(image.path, `image ${JSON.stringify(image.name)} (${file}) ${detail}`);
  };
  let bytes: Uint8Array;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (error) {
    return fail(`cannot be read: ${(error as Error).message}`);
  }
  try {
    if (image.kind === 'environment') return decodeRadianceHDR(bytes, image.name);
    const png = bytes[0] === 0x89 && bytes[1] === 0x50 && bytes[2] === 0x4e && bytes[3] === 0x47;
    const jpeg = bytes[0] === 0xff && bytes[1] === 0xd8;
    if (!png && !jpeg) return fail('is neither PNG nor JPEG; a texture reads PNG or JPEG files under Node');
    return jpeg ? await decodeJpegImage(bytes, image.name) : decodePngImage(bytes, 'image/png', image.name);
  } catch (error) {
    if (error instanceof SceneFileError) throw error;
    return fail(`cannot be decoded: ${(error as Error).message}`);
  }
}
