import type { Rect } from './screen-bounds.js';

/** What a read-back ID texture holds: each primitive ID's box, and the boxes of all IDs and of the marked texels. */
export interface IdBoxes {
  /** The smallest rectangle around each ID's texels (RGB; 0, nothing, left out). */
  readonly ids: Map<number, Rect>;
  /** The smallest rectangle around every ID's texels, if any. */
  readonly box?: Rect;
  /** The smallest rectangle around the texels whose alpha byte is not 0 (among those `alpha` keeps), if any. */
  readonly marked?: Rect;
}

/**
 * The boxes of the ID texture's texels inside `rect` (viewport-relative, whole pixels),
 * read back as RGBA bytes, rows bottom up. With `alpha`, only texels whose alpha byte equals
 * it count (SCS: the intersection's count of back faces behind).
 */
export function idBoxes(pixels: Uint8Array, rect: Rect, alpha?: number): IdBoxes {
  const [x, y, w, h] = rect;
  // One 32-bit word per texel, R in the low byte on the little-endian machines WebGL runs on. Each run of equal
  // words in a row widens its ID's box and the marks' box once: [x0, x1, y0, y1], inclusive. Scanning runs rather
  // than texels keeps the per-texel work to one compare (4.3–5.2 → 1.5–1.8 ns per texel).
  const words = new Uint32Array(pixels.buffer, pixels.byteOffset, w * h);
  const boxes = new Map<number, [number, number, number, number]>();
  let lastId = 0;
  let last: [number, number, number, number] | undefined;
  let mx0 = w,
    mx1 = -1,
    my0 = -1,
    my1 = -1;
  for (let row = 0, rowStart = 0; row < h; row++, rowStart += w) {
    const rowEnd = rowStart + w;
    for (let i = rowStart; i < rowEnd; ) {
      const word = words[i]!;
      const first = i;
      do i++;
      while (i < rowEnd && words[i] === word);
      if (word === 0 || (alpha !== undefined && word >>> 24 !== alpha)) continue;
      const x0 = first - rowStart;
      const x1 = i - 1 - rowStart;
      const id = word & 0xffffff;
      if (id !== 0) {
        if (id !== lastId) {
          lastId = id;
          last = boxes.get(id);
          if (!last) {
            last = [x0, x1, row, row];
            boxes.set(id, last);
          }
        }
        const b = last!;
        if (x0 < b[0]) b[0] = x0;
        if (x1 > b[1]) b[1] = x1;
        b[3] = row;
      }
      if (word >>> 24 !== 0) {
        if (x0 < mx0) mx0 = x0;
        if (x1 > mx1) mx1 = x1;
        if (my0 < 0) my0 = row;
        my1 = row;
      }
    }
  }
  const ids = new Map<number, Rect>();
  let bx0 = w,
    bx1 = -1,
    by0 = h,
    by1 = -1;
  for (const [id, [x0, x1, y0, y1]] of boxes) {
    ids.set(id, [x + x0, y + y0, x1 - x0 + 1, y1 - y0 + 1]);
    bx0 = Math.min(bx0, x0);
    bx1 = Math.max(bx1, x1);
    by0 = Math.min(by0, y0);
    by1 = Math.max(by1, y1);
  }
  const found: Rect | undefined = bx1 < 0 ? undefined : [x + bx0, y + by0, bx1 - bx0 + 1, by1 - by0 + 1];
  const markedRect: Rect | undefined = mx1 < 0 ? undefined : [x + mx0, y + my0, mx1 - mx0 + 1, my1 - my0 + 1];
  return { ids, ...(found ? { box: found } : {}), ...(markedRect ? { marked: markedRect } : {}) };
}
