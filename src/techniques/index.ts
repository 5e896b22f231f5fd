/**
 * The techniques that evaluate a scene's declared effects: the core in core/, and one folder per
 * effect family (shadows, mirrors, transparency, highlighting, shading, csg), the global effects, culling,
 * picking and the GPU resources of a renderer.
 */
export * as core from './core/index.js';
export * as csg from './csg/index.js';
export * as culling from './culling/index.js';
export * as global from './global/index.js';
export * as highlighting from './highlighting/index.js';
export * as mirrors from './mirrors/index.js';
export * as picking from './picking/index.js';
export * as resources from './resources/index.js';
export * as shading from './shading/index.js';
export * as shadows from './shadows/index.js';
export * as transparency from './transparency/index.js';
