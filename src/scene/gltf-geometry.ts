/**
 * glTF mesh primitives as effectgraph meshes: positions, normals, one or two uv sets and
 * tangents read through the accessors (any component type, normalised integers
 * decoded, sparse accessors resolved by the reader), indices of any index type.
 * Triangle strips and fans become triangle lists, line strips and loops segment lists
 * (gltf-primitive-modes.ts); lines and points become meshes that draw them.
 */
import type { Accessor, Primitive } from '@gltf-transform/core';
import { GeometryError } from './errors.js';
import { accessorFloats } from './gltf-accessors.js';
import { GLTFImportError } from './gltf-errors.js';
import { listIndices, primitiveOfMode } from './gltf-primitive-modes.js';
import { applyUvTransform, spriteUvTransform, type UvTransform } from './gltf-texture-transform.js';
import { vertexColors } from './gltf-vertex-colors.js';
import { primitiveDeformation, unindexedDeformation } from './gltf-skins.js';
import { Mesh } from './mesh.js';

/** How normals are made for a primitive that has none. */
export type MissingNormals = 'flat' | 'smooth';

/** What the importer needs to make one primitive's mesh. */
export interface PrimitiveSource {
  readonly primitive: Primitive;
  /** `meshes[2] "wheel" primitives[1]`: where the primitive is in the file. */
  readonly subject: string;
  /** The effectgraph mesh's name. */
  readonly name: string;
  /** The TEXCOORD_n set the primitive's textures use; undefined when it has no textures. */
  readonly uvSet: number | undefined;
  /** KHR_texture_transform applied to the uvs (absent: none). */
  readonly uvTransform?: UvTransform;
  /** The set of the maps placed apart from the others (the mesh's `uvs1`); absent when none are. */
  readonly uvSet1?: number;
  /** KHR_texture_transform applied to `uvs1`. */
  readonly uvTransform1?: UvTransform;
  readonly missingNormals: MissingNormals;
  /** The glTF mesh's default morph weights (`weights`), if it has targets. */
  readonly weights?: readonly number[];
}

/** Reads index data of any glTF index type into 16- or 32-bit indices. */
function indexArray(accessor: Accessor, subject: string): Uint16Array | Uint32Array {
  const array = accessor.getArray();
  if (
    !array ||
    accessor.getElementSize() !== 1 ||
    !(array instanceof Uint8Array || array instanceof Uint16Array || array instanceof Uint32Array)
  ) {
    throw new GLTFImportError(subject, 'indices must be a SCALAR accessor of unsigned bytes, shorts or ints');
  }
  if (array instanceof Uint32Array) return Uint32Array.from(array);
  return Uint16Array.from(array);
}

/** The mesh of one primitive. Throws `GLTFImportError` naming the primitive. */
export function primitiveMesh(source: PrimitiveSource, warn: (message: string) => void): Mesh {
  const { primitive, subject, name, uvSet } = source;
  const mode = primitive.getMode();
  const drawn = primitiveOfMode(mode, subject);
  if (drawn !== 'triangles') return lineMesh(source, drawn, warn);
  const position = primitive.getAttribute('POSITION');
  if (!position) throw new GLTFImportError(subject, 'has no POSITION attribute');
  const positions = accessorFloats(position, 3, subject, 'POSITION');
  const normal = primitive.getAttribute('NORMAL');
  const tangent = primitive.getAttribute('TANGENT');
  const uvs = readUvs(primitive, uvSet, source.uvTransform, subject);
  // The second set only where a map reads it, and only beside the first.
  const uvs1 = uvs && readUvs(primitive, source.uvSet1, source.uvTransform1, subject);
  let tangents: Float32Array | undefined;
  if (tangent && normal && uvs) {
    tangents = accessorFloats(tangent, 4, subject, 'TANGENT');
    // w is ±1 by the specification; quantised or rounded files may say 0.99998.
    for (let i = 3; i < tangents.length; i += 4) tangents[i] = tangents[i]! < 0 ? -1 : 1;
  }
  const ignored = primitive.listSemantics().filter((s) => s.startsWith('COLOR_') && s !== 'COLOR_0');
  if (ignored.length > 0)
    warn(`${subject}: attributes ${ignored.join(', ')} are not imported (one vertex colour set, COLOR_0)`);
  const color = primitive.getAttribute('COLOR_0');
  let deformation = primitiveDeformation(primitive, subject, { normals: !!normal, tangents: !!tangents }, warn);
  const indexAccessor = primitive.getIndices();
  let indices = listIndices(mode, indexAccessor ? indexArray(indexAccessor, subject) : undefined, positions.length / 3);
  let normals = normal ? accessorFloats(normal, 3, subject, 'NORMAL') : undefined;
  let data = {
    positions,
    normals,
    uvs,
    uvs1,
    tangents,
    colors: color ? vertexColors(color, subject) : undefined,
    indices,
  };
  // glTF asks for flat normals where a primitive has none: one vertex per corner.
  if (!normals && source.missingNormals === 'flat' && indices) {
    data = unindexed(data, indices);
    if (!data.indices) deformation = unindexedDeformation(deformation, indices, positions.length / 3);
  }
  ({ normals, indices } = data);
  try {
    const mesh = new Mesh({
      name,
      positions: data.positions,
      normals,
      uvs: data.uvs,
      uvs1: data.uvs1,
      tangents: data.tangents,
      colors: data.colors,
      indices,
      ...deformation,
      ...(deformation.morphTargets && source.weights?.length ? { morphWeights: source.weights } : {}),
    });
    return normals ? mesh : mesh.computeNormals();
  } catch (error) {
    if (error instanceof GeometryError) throw new GLTFImportError(subject, error.message);
    throw error;
  }
}

