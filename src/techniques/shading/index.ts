/**
 * Local techniques (the shaders of shapes): the standard shader, bump mapping, physically based
 * shading, the NPR shaders and edge enhancement, with the shading options and light uniforms they read.
 */
export * from './bump-shader.js';
export * from './edge-enhancement-shader.js';
export * from './edge-enhancement-technique.js';
export * from './effects.js';
export * from './gooch-shader.js';
export * from './hatching-shader.js';
export * from './light-uniforms.js';
export * from './npr-shader.js';
export * from './npr-shaders.js';
export * from './options.js';
export * from './pbr-effects.js';
export * from './pbr-shader.js';
export * from './shader.js';
export * from './shader-scheduler.js';
export * from './standard-shader.js';
export * from './tangent-streams.js';
export * from './toon-shader.js';
