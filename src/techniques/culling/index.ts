/**
 * View-frustum culling per pass: the view volume of a pass, the bounds hierarchy and the culling index.
 */
export * from './bounds-hierarchy.js';
export * from './pass-culling.js';
export * from './view-frustum.js';
