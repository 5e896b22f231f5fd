/**
 * The core of evaluation: the pre-inspection, pass declarations and planning, the
 * TechniqueProcessor, frame services, draw items, the effect-module interfaces, the core renderer
 * and explain(); it names no effect.
 */
export * from './depth-convention.js';
export * from './draw-item.js';
export * from './effect-module.js';
export * from './engine.js';
export * from './explain.js';
export * from './float32-range.js';
export * from './frame-output.js';
export * from './frame-services.js';
export * from './inspection.js';
export * from './main-technique.js';
export * from './pass-declaration.js';
export * from './pass-planner.js';
export * from './pass-view.js';
export * from './renderer.js';
export * from './renderer-options.js';
export * from './scene-evaluation.js';
export * from './scene-inspection.js';
export * from './shape-drawing.js';
export * from './state-sorting.js';
export * from './technique.js';
export * from './technique-processor.js';
