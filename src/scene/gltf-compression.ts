/**
 * Compressed glTF geometry: KHR_draco_mesh_compression and EXT_meshopt_compression,
 * read by @gltf-transform/extensions with the draco3d and meshoptimizer decoders. The
 * decoders are optional peer dependencies, imported only when a file uses their
 * extension, so an application whose files are not compressed needs neither. The
 * importer imports this module itself only for such a file, so bundlers that split
 * code put it, the extension readers and the decoders in a chunk of their own.
 */
import type { Extension } from '@gltf-transform/core';
import { EXTMeshoptCompression, KHRDracoMeshCompression } from '@gltf-transform/extensions';
import { GLTFImportError } from './gltf-errors.js';

/**
 * Decoders for compressed files, for platforms where the importer cannot `import()`
 * them itself (a browser page whose bundler leaves them out, or a decoder served from
 * elsewhere). Each is what its npm package makes: `await draco3d.createDecoderModule()`
 * and meshoptimizer's `MeshoptDecoder`.
 */
export interface GLTFDecoders {
  /** A draco3d decoder module, for KHR_draco_mesh_compression. */
  readonly draco?: unknown;
  /** meshoptimizer's `MeshoptDecoder`, for EXT_meshopt_compression. */
  readonly meshopt?: unknown;
}

/** The reader extension classes and their dependencies for a file that uses `extensionsUsed`. */
export interface CompressionReaders {
  readonly extensions: (typeof Extension)[];
  readonly dependencies: Record<string, unknown>;
}

/** The error for a decoder package that could not be imported, naming the extension and the package. */
export function missingDecoder(extension: string, pkg: string, error: unknown): GLTFImportError {
  return new GLTFImportError(
    `extension "${extension}"`,
    `the file is compressed with it and its decoder could not be loaded (${(error as Error).message}); install the npm package "${pkg}" (an optional peer dependency of effectgraph), or pass options.decoders`,
  );
}

// Each import() stands inside its try block: bundlers then treat a decoder package that
// is not installed as optional (esbuild warns instead of failing), so bundles build without it.
async function instantiateDraco(): Promise<unknown> {
  try {
    const draco = await import('draco3d');
    return await draco.createDecoderModule({});
  } catch (error) {
    throw missingDecoder('KHR_draco_mesh_compression', 'draco3d', error);
  }
}

// One decoder instance (a WebAssembly module and its memory) for every Draco file of the
// process; a failed load is forgotten, so installing the package later works.
let draco: Promise<unknown> | undefined;
function loadDraco(): Promise<unknown> {
  draco ??= instantiateDraco().catch((error: unknown) => {
    draco = undefined;
    throw error;
  });
  return draco;
}

async function loadMeshopt(): Promise<unknown> {
  try {
    return (await import('meshoptimizer/decoder')).MeshoptDecoder;
  } catch (error) {
    throw missingDecoder('EXT_meshopt_compression', 'meshoptimizer', error);
  }
}

/**
 * The extension readers a file with these `extensionsUsed` needs, with their decoders
 * loaded; none for a file without compression.
 */
export async function compressionReaders(used: readonly string[], given: GLTFDecoders): Promise<CompressionReaders> {
  const extensions: (typeof Extension)[] = [];
  const dependencies: Record<string, unknown> = {};
  if (used.includes('KHR_draco_mesh_compression')) {
    dependencies['draco3d.decoder'] = given.draco ?? (await loadDraco());
    extensions.push(KHRDracoMeshCompression);
  }
  if (used.includes('EXT_meshopt_compression')) {
    const decoder = (given.meshopt ?? (await loadMeshopt())) as { ready?: Promise<void>; supported?: boolean };
    await decoder.ready;
    if (decoder.supported === false)
      throw new GLTFImportError(
        'extension "EXT_meshopt_compression"',
        "meshoptimizer's decoder needs WebAssembly, which this platform does not offer",
      );
    dependencies['meshopt.decoder'] = decoder;
    extensions.push(EXTMeshoptCompression);
  }
  return { extensions, dependencies };
}
