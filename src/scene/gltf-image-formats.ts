/**
 * Which image each glTF texture is decoded from. EXT_texture_webp and EXT_texture_avif
 * give a texture a WebP or AVIF image, with or without a PNG/JPEG fallback in `source`:
 * the importer takes the extension's image where the decoder reads its format, else the
 * fallback. A texture a material uses without any image it can read is refused by
 * name; an unused one is harmless.
 */
import { GLTFImportError } from './gltf-errors.js';
import { isObject, type Json, subjectOf } from './gltf-structure.js';

/** The image format each extension carries, and its name. */
const IMAGE_FORMAT_EXTENSIONS: Readonly<Record<string, readonly [string, string]>> = {
  EXT_texture_webp: ['image/webp', 'WebP'],
  EXT_texture_avif: ['image/avif', 'AVIF'],
};

/** The image formats an import's decoder reads: MIME types, or `any` for a decoder the application gave. */
export type DecodableFormats = readonly string[] | 'any';

/** The texture slots of a material, by their path in the material. */
function textureSlots(material: Json): [string, unknown][] {
  const pbr = isObject(material.pbrMetallicRoughness) ? material.pbrMetallicRoughness : {};
  return [
    ['pbrMetallicRoughness.baseColorTexture', pbr.baseColorTexture],
    ['pbrMetallicRoughness.metallicRoughnessTexture', pbr.metallicRoughnessTexture],
    ['normalTexture', material.normalTexture],
    ['occlusionTexture', material.occlusionTexture],
    ['emissiveTexture', material.emissiveTexture],
  ];
}

/**
 * Rewrites each texture's `source` to the image the import decodes (the extension's
 * where `formats` reads it, else the file's fallback) and refuses, naming the material
 * slot, a used texture left without one.
 */
export function pickTextureImages(json: Json, formats: DecodableFormats): void {
  const textures = (Array.isArray(json.textures) ? json.textures : []) as Json[];
  const images = Array.isArray(json.images) ? json.images.length : 0;
  const unread = new Map<number, string>();
  textures.forEach((texture, i) => {
    const extensions = isObject(texture.extensions) ? texture.extensions : {};
    for (const [extension, [format, name]] of Object.entries(IMAGE_FORMAT_EXTENSIONS)) {
      const entry = extensions[extension];
      if (!isObject(entry)) continue;
      const index = entry.source;
      if (typeof index !== 'number' || !Number.isInteger(index) || index < 0 || index >= images)
        throw new GLTFImportError(
          `${subjectOf('textures', i, texture.name)}.extensions.${extension}.source`,
          `is ${JSON.stringify(index)}; expected an index into images (0–${images - 1})`,
        );
      if (formats === 'any' || formats.includes(format)) {
        texture.source = index;
        unread.delete(i);
        return;
      }
      if (texture.source === undefined)
        unread.set(
          i,
          `has its image only as ${name} (${extension}), which this platform's decoder does not read (it reads ${formats.join(' and ')}); give options.decodeImage for ${format}, or convert the texture to PNG or JPEG`,
        );
    }
    if (texture.source === undefined && !unread.has(i))
      unread.set(i, 'has no source image; images given only by KHR_texture_basisu are not read');
  });
  ((Array.isArray(json.materials) ? json.materials : []) as Json[]).forEach((material, m) => {
    for (const [slot, info] of textureSlots(material)) {
      if (!isObject(info)) continue;
      const index = info.index as number;
      const reason = unread.get(index);
      if (reason !== undefined)
        throw new GLTFImportError(
          `${subjectOf('materials', m, material.name)}.${slot}`,
          `uses ${subjectOf('textures', index, textures[index]?.name)}, which ${reason}`,
        );
    }
  });
}
