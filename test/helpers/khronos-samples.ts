/**
 * Paths of the Khronos glTF sample models that Debian's `assimp-testmodels` package
 * installs (scripts/setup.mjs installs it for the tests). A missing model is an error
 * naming the package, never a skipped test.
 */
import { existsSync } from 'node:fs';
import { join } from 'node:path';

/** Where `assimp-testmodels` puts its glTF 2.0 models. */
export const KHRONOS_SAMPLES_DIR = '/usr/share/assimp/models/glTF2';

/**
 * The absolute path of one sample model, e.g. `khronosSample('simple_skin/simple_skin.gltf')`.
 * @throws Error naming the file and the Debian package when it is not installed.
 */
export function khronosSample(relativePath: string): string {
  const path = join(KHRONOS_SAMPLES_DIR, relativePath);
  if (!existsSync(path)) {
    throw new Error(
      `glTF sample model ${path} is missing: install Debian's assimp-testmodels package (npm test's set-up does, as root)`,
    );
  }
  return path;
}
