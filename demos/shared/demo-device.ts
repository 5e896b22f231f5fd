/** What every demo page shares: creating its device, and the objects it exposes for tests. */
import {
  createBrowserDevice,
  type BrowserDeviceOptions,
  type PerspectiveCamera,
  type Renderer,
  type Scene,
} from '../../src/index.js';
import type { GLDevice } from '../../src/extend.js';
import type { OrbitControls } from '../../src/browser.js';

declare global {
  interface Window {
    /** A scene-graph demo's objects, for tests and for poking at in the console. */
    effectgraphDemo?: {
      device: GLDevice;
      renderer: Renderer;
      scene: Scene;
      camera: PerspectiveCamera;
      orbit: OrbitControls;
      readonly frames: number;
    };
  }
}

/**
 * Creates the device, with a multisampled canvas unless the page says otherwise: frames
 * that need no frame target draw straight into it, antialiased; the others are copied
 * into it single-sampled, as `explain()` says. Without WebGL2 says so on the page, not
 * only in the console.
 */
export function createDeviceOrExplain(canvas: HTMLCanvasElement, options: BrowserDeviceOptions = {}): GLDevice {
  try {
    return createBrowserDevice(canvas, { antialias: true, ...options });
  } catch (error) {
    const message = document.createElement('div');
    message.className = 'error';
    message.textContent = `This demo needs WebGL2: ${(error as Error).message}`;
    document.body.append(message);
    throw error;
  }
}
