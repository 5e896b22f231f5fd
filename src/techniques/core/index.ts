/**
 * The core of evaluation: the engine's traversal, pre-inspection, pass declarations and planning,
 * the TechniqueProcessor, frame services, draw items, the renderer and explain(); it names no effect's technique.
 */
export * from './depth-convention.js';
export * from './draw-item.js';
export * from './effect-module.js';
export * from './engine.js';
export * from './explain.js';
export * from './float32-range.js';
export * from './frame-services.js';
export * from './inspection.js';
export * from './main-technique.js';
export * from './mesh-buffers.js';
export * from './pass-declaration.js';
export * from './pass-planner.js';
export * from './pass-view.js';
export * from './present-pass.js';
export * from './render-resources.js';
export * from './renderer.js';
export * from './state-sorting.js';
export * from './technique.js';
export * from './technique-processor.js';
export * from './texture-cache.js';
