/**
 * A point without uvs textured across its square in Chromium: gl_PointCoord runs down
 * the square there as in headless-gl, so the image stands upright and a sprite uv
 * transform turns it the same way. Every pixel of a 16-px point with a 4 × 4 texture of
 * 16 colours against the CPU lookup. Needs Chromium (scripts/chromium.mjs) and the built demos.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Material } from '../src/scene/material.js';
import { Mesh } from '../src/scene/mesh.js';
import { Scene } from '../src/scene/scene.js';
import { saveScene } from '../src/scene/scene-file.js';
import { Shape } from '../src/scene/shape.js';
import { Texture } from '../src/scene/texture.js';
import { useGallerySession } from './helpers/gallery-session.js';
import { patient } from './helpers/patience.js';
import { squareView } from './helpers/square-view.js';

const session = useGallerySession();
const size = 64;

/** Texel (column, row) counted from the image's bottom row, as effectgraph stores pixels. */
const texel = (column: number, row: number): [number, number, number] => [
  40 + 60 * column,
  20 + 60 * row,
  230 - 50 * column,
];
const pixels = new Uint8Array(64);
for (let row = 0; row < 4; row++)
  for (let column = 0; column < 4; column++) pixels.set([...texel(column, row), 255], 4 * (row * 4 + column));

/** A quarter turn: u = 1 − y, v = x (the image turned clockwise across the square). */
const quarterTurn = [0, 1, -1, 0, 1, 0];

function sceneFile(spriteUvTransform?: number[]) {
  const mesh = new Mesh({
    positions: [0, 0, 0],
    primitive: 'points',
    pointSize: 16,
    ...(spriteUvTransform ? { spriteUvTransform } : {}),
  });
  const shape = new Shape(mesh, {
    attributes: [
      new Texture({ width: 4, height: 4, data: pixels }, { filter: 'nearest', mipmaps: false }),
      new Material({ diffuse: [1, 1, 1] }),
    ],
  });
  const camera = squareView();
  return JSON.parse(JSON.stringify(saveScene(new Scene([shape]), camera)));
}

/** Pixels of the 16 × 16 square (24…39) off the lookup at uv(x, y) (square coordinates, y up) by more than 1/255. */
function wrongPixels(image: Buffer, uv: (x: number, y: number) => [number, number]): number {
  let wrong = 0;
  for (let py = 24; py < 40; py++)
    for (let px = 24; px < 40; px++) {
      const [u, v] = uv((px + 0.5 - 24) / 16, (py + 0.5 - 24) / 16);
      const want = texel(Math.floor(u * 4), Math.floor(v * 4));
      const p = 4 * (py * size + px);
      if (want.some((c, k) => Math.abs(image[p + k]! - c) > 1)) wrong++;
    }
  return wrong;
}

test('a point without uvs shows its texture upright across its square in Chromium, and turned by spriteUvTransform', {
  timeout: patient(90_000),
}, async () => {
  const page = await session.chromium.browser.newPage();
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
  await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
  const render = async (json: unknown) =>
    Buffer.from((await page.evaluate((j, w) => window.renderSceneJSON(j, w, w), json, size)).pixels, 'base64');
  const upright = await render(sceneFile());
  const turned = await render(sceneFile(quarterTurn));
  const uprightWrong = wrongPixels(upright, (x, y) => [x, y]);
  const turnedWrong = wrongPixels(turned, (x, y) => [1 - y, x]);
  const flipped = wrongPixels(upright, (x, y) => [x, 1 - y]);
  console.log(
    `Chromium sprite texture, 256 px each: ${uprightWrong} px off upright, ${turnedWrong} px off turned (a flipped image would be ${flipped} px off)`,
  );
  assert.equal(uprightWrong, 0);
  assert.equal(turnedWrong, 0);
  assert.ok(flipped > 100);
  assert.deepEqual(errors, []);
  await page.close();
});
