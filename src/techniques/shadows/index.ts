/**
 * The shadow module: shadow maps (hard, soft, cube), shadow volumes and soft shadows of CSG casters,
 * with the caches that keep maps and volumes between frames.
 */
export * from './caster-solids.js';
export * from './declarations.js';
export * from './effects.js';
export * from './light-frustum.js';
export * from './lookup.js';
export * from './map-cache.js';
export * from './map-technique.js';
export * from './reflected-volume-technique.js';
export * from './technique-choice.js';
export * from './volume-cache.js';
export * from './volume-geometry.js';
export * from './volume-technique.js';
export * from './width-map.js';
