/**
 * effectgraph/browser: what a web page needs around the renderer — the canvas kept
 * sharp at its CSS size × devicePixelRatio (`autoResize`), a frame loop that sleeps
 * while the WebGL context is lost (`startRenderLoop`), and orbit controls for mouse
 * and touch (`OrbitControls`), and scene files fetched with the image files they name
 * (`loadSceneFromURL`). An entry of its own because these need the DOM or `fetch`,
 * which the main entry, shared with Node, does not assume.
 *
 * @example
 * ```ts
 * import { createBrowserDevice, PerspectiveCamera, Renderer } from 'effectgraph';
 * import { OrbitControls, startRenderLoop } from 'effectgraph/browser';
 *
 * const device = createBrowserDevice(canvas);
 * const renderer = new Renderer(device);
 * const camera = new PerspectiveCamera({ position: [0, 2, 5], target: [0, 0, 0] });
 * const controls = new OrbitControls(camera, canvas);
 * startRenderLoop(canvas, device, () => {
 *   controls.update();
 *   renderer.render(scene, camera);
 * });
 * ```
 *
 * @module
 */
export { type AutoResizeOptions, autoResize } from './browser/auto-resize.js';
export { OrbitControls, type OrbitControlsOptions } from './browser/orbit-controls.js';
export { type FrameInfo, type RenderLoopOptions, startRenderLoop } from './browser/render-loop.js';
export { loadSceneFromURL } from './browser/scene-file-url.js';
