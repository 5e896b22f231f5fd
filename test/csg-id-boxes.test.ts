/**
 * The boxes read from an ID texture (idBoxes): each primitive ID's rectangle, all IDs'
 * and the marked texels', against a texel-by-texel reference on random textures with
 * long runs, short runs, marks and the SCS count filter.
 */
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { idBoxes } from '../src/csg/id-boxes.js';
import type { Rect } from '../src/csg/screen-bounds.js';

/** The boxes by definition: every texel looked at on its own. */
function referenceBoxes(pixels: Uint8Array, rect: Rect, alpha?: number) {
  const [x, y, w, h] = rect;
  const grow = (b: Rect | undefined, c: number, r: number): Rect => {
    if (!b) return [x + c, y + r, 1, 1];
    const x0 = Math.min(b[0], x + c);
    const y0 = Math.min(b[1], y + r);
    return [x0, y0, Math.max(b[0] + b[2], x + c + 1) - x0, Math.max(b[1] + b[3], y + r + 1) - y0];
  };
  const ids = new Map<number, Rect>();
  let box: Rect | undefined;
  let marked: Rect | undefined;
  for (let r = 0; r < h; r++)
    for (let c = 0; c < w; c++) {
      const o = (r * w + c) * 4;
      const [red, green, blue, a] = [pixels[o]!, pixels[o + 1]!, pixels[o + 2]!, pixels[o + 3]!];
      if (alpha !== undefined && a !== alpha) continue;
      const id = red | (green << 8) | (blue << 16);
      if (id !== 0) {
        ids.set(id, grow(ids.get(id), c, r));
        box = grow(box, c, r);
      }
      if (a !== 0) marked = grow(marked, c, r);
    }
  return { ids, box, marked };
}

/** A w × h RGBA texture of runs: mostly long runs of few IDs, some single texels, some marks. */
function randomTexture(w: number, h: number, seed: number): Uint8Array {
  let s = seed;
  const rand = () => {
    s = (s * 1664525 + 1013904223) >>> 0;
    return s / 2 ** 32;
  };
  const pixels = new Uint8Array(w * h * 4);
  let i = 0;
  while (i < w * h) {
    const run = rand() < 0.3 ? 1 : 1 + Math.floor(rand() * w * 1.5);
    const id = rand() < 0.3 ? 0 : rand() < 0.05 ? 1 + Math.floor(rand() * 0xffffff) : 1 + Math.floor(rand() * 6);
    const a = rand() < 0.5 ? 0 : 1 + Math.floor(rand() * 3);
    for (let k = 0; k < run && i < w * h; k++, i++) {
      pixels.set([id & 0xff, (id >> 8) & 0xff, id >> 16, a], i * 4);
    }
  }
  return pixels;
}

test('idBoxes gives the boxes of a texel-by-texel reading on 200 random textures, each unfiltered and filtered by counts 0, 1 and 2 (runs across rows, marks)', () => {
  let compared = 0;
  for (let seed = 1; seed <= 200; seed++) {
    const w = 1 + (seed % 37);
    const h = 1 + ((seed * 7) % 23);
    const rect: Rect = [seed % 5, seed % 3, w, h];
    const pixels = randomTexture(w, h, seed);
    for (const alpha of [undefined, 0, 1, 2]) {
      const got = idBoxes(pixels, rect, alpha);
      const want = referenceBoxes(pixels, rect, alpha);
      const where = `seed ${seed}, ${w}×${h}, alpha ${alpha}`;
      assert.deepEqual(
        [...got.ids].sort((a, b) => a[0] - b[0]),
        [...want.ids].sort((a, b) => a[0] - b[0]),
        `ID boxes, ${where}`,
      );
      assert.deepEqual(got.box, want.box, `all IDs' box, ${where}`);
      assert.deepEqual(got.marked, want.marked, `marked box, ${where}`);
      compared++;
    }
  }
  assert.equal(compared, 800);
});

test('idBoxes: an empty texture names nothing, and one texel in a corner is its own box', () => {
  const w = 9;
  const h = 4;
  const empty = idBoxes(new Uint8Array(w * h * 4), [10, 20, w, h]);
  assert.equal(empty.ids.size, 0);
  assert.equal(empty.box, undefined);
  assert.equal(empty.marked, undefined);
  const one = new Uint8Array(w * h * 4);
  one.set([3, 0, 0, 1], (w * h - 1) * 4);
  const got = idBoxes(one, [10, 20, w, h]);
  assert.deepEqual([...got.ids], [[3, [18, 23, 1, 1]]]);
  assert.deepEqual(got.box, [18, 23, 1, 1]);
  assert.deepEqual(got.marked, [18, 23, 1, 1]);
  assert.equal(idBoxes(one, [10, 20, w, h], 2).ids.size, 0, 'the count filter leaves out a texel of another count');
});
