/**
 * EXT_texture_webp and EXT_texture_avif under Node: a texture whose image the extension
 * gives is decoded from that image when the decoder reads its format (a decoder the
 * application gives is handed it), else from the file's PNG fallback; with no fallback
 * the material slot and texture are named. The pixels are checked byte for byte.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Document, WebIO } from '@gltf-transform/core';
import { PNG } from 'pngjs';
import { GLTFImportError, loadGLTF } from '../src/gltf-node.js';
import type { TexturePixels } from '../src/scene/texture.js';

/** 2 × 2, top row red, green; bottom row blue, white. */
const PATTERN = [255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255];
/** The same texels bottom row first, as effectgraph stores them. */
const PATTERN_STORED = [0, 0, 255, 255, 255, 255, 255, 255, 255, 0, 0, 255, 0, 255, 0, 255];
/** Stand-in bytes for a WebP or AVIF image: only the decoder the test gives reads them. */
const FAKE_IMAGE = new Uint8Array([1, 2, 3, 4, 5, 6, 7, 8]);

function png(rgba: readonly number[]): Uint8Array {
  const image = new PNG({ width: 2, height: 2 });
  image.data.set(rgba);
  return new Uint8Array(PNG.sync.write(image));
}

/**
 * A textured quad whose texture 0 has the PNG `fallback` (or none) as `source` and the
 * extension's image as image 1.
 */
async function file(
  extension: 'EXT_texture_webp' | 'EXT_texture_avif',
  fallback: boolean,
): Promise<{ json: Record<string, unknown>; resources: Record<string, Uint8Array> }> {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const accessor = (type: 'VEC2' | 'VEC3' | 'SCALAR', array: Float32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setBuffer(buffer).setArray(array);
  const texture = doc.createTexture('colours').setImage(png(PATTERN)).setMimeType('image/png');
  const prim = doc
    .createPrimitive()
    .setAttribute('POSITION', accessor('VEC3', new Float32Array([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0])))
    .setAttribute('TEXCOORD_0', accessor('VEC2', new Float32Array([0, 1, 1, 1, 1, 0, 0, 0])))
    .setIndices(accessor('SCALAR', new Uint16Array([0, 1, 2, 0, 2, 3])))
    .setMaterial(doc.createMaterial('tiles').setBaseColorTexture(texture));
  doc.createScene('s').addChild(doc.createNode('tile').setMesh(doc.createMesh('tile').addPrimitive(prim)));
  const { json, resources } = await new WebIO().writeJSON(doc);
  const format = extension === 'EXT_texture_webp' ? 'image/webp' : 'image/avif';
  const images = json.images as Record<string, unknown>[];
  images.push({ uri: `colours.${format.slice(6)}`, mimeType: format });
  const textures = json.textures as Record<string, unknown>[];
  textures[0]!.extensions = { [extension]: { source: 1 } };
  if (!fallback) delete textures[0]!.source;
  json.extensionsUsed = [extension];
  if (!fallback) json.extensionsRequired = [extension];
  return {
    json: json as unknown as Record<string, unknown>,
    resources: { ...resources, [`colours.${format.slice(6)}`]: FAKE_IMAGE },
  };
}

/** The pixels of the first texture of the import's first shape. */
function texels(imported: Awaited<ReturnType<typeof loadGLTF>>): number[] {
  const texture = imported.shapes[0]!.attributes.find((a) => 'source' in a) as { source: TexturePixels } | undefined;
  assert.ok(texture, 'the shape has its texture');
  return Array.from(texture.source.data);
}

for (const extension of ['EXT_texture_webp', 'EXT_texture_avif'] as const) {
  const format = extension === 'EXT_texture_webp' ? 'image/webp' : 'image/avif';
  const name = extension === 'EXT_texture_webp' ? 'WebP' : 'AVIF';

  test(`${extension}: Node's own decoder takes the PNG fallback, without a warning`, async () => {
    const { json, resources } = await file(extension, true);
    const imported = await loadGLTF(json, { resources });
    assert.deepEqual(imported.warnings, []);
    assert.deepEqual(texels(imported), PATTERN_STORED);
  });

  test(`${extension}: a decoder the application gives is handed the ${format} image`, async () => {
    for (const fallback of [true, false]) {
      const { json, resources } = await file(extension, fallback);
      const handed: { mimeType: string; bytes: number[] }[] = [];
      const imported = await loadGLTF(json, {
        resources,
        decodeImage: (bytes, mimeType) => {
          handed.push({ mimeType, bytes: Array.from(bytes) });
          return { width: 2, height: 2, data: new Uint8Array(PATTERN) };
        },
      });
      assert.deepEqual(handed, [{ mimeType: format, bytes: Array.from(FAKE_IMAGE) }], `fallback ${fallback}`);
      assert.deepEqual(imported.warnings, []);
      assert.deepEqual(texels(imported), PATTERN_STORED);
    }
  });

  test(`${extension}: without a fallback, Node's own decoder refuses naming the material slot and the format`, async () => {
    const { json, resources } = await file(extension, false);
    await assert.rejects(loadGLTF(json, { resources }), (error: unknown) => {
      assert.ok(error instanceof GLTFImportError);
      console.log(`refused: ${error.message}`);
      assert.match(
        error.message,
        new RegExp(
          `^materials\\[0\\] "tiles"\\.pbrMetallicRoughness\\.baseColorTexture: uses textures\\[0\\], which has its image only as ${name} \\(${extension}\\), which this platform's decoder does not read \\(it reads image/png and image/jpeg\\); give options\\.decodeImage`,
        ),
      );
      return true;
    });
  });

  test(`${extension}: an image index out of range is named`, async () => {
    const { json, resources } = await file(extension, true);
    ((json.textures as Record<string, unknown>[])[0]!.extensions as Record<string, { source: unknown }>)[
      extension
    ]!.source = 7;
    await assert.rejects(
      loadGLTF(json, { resources }),
      new RegExp(
        `^GLTFImportError: textures\\[0\\]\\.extensions\\.${extension}\\.source: is 7; expected an index into images \\(0–1\\)`,
      ),
    );
  });
}
