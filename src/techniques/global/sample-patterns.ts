/**
 * Deterministic sample positions for the accumulating effects. A Halton sequence
 * (bases 2 and 3) is low-discrepancy for every prefix, so an image of n samples is as
 * even as n allows and progressive refinement can continue the same sequence; the
 * concentric map (Shirley and Chiu, 1997) takes the unit square to the disc without
 * the clumping at the centre of the polar map.
 */

/** The radical inverse of `index` in `base`: the `index`-th Halton number in [0, 1). */
export function radicalInverse(index: number, base: number): number {
  let result = 0;
  let fraction = 1 / base;
  for (let i = index; i > 0; i = Math.floor(i / base)) {
    result += (i % base) * fraction;
    fraction /= base;
  }
  return result;
}

/** The `index`-th point of the Halton (2, 3) sequence in the unit square. */
export function haltonPoint(index: number): [number, number] {
  // Index 0 is the corner (0, 0); starting at 1 keeps the first sample inside.
  return [radicalInverse(index + 1, 2), radicalInverse(index + 1, 3)];
}

/** Concentric map of a point of the unit square onto the unit disc. */
export function concentricDisc([u, v]: readonly [number, number]): [number, number] {
  const a = 2 * u - 1,
    b = 2 * v - 1;
  if (a === 0 && b === 0) return [0, 0];
  if (Math.abs(a) > Math.abs(b)) {
    const phi = (Math.PI / 4) * (b / a);
    return [a * Math.cos(phi), a * Math.sin(phi)];
  }
  const phi = Math.PI / 2 - (Math.PI / 4) * (a / b);
  return [b * Math.cos(phi), b * Math.sin(phi)];
}

/** The `index`-th lens sample on the unit disc. */
export function lensSample(index: number): [number, number] {
  return concentricDisc(haltonPoint(index));
}

/** The `index`-th sub-pixel offset in [−0.5, 0.5)², in pixels. */
export function pixelSample(index: number): [number, number] {
  const [u, v] = haltonPoint(index);
  return [u - 0.5, v - 0.5];
}
