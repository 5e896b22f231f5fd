/**
 * The GPU caches of one renderer: mesh buffers, scene textures, outline geometry, and the
 * caches effect modules add; everything here is recreated from scene data after a context restore.
 */
export * from './mesh-buffers.js';
export * from './outline-geometry.js';
export * from './render-resources.js';
export * from './texture-cache.js';
