/**
 * Reflections: planar mirrors through the stencil buffer or a texture, environment mirrors through cube maps,
 * and the reflected view, oblique near plane and culling they share.
 */
export * from './culling.js';
export * from './effects.js';
export * from './environment-map-cache.js';
export * from './environment-technique.js';
export * from './oblique-projection.js';
export * from './reflected-view.js';
export * from './reflection-lookup.js';
export * from './stencil-technique.js';
export * from './texture-technique.js';
