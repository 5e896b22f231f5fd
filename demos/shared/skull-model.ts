/**
 * A procedural skull-like model for the depth-of-field focus series.
 * The repository ships no scanned model, so this one is built from a finely tessellated
 * sphere whose radius is shaped by a sum of smooth terms: an elongated cranium, brow
 * ridge, deep eye sockets, a nasal cavity, cheekbones, a narrowed jaw and a row of
 * teeth. About 46k triangles with area-weighted normals: enough detail (sockets,
 * ridges, teeth) that blur and focus are plain to see.
 */
import { Mesh } from '../../src/index.js';

/** Tessellation of the skull: segments around and from top to bottom. */
export interface SkullOptions {
  readonly around?: number;
  readonly down?: number;
}

const gauss = (d2: number, width: number) => Math.exp(-d2 / (width * width));

/**
 * Radius of the skull surface in direction (x, y, z) on the unit sphere; the face looks
 * along +z, y is up.
 */
function skullRadius(x: number, y: number, z: number): number {
  // Cranium: longer front to back, flatter at the sides, a rounded dome.
  let r = 1 / Math.hypot(x / 0.86, y / 0.98, z / 1.08);
  const front = Math.max(0, z);
  // Brow ridge above the sockets.
  r += 0.05 * gauss((y - 0.12) ** 2, 0.07) * front * gauss(x * x, 0.55);
  // Eye sockets: two deep hollows beside the face's midline.
  for (const side of [-1, 1]) {
    r -= 0.34 * gauss((x - side * 0.31) ** 2 + (y + 0.02) ** 2, 0.15) * front;
    // Cheekbones under and beside the sockets.
    r += 0.06 * gauss((x - side * 0.52) ** 2 + (y + 0.3) ** 2, 0.13) * front;
  }
  // Nasal cavity: a narrow hollow between and below the sockets.
  r -= 0.24 * gauss((x / 0.6) ** 2 + (y + 0.3) ** 2, 0.09) * front;
  // The lower face narrows into a jaw; behind and below it the skull is cut in.
  const below = Math.max(0, -y - 0.2);
  r -= 1.4 * below * below * (0.3 + 1.5 * Math.abs(x));
  // The face is flatter than the vault above it.
  r -= 0.12 * front * front * Math.max(0, -y);
  // Teeth: a ridge of small bumps along the upper jaw.
  const teeth = gauss((y + 0.56) ** 2, 0.05) * front * gauss(x * x, 0.42);
  r += 0.045 * teeth * (0.5 + 0.5 * Math.cos(Math.atan2(x, z) * 22));
  // Temples pinched a little.
  r -= 0.04 * gauss(y * y, 0.25) * gauss((Math.abs(x) - 0.8) ** 2, 0.2);
  return r;
}

/** The skull mesh, about `2 · around · down` triangles, radius about 1, face towards +z. */
export function skullModel(options: SkullOptions = {}): Mesh {
  const around = options.around ?? 192,
    down = options.down ?? 120;
  const positions: number[] = [];
  for (let j = 0; j <= down; j++) {
    const theta = (j / down) * Math.PI;
    for (let i = 0; i <= around; i++) {
      const phi = (i / around) * 2 * Math.PI;
      const x = Math.sin(theta) * Math.sin(phi),
        y = Math.cos(theta),
        z = Math.sin(theta) * Math.cos(phi);
      const r = skullRadius(x, y, z);
      positions.push(r * x, r * y, r * z);
    }
  }
  const indices: number[] = [];
  const row = around + 1;
  for (let j = 0; j < down; j++) {
    for (let i = 0; i < around; i++) {
      const a = j * row + i,
        b = a + row;
      // Counter-clockwise seen from outside; the degenerate triangles at the poles are skipped.
      if (j > 0) indices.push(a, b, a + 1);
      if (j < down - 1) indices.push(a + 1, b, b + 1);
    }
  }
  const mesh = new Mesh({ name: 'skull', positions, indices });
  mesh.computeNormals();
  return mesh;
}