/**
 * The mesh of a LINES, LINE_STRIP, LINE_LOOP or POINTS primitive: positions, the uvs of
 * its base colour texture (points without uvs: the texture transform of their squares),
 * vertex colours and deformation; normals and tangents are not read (it is drawn unlit,
 * as three.js draws it).
 */
function lineMesh(source: PrimitiveSource, drawn: 'lines' | 'points', warn: (message: string) => void): Mesh {
  const { primitive, subject, name } = source;
  const position = primitive.getAttribute('POSITION');
  if (!position) throw new GLTFImportError(subject, 'has no POSITION attribute');
  const positions = accessorFloats(position, 3, subject, 'POSITION');
  const ignored = primitive.listSemantics().filter((s) => s.startsWith('COLOR_') && s !== 'COLOR_0');
  if (ignored.length > 0)
    warn(`${subject}: attributes ${ignored.join(', ')} are not imported (one vertex colour set, COLOR_0)`);
  const color = primitive.getAttribute('COLOR_0');
  const indexAccessor = primitive.getIndices();
  const deformation = primitiveDeformation(primitive, subject, { normals: false, tangents: false }, warn);
  const uvs = readUvs(primitive, source.uvSet, source.uvTransform, subject);
  // Points without uvs show their texture across each point, through its transform (as three.js).
  const sprite = drawn === 'points' && !uvs && source.uvTransform;
  try {
    return new Mesh({
      name,
      positions,
      uvs,
      ...(sprite ? { spriteUvTransform: spriteUvTransform(sprite) } : {}),
      colors: color ? vertexColors(color, subject) : undefined,
      indices: listIndices(
        primitive.getMode(),
        indexAccessor ? indexArray(indexAccessor, subject) : undefined,
        positions.length / 3,
      ),
      primitive: drawn,
      ...deformation,
      ...(deformation.morphTargets && source.weights?.length ? { morphWeights: source.weights } : {}),
    });
  } catch (error) {
    if (error instanceof GeometryError) throw new GLTFImportError(subject, error.message);
    throw error;
  }
}

/** The primitive's TEXCOORD_`set` with its transform and v flipped, or undefined when it has none. */
function readUvs(
  primitive: Primitive,
  set: number | undefined,
  transform: UvTransform | undefined,
  subject: string,
): Float32Array | undefined {
  const uv = set === undefined ? null : primitive.getAttribute(`TEXCOORD_${set}`);
  if (!uv) return undefined;
  const uvs = accessorFloats(uv, 2, subject, `TEXCOORD_${set}`);
  if (transform) applyUvTransform(uvs, transform);
  // glTF's v runs down the image, effectgraph's up (see gltf-images.ts).
  for (let i = 1; i < uvs.length; i += 2) uvs[i] = 1 - uvs[i]!;
  return uvs;
}

interface VertexArrays {
  positions: Float32Array;
  normals: Float32Array | undefined;
  uvs: Float32Array | undefined;
  uvs1: Float32Array | undefined;
  tangents: Float32Array | undefined;
  colors: Float32Array | undefined;
  indices: Uint16Array | Uint32Array | undefined;
}

/**
 * The same triangles with every corner its own vertex (so computed normals are per
 * face); malformed indices are left as they are for Mesh validation, which names them.
 */
function unindexed(data: VertexArrays, indices: Uint16Array | Uint32Array): VertexArrays {
  const vertexCount = data.positions.length / 3;
  const spread = (array: Float32Array | undefined, size: number): Float32Array | undefined => {
    if (!array) return undefined;
    const out = new Float32Array(indices.length * size);
    for (const [corner, v] of indices.entries()) out.set(array.subarray(v * size, v * size + size), corner * size);
    return out;
  };
  if (indices.length % 3 !== 0) return data;
  for (let i = 0; i < indices.length; i++) {
    if (indices[i]! >= vertexCount) return data;
  }
  return {
    positions: spread(data.positions, 3)!,
    normals: undefined,
    uvs: spread(data.uvs, 2),
    uvs1: spread(data.uvs1, 2),
    tangents: spread(data.tangents, 4),
    colors: spread(data.colors, 4),
    indices: undefined,
  };
}
