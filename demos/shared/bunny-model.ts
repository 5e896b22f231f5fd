/**
 * The Stanford bunny (a real scanned model, from the `bunny` npm package) as a mesh:
 * centred on x and z, sitting on y = 0, scaled to `height`, with area-weighted normals.
 */
import { positions, cells } from 'bunny';
import { Mesh } from '../../src/index.js';

/** A new bunny mesh `height` units tall. */
export function bunnyModel(height = 1): Mesh {
  let minX = Infinity,
    maxX = -Infinity,
    minZ = Infinity,
    maxZ = -Infinity,
    maxY = -Infinity;
  for (const [x, y, z] of positions) {
    minX = Math.min(minX, x);
    maxX = Math.max(maxX, x);
    minZ = Math.min(minZ, z);
    maxZ = Math.max(maxZ, z);
    maxY = Math.max(maxY, y);
  }
  const s = height / maxY,
    cx = (minX + maxX) / 2,
    cz = (minZ + maxZ) / 2;
  const flat = new Float32Array(positions.length * 3);
  for (const [i, [x, y, z]] of positions.entries()) flat.set([(x - cx) * s, y * s, (z - cz) * s], 3 * i);
  return new Mesh({
    name: 'Stanford bunny',
    positions: flat,
    indices: Uint32Array.from(cells.flat()),
  }).computeNormals();
}
