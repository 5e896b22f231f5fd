// Writes the gallery's sample model, demos/dist/models/bunny.glb, at demo-build time
// (no binary is committed): the Stanford bunny from the `bunny` npm package on a
// checker-textured plinth, as glTF 2.0 written by @gltf-transform/core, so the glTF page
// loads a real GLB through the importer as a user's file would be.
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname } from 'node:path';
import { Document, WebIO } from '@gltf-transform/core';
import bunny from 'bunny';
import pngjs from 'pngjs';

/** Area-weighted vertex normals (the package has positions and triangles only). */
function vertexNormals(positions, cells) {
  const n = new Float32Array(positions.length * 3);
  for (const [a, b, c] of cells) {
    const [pa, pb, pc] = [positions[a], positions[b], positions[c]];
    const u = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]],
      v = [pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]];
    const f = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    for (const i of [a, b, c]) for (let k = 0; k < 3; k++) n[3 * i + k] += f[k];
  }
  for (let i = 0; i < positions.length; i++) {
    const l = Math.hypot(n[3 * i], n[3 * i + 1], n[3 * i + 2]) || 1;
    for (let k = 0; k < 3; k++) n[3 * i + k] /= l;
  }
  return n;
}

/** A checker PNG, 8 × 8 squares of 8 texels. */
function checker() {
  const png = new pngjs.PNG({ width: 64, height: 64 });
  for (let y = 0; y < 64; y++) {
    for (let x = 0; x < 64; x++) {
      const light = ((x >> 3) + (y >> 3)) % 2 === 0;
      png.data.set(light ? [222, 214, 196, 255] : [70, 92, 120, 255], (y * 64 + x) * 4);
    }
  }
  return new Uint8Array(pngjs.PNG.sync.write(png));
}

/** A box from (−w/2, 0, −d/2) to (w/2, h, d/2) with per-face normals, uvs one unit per `tile` on every face. */
function box(w, h, d, tile) {
  const positions = [],
    normals = [],
    uvs = [],
    indices = [];
  const faces = [
    [
      [0, 1, 0],
      [-1, 1, 1],
      [1, 1, 1],
      [1, 1, -1],
      [-1, 1, -1],
    ],
    [
      [0, -1, 0],
      [-1, 0, -1],
      [1, 0, -1],
      [1, 0, 1],
      [-1, 0, 1],
    ],
    [
      [0, 0, 1],
      [-1, 0, 1],
      [1, 0, 1],
      [1, 1, 1],
      [-1, 1, 1],
    ],
    [
      [0, 0, -1],
      [1, 0, -1],
      [-1, 0, -1],
      [-1, 1, -1],
      [1, 1, -1],
    ],
    [
      [1, 0, 0],
      [1, 0, 1],
      [1, 0, -1],
      [1, 1, -1],
      [1, 1, 1],
    ],
    [
      [-1, 0, 0],
      [-1, 0, -1],
      [-1, 0, 1],
      [-1, 1, 1],
      [-1, 1, -1],
    ],
  ];
  for (const [normal, ...corners] of faces) {
    const base = positions.length / 3;
    corners.forEach(([x, y, z]) => {
      const p = [(x * w) / 2, y * h, (z * d) / 2];
      positions.push(...p);
      normals.push(...normal);
      // The face's two other axes, v down as glTF's image rows run, so squares stay square.
      const [a, b] = normal[1] !== 0 ? [p[0], p[2]] : normal[2] !== 0 ? [p[0], -p[1]] : [p[2], -p[1]];
      uvs.push(a / tile, b / tile);
    });
    indices.push(base, base + 1, base + 2, base, base + 2, base + 3);
  }
  return {
    positions: new Float32Array(positions),
    normals: new Float32Array(normals),
    uvs: new Float32Array(uvs),
    indices: new Uint16Array(indices),
  };
}

/** Writes the sample GLB to `path`; returns its size in bytes. */
export async function writeSampleGLB(path) {
  const doc = new Document();
  doc.getRoot().getAsset().generator = 'effectgraph scripts/sample-gltf.mjs';
  const buffer = doc.createBuffer();
  const accessor = (type, array) => doc.createAccessor().setType(type).setArray(array).setBuffer(buffer);
  const positions = Float32Array.from(bunny.positions.flat());
  const fur = doc
    .createMaterial('fur')
    .setBaseColorFactor([0.78, 0.6, 0.42, 1])
    .setMetallicFactor(0)
    .setRoughnessFactor(0.55);
  const bunnyMesh = doc.createMesh('Stanford bunny').addPrimitive(
    doc
      .createPrimitive()
      .setAttribute('POSITION', accessor('VEC3', positions))
      .setAttribute('NORMAL', accessor('VEC3', vertexNormals(bunny.positions, bunny.cells)))
      .setIndices(accessor('SCALAR', Uint16Array.from(bunny.cells.flat())))
      .setMaterial(fur),
  );
  const plinth = box(14, 1.2, 9, 7);
  const tiles = doc.createTexture('checker').setImage(checker()).setMimeType('image/png');
  const stone = doc
    .createMaterial('checker stone')
    .setBaseColorTexture(tiles)
    .setMetallicFactor(0)
    .setRoughnessFactor(0.8);
  const plinthMesh = doc
    .createMesh('plinth')
    .addPrimitive(
      doc
        .createPrimitive()
        .setAttribute('POSITION', accessor('VEC3', plinth.positions))
        .setAttribute('NORMAL', accessor('VEC3', plinth.normals))
        .setAttribute('TEXCOORD_0', accessor('VEC2', plinth.uvs))
        .setIndices(accessor('SCALAR', plinth.indices))
        .setMaterial(stone),
    );
  // The package's bunny is about 9.7 units tall with its base near y = 0; it stands on the plinth.
  const root = doc
    .createNode('exhibit')
    .addChild(doc.createNode('plinth').setMesh(plinthMesh))
    .addChild(doc.createNode('bunny').setTranslation([0, 1.2, 0]).setMesh(bunnyMesh));
  doc.createScene('bunny on a plinth').addChild(root);
  const glb = await new WebIO().writeBinary(doc);
  mkdirSync(dirname(path), { recursive: true });
  writeFileSync(path, glb);
  return glb.byteLength;
}
