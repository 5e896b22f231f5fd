/**
 * effectgraph/csg: image-based CSG in the depth buffer, standalone — it needs a
 * WebGL2 context (or an effectgraph device) and nothing of the scene graph. Three
 * nouns: a {@link Primitive} the application draws itself, {@link renderCSG} with its
 * options and report, and the shading pass {@link shadeCSG} (plus
 * {@link shadeNearCaps} where the near plane cuts the solid). See docs/csg.md.
 *
 * @module csg
 */
export * from './csg/index.js';
