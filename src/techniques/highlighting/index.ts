/**
 * Highlighting: silhouettes, halos and texture edges, and the outline and edge geometry they draw.
 */
export * from './edge-geometry.js';
export * from './effects.js';
export * from './halo-technique.js';
export * from './silhouette-technique.js';
export * from './texture-edges-technique.js';
