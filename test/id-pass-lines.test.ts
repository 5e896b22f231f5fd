/**
 * Lines and points in the GPU id pass: their ids cover the pixels the main pass draws
 * them on — a 1-px band around each segment, a pointSize square around each point —
 * and a nearer surface hides them there as it does in the image. Compared with a CPU
 * rasterisation of the segment and the square, and pixel for pixel with the rendered frame.
 */
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { box } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Material } from '../src/scene/material.js';
import { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';
import { renderIdBuffer } from '../src/techniques/picking/id-pass.js';
import { Renderer } from '../src/renderer.js';
import { squarePoint, squareView } from './helpers/square-view.js';

const size = 64;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());

const camera = squareView();
/** The world point at window position (x, y). */
const at = (x: number, y: number, z = 0): number[] => squarePoint(size, x, y, z);

test('lines and points draw their ids where the main pass draws them, hidden by nearer surfaces', () => {
  // Depth-first numbers: 0 the line, 1 the points, 2 the box in front of the line's right part.
  const a = [6, 12.3],
    b = [58, 50.6];
  const line = new Shape(new Mesh({ positions: [...at(a[0]!, a[1]!), ...at(b[0]!, b[1]!)], primitive: 'lines' }), {
    material: new Material({ diffuse: [0, 1, 0] }),
  });
  const points = new Shape(
    new Mesh({ positions: [...at(14.5, 52.5), ...at(30.5, 6.5)], primitive: 'points', pointSize: 5 }),
    { material: new Material({ diffuse: [0, 0, 1] }) },
  );
  // A box over window x 40…64 in front of the line (z = 1), glowing red with no light in the scene.
  const cover = new Group([
    Transform.translate(...(at(52, 32, 1) as [number, number, number])),
    new Shape(box({ width: 0.75, height: 2, depth: 0.2 }), {
      material: new Material({ diffuse: [0, 0, 0], specular: [0, 0, 0], emissive: [1, 0, 0] }),
    }),
  ]);
  const root = new Group([line, points, cover]);
  const scene = new Scene([root]);
  const ids = renderIdBuffer(device, root, camera);
  const renderer = new Renderer(device);
  let image: Uint8Array;
  try {
    renderer.render(scene, camera);
    image = device.readPixels();
  } finally {
    renderer.dispose();
  }
  let stray = 0,
    missing = 0,
    unlikeImage = 0,
    lineIds = 0,
    pointIds = 0;
  const dx = b[0]! - a[0]!,
    dy = b[1]! - a[1]!,
    length = Math.hypot(dx, dy);
  for (let y = 0; y < size; y++)
    for (let x = 0; x < size; x++) {
      const p = y * size + x;
      const id = ids.ids[p]!;
      const [cx, cy] = [x + 0.5, y + 0.5];
      const t = Math.max(0, Math.min(1, ((cx - a[0]!) * dx + (cy - a[1]!) * dy) / (length * length)));
      const distance = Math.hypot(cx - a[0]! - t * dx, cy - a[1]! - t * dy);
      const inSquare = [
        [14, 52],
        [30, 6],
      ].some(([px, py]) => Math.abs(x - px!) <= 2 && Math.abs(y - py!) <= 2);
      if (id === 0) {
        lineIds++;
        // In the 1-px band of the segment, and left of the box.
        if (distance > 1 || x >= 40) stray++;
      }
      if (id === 1) {
        pointIds++;
        if (!inSquare) stray++;
      }
      if (inSquare && id !== 1) missing++;
      // The image shows the line (green) exactly where the id is the line's, the points (blue) where theirs.
      const shows = image[4 * p + 1]! > 128 ? 0 : image[4 * p + 2]! > 128 ? 1 : image[4 * p]! > 128 ? 2 : -1;
      if (shows !== id) unlikeImage++;
    }
  // Every sample of the segment left of the box, 1 px from its ends, has a line id among the 3 × 3 around it.
  for (let d = 1; d <= length - 1; d += 0.5) {
    const q = [a[0]! + (dx * d) / length, a[1]! + (dy * d) / length];
    if (q[0]! >= 39) continue;
    let found = false;
    for (let oy = -1; oy <= 1; oy++)
      for (let ox = -1; ox <= 1; ox++)
        if (ids.ids[(Math.floor(q[1]!) + oy) * size + Math.floor(q[0]!) + ox] === 0) found = true;
    if (!found) missing++;
  }
  console.log(
    `id pass: ${lineIds} px of the line, ${pointIds} of the points (2 × 25); ${stray} outside the band or square or behind the box, ${missing} uncovered, ${unlikeImage} px where the frame shows another shape`,
  );
  assert.ok(lineIds > 30, 'the line has no ids');
  assert.equal(pointIds, 50);
  assert.equal(stray, 0);
  assert.equal(missing, 0);
  assert.equal(unlikeImage, 0);
});

test("an id image of another size scales a point's square as it scales the frame", () => {
  // A 16-px point of the 64² frame covers 16² of 64²: 6.25 % of any id image of the frame.
  const point = new Shape(new Mesh({ positions: at(32, 32), primitive: 'points', pointSize: 16 }));
  const root = new Group([point]);
  const covered = (n: number): number => {
    const ids = renderIdBuffer(device, root, camera, { width: n, height: n });
    let count = 0;
    for (const id of ids.ids) if (id >= 0) count++;
    return count / (n * n);
  };
  const full = covered(size);
  const half = covered(size / 2);
  console.log(`16-px point: ${(full * 100).toFixed(2)} % of a 64² id image, ${(half * 100).toFixed(2)} % of a 32² one`);
  assert.equal(full, 0.0625);
  assert.equal(half, 0.0625);
});
