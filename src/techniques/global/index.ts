/**
 * Global effects: the MultiSceneRenderer that evaluates the scene as often as accumulation, stereo and
 * post filters need, with their sample patterns, sub-frames and full-screen passes.
 */
export * from './accumulator.js';
export * from './image-filter-passes.js';
export * from './motion-trails.js';
export * from './multi-scene-renderer.js';
export * from './offset-camera.js';
export * from './pass.js';
export * from './present-pass.js';
export * from './sample-patterns.js';
export * from './sub-frames.js';
