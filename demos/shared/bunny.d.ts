/** The `bunny` package (public domain): the Stanford bunny, decimated to 3 674 triangles. */
declare module 'bunny' {
  /** Vertex positions, y up, the bunny sitting on y = 0 and about 9.7 units tall. */
  export const positions: readonly (readonly [number, number, number])[];
  /** Triangles as vertex indices, counter-clockwise seen from outside. */
  export const cells: readonly (readonly [number, number, number])[];
}
