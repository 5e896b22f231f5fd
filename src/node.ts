/**
 * effectgraph for Node: everything of the main entry plus headless rendering on
 * headless-gl and scene files read with the image files they name.
 */
export * from './index.js';
export { createHeadlessDevice, type HeadlessDeviceOptions } from './gl/headless-context.js';
export { encodePng } from './png.js';
export { loadSceneFile } from './scene-file-node.js';
