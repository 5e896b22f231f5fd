/** effectgraph for Node: everything of the main entry plus headless rendering on headless-gl. */
export * from './index.js';
export { createHeadlessDevice, type HeadlessDeviceOptions } from './gl/headless-context.js';
export { encodePng } from './png.js';
