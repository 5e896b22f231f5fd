/**
 * The error of the glTF importer: a malformed or unsupported file. The message names
 * the part of the file at fault the way glTF tools do (`meshes[2] "wheel"
 * primitives[1]`, `nodes[4] "lamp"`, `extension "KHR_draco_mesh_compression"`), so a
 * user can find it in the file or in the authoring tool.
 */
import { SceneError } from './errors.js';

/** Raised by `loadGLTF` for a corrupt, incomplete or unsupported glTF 2.0 / GLB file. */
export class GLTFImportError extends SceneError {
  /** What in the file is at fault, e.g. `meshes[0] "bunny" primitives[0]`, `GLB header`, `buffers[1]`. */
  readonly subject: string;

  constructor(subject: string, detail: string) {
    super(`${subject}: ${detail}`);
    this.name = 'GLTFImportError';
    this.subject = subject;
  }
}
