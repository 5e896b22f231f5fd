/**
 * CSG in the scene graph: solids and partial products found in the scene, drawn through the standalone
 * library in src/csg by the CSG technique; the CSG effect module.
 */
export * from './effects.js';
export * from './membership.js';
export * from './solids.js';
export * from './technique.js';
