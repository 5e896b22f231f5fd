/**
 * Vertex streams for bump mapping a mesh that has no tangents (§6.4.4): derived on a
 * copy, so the application's mesh keeps exactly the streams it was given.
 */
import { Mesh } from '../scene/mesh.js';
import type { MeshStreams } from './mesh-buffers.js';

/** Normals (the mesh's own, or area-weighted ones), uvs and generated tangents. */
export function tangentStreams(mesh: Mesh): MeshStreams {
  if (!mesh.uvs) throw new TypeError(`${mesh.name || 'mesh'}: tangents need uvs`);
  const copy = new Mesh({ positions: mesh.positions, uvs: mesh.uvs, ...(mesh.normals ? { normals: mesh.normals } : {}), ...(mesh.indices ? { indices: mesh.indices } : {}) });
  copy.computeTangents();
  return { normals: copy.normals, uvs: copy.uvs, tangents: copy.tangents };
}
