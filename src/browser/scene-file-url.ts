/**
 * Scene files in the browser: fetches a scene file and the image files it names,
 * relative to the file's URL, decodes them (PNG, JPEG, WebP… by the browser; Radiance
 * .hdr by the library) and loads the scene.
 */
import { SceneFileError } from '../scene/errors.js';
import { decodeImageInBrowser } from '../scene/gltf-images.js';
import { decodeRadianceHDR } from '../scene/radiance-hdr.js';
import {
  type LoadedScene,
  loadScene,
  type SceneFileImage,
  type SceneFileImageName,
  type SceneFileOptions,
  sceneFileImages,
} from '../scene/scene-file.js';

/**
 * Fetches the scene file at `url` (relative to the page) and every image file it names,
 * each relative to the scene file's URL, in parallel, and loads the scene (see
 * `loadScene`). Throws `SceneFileError` naming the JSON path of an image that cannot be
 * fetched or decoded, and of the first problem of the file itself.
 *
 * @example
 * ```ts
 * const { scene, camera } = await loadSceneFromURL('scenes/room.json');
 * ```
 */
export async function loadSceneFromURL(
  url: string | URL,
  options: Omit<SceneFileOptions, 'images'> = {},
): Promise<LoadedScene> {
  const file = new URL(url, globalThis.location?.href);
  const json = await fetchJSON(file);
  const named = sceneFileImages(json);
  const decoded = await Promise.all(named.map((image) => fetchImage(image, file)));
  const images: Record<string, SceneFileImage> = {};
  named.forEach((image, i) => {
    images[image.name] = decoded[i]!;
  });
  return loadScene(json, { ...options, images });
}

async function fetchJSON(file: URL): Promise<unknown> {
  let response: Response;
  try {
    response = await fetch(file);
  } catch (error) {
    throw new SceneFileError('scene', `${file} could not be fetched (${(error as Error).message})`);
  }
  if (!response.ok) throw new SceneFileError('scene', `${file} could not be fetched: HTTP ${response.status}`);
  try {
    return await response.json();
  } catch (error) {
    throw new SceneFileError('scene', `${file} is not JSON (${(error as Error).message})`);
  }
}

async function fetchImage(image: SceneFileImageName, file: URL): Promise<SceneFileImage> {
  // Each part of the name percent-encoded, so "#", "?" and "%" name files as they do under Node.
  const at = new URL(image.name.split('/').map(encodeURIComponent).join('/'), file);
  const fail = (detail: string): never => {
    throw new SceneFileError(image.path, `image ${JSON.stringify(image.name)} (${at}) ${detail}`);
  };
  let response: Response;
  try {
    response = await fetch(at);
  } catch (error) {
    return fail(`could not be fetched (${(error as Error).message})`);
  }
  if (!response.ok) return fail(`could not be fetched: HTTP ${response.status}`);
  const bytes = new Uint8Array(await response.arrayBuffer());
  try {
    if (image.kind === 'environment') return decodeRadianceHDR(bytes, image.name);
    return await decodeImageInBrowser(bytes, response.headers.get('content-type') ?? '', image.name);
  } catch (error) {
    return fail(`cannot be decoded: ${(error as Error).message}`);
  }
}
