/**
 * Vertex streams for bump mapping a mesh, with tangents and normals derived where it lacks them:
 * derived on a copy, so the application's mesh keeps exactly the streams it was given.
 */
import { Mesh } from '../../scene/mesh.js';
import { type MeshStreams, uvStream } from '../resources/mesh-buffers.js';

/**
 * Normals (the mesh's own, or area-weighted ones), uvs and tangents (the mesh's own, or
 * generated along uv set `set`, the one that places the normal map): the streams of a bump-mapped draw.
 */
export function tangentStreams(mesh: Mesh, set: 'uvs' | 'uvs1'): MeshStreams {
  const uvs = mesh[set];
  if (!uvs) throw new TypeError(`${mesh.name || 'mesh'}: tangents need ${set}`);
  const copy = new Mesh({
    positions: mesh.positions,
    uvs,
    ...(mesh.normals ? { normals: mesh.normals } : {}),
    ...(mesh.indices ? { indices: mesh.indices } : {}),
  });
  if (!mesh.tangents) copy.computeTangents();
  else if (!mesh.normals) copy.computeNormals();
  return { normals: copy.normals, uvs: uvStream(mesh), tangents: mesh.tangents ?? copy.tangents, colors: mesh.colors };
}
