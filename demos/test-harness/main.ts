/**
 * Browser side of test/browser.test.ts: renders scene files on one canvas with the
 * standard renderer and hands the pixels back to puppeteer. Pixels are RGBA8 in GL
 * order (rows bottom to top), exactly as `GLDevice.readPixels` returns them in Node,
 * so both backends' images compare without conversion.
 */
import {
  AmbientLight,
  createBrowserDevice,
  loadScene,
  Mesh,
  OrthographicCamera,
  Renderer,
  Scene,
  Shape,
  Texture,
} from '../../src/index.js';
import type { Camera } from '../../src/extend.js';
import { loadSceneFromURL } from '../../src/browser.js';
import { depthConventionNames, supportsDepthConvention } from '../../src/techniques/core/depth-convention.js';
import {
  zFightCamera,
  zFightFraction,
  zFightRatios,
  zFightScene,
  zFightSeparations,
} from '../../test/helpers/depth-precision.js';
import { installDeformationChecks } from './deformation.js';

/** One rendered image as it crosses the puppeteer boundary. */
export interface HarnessImage {
  /** Base64 of the RGBA8 bytes, rows bottom to top. */
  pixels: string;
  width: number;
  height: number;
}

/** What `contextLossRoundTrip` reports. */
export interface ContextLossReport {
  before: HarnessImage;
  after: HarnessImage;
  /** Live GPU objects after the first render, while lost, and after the render that followed the restore. */
  resourcesBefore: number;
  resourcesWhileLost: number;
  resourcesAfter: number;
  /** Whether `render` during the loss returned without throwing (it should draw nothing). */
  renderWhileLostIsQuiet: boolean;
  /** Device epoch before and after, to prove a restore actually happened. */
  epochBefore: number;
  epochAfter: number;
}

/** What `depthPrecisionTable` reports: the z-fighting measurement of test/extreme-cases.test.ts, in the browser. */
export interface DepthPrecisionReport {
  /** The convention the renderer chose here, and its `explain()` text. */
  chosen: string;
  explain: string;
  ratios: number[];
  /** Fraction of wrong-surface pixels per ratio, for each convention and separation. */
  rows: { convention: string; separation: number; fractions: number[]; covered: number[] }[];
}

/** What `srgbCanvasAgainstFrameTarget` reports: both images, `explain()` and draw calls. */
export interface SrgbCanvasReport {
  canvas: HarnessImage & { explain: string; drawCalls: number };
  frameTarget: HarnessImage & { explain: string; drawCalls: number };
}

declare global {
  interface Window {
    depthPrecisionTable(width: number, height: number): DepthPrecisionReport;
    /** Median ms per frame (render + 1-pixel read) of a scene file under each supported depth convention. */
    frameTimeByConvention(json: unknown, width: number, height: number, frames: number): Record<string, number>;
    renderSceneJSON(json: unknown, width: number, height: number): HarnessImage;
    /** A quad textured by an ImageBitmap (of a canvas holding an ImageData) and by that ImageData, both nearest-filtered. */
    bitmapAgainstImageData(width: number, height: number): Promise<{ bitmap: HarnessImage; imageData: HarnessImage }>;
    /** A scene file fetched with the images it names (`loadSceneFromURL`), from its own camera. */
    renderSceneURL(url: string, width: number, height: number): Promise<HarnessImage>;
    contextLossRoundTrip(json: unknown, width: number, height: number): Promise<ContextLossReport>;
    /** A scene file drawn into the sRGB-encoded canvas and, on a second canvas, through the frame target. */
    srgbCanvasAgainstFrameTarget(json: unknown, width: number, height: number): SrgbCanvasReport;
    /** Set once the functions above exist. */
    harnessReady: boolean;
  }
}

const canvas = document.getElementById('target') as HTMLCanvasElement;
// Preserved so a read after the frame was composited (or a screenshot) still sees it.
const device = createBrowserDevice(canvas, { preserveDrawingBuffer: true, antialias: false });
const renderer = new Renderer(device);

function toBase64(bytes: Uint8Array): string {
  let binary = '';
  // Chunks keep String.fromCharCode's argument list below engine limits.
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary);
}

function renderAndRead(scene: Scene, camera: Camera, width: number, height: number): HarnessImage {
  if (device.width !== width || device.height !== height) device.resize(width, height);
  renderer.render(scene, camera);
  return { pixels: toBase64(device.readPixels(0, 0, width, height)), width, height };
}

function waitFor(subscribe: (listener: () => void) => () => void, trigger: () => void, what: string): Promise<void> {
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      off();
      reject(new Error(`timed out after 5 s waiting for ${what}`));
    }, 5000);
    const off = subscribe(() => {
      clearTimeout(timer);
      off();
      resolve();
    });
    trigger();
  });
}

/** Loads a scene file that must bring its own camera (the harness has no other). */
function load(json: unknown): { scene: Scene; camera: Camera } {
  const { scene, camera } = loadScene(json);
  if (!camera) throw new Error('the scene file has no "camera"; the test harness renders from the file\'s camera');
  return { scene, camera };
}

window.renderSceneJSON = (json, width, height) => {
  const { scene, camera } = load(json);
  return renderAndRead(scene, camera, width, height);
};

window.renderSceneURL = async (url, width, height) => {
  const { scene, camera } = await loadSceneFromURL(url);
  if (!camera) throw new Error(`${url} has no "camera"; the test harness renders from the file's camera`);
  return renderAndRead(scene, camera, width, height);
};

window.bitmapAgainstImageData = async (width, height) => {
  // 4×4 texels, each its own colour, so any turn or flip of the rows shows.
  const pixels = new ImageData(4, 4);
  for (let i = 0; i < 16; i++) pixels.data.set([40 + 13 * i, 250 - 11 * i, (97 * i) % 256, 255], i * 4);
  const canvas2d = new OffscreenCanvas(4, 4);
  canvas2d.getContext('2d')!.putImageData(pixels, 0, 0);
  const bitmap = await createImageBitmap(canvas2d);
  const quad = (source: TexImageSource) =>
    new Scene([
      new AmbientLight({ intensity: 1 }),
      new Texture(source as ImageData, { filter: 'nearest' }),
      new Shape(
        new Mesh({
          positions: [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0],
          normals: [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1],
          uvs: [0, 0, 1, 0, 1, 1, 0, 1],
          indices: [0, 1, 2, 0, 2, 3],
        }),
      ),
    ]);
  const camera = new OrthographicCamera({
    left: -1,
    right: 1,
    bottom: -1,
    top: 1,
    position: [0, 0, 2],
    target: [0, 0, 0],
  });
  return {
    bitmap: renderAndRead(quad(bitmap), camera, width, height),
    imageData: renderAndRead(quad(pixels), camera, width, height),
  };
};

window.contextLossRoundTrip = async (json, width, height) => {
  const { scene, camera } = load(json);
  const before = renderAndRead(scene, camera, width, height);
  const resourcesBefore = device.resources.count();
  const epochBefore = device.epoch;
  // The browser reports the loss asynchronously; restoring before that event is an error.
  await waitFor(
    (l) => device.onLost(l),
    () => device.simulateContextLoss(),
    'webglcontextlost',
  );
  // Chromium allows restoreContext only once the lost event's dispatch has finished (and
  // seen preventDefault); called from a microtask inside the dispatch it is ignored.
  await new Promise((resolve) => setTimeout(resolve, 0));
  const resourcesWhileLost = device.resources.count();
  let renderWhileLostIsQuiet = true;
  try {
    renderer.render(scene, camera);
  } catch {
    renderWhileLostIsQuiet = false;
  }
  await waitFor(
    (l) => device.onRestored(l),
    () => device.simulateContextRestore(),
    'webglcontextrestored',
  );
  const after = renderAndRead(scene, camera, width, height);
  return {
    before,
    after,
    resourcesBefore,
    resourcesWhileLost,
    resourcesAfter: device.resources.count(),
    renderWhileLostIsQuiet,
    epochBefore,
    epochAfter: device.epoch,
  };
};

window.depthPrecisionTable = (width, height) => {
  if (device.width !== width || device.height !== height) device.resize(width, height);
  const rows: DepthPrecisionReport['rows'] = [];
  for (const separation of zFightSeparations) {
    for (const convention of depthConventionNames.filter((n) => supportsDepthConvention(n, device.capabilities))) {
      const r = new Renderer(device, { depthConvention: convention });
      try {
        const figures = zFightRatios.map((ratio) => {
          r.render(zFightScene(separation), zFightCamera(ratio));
          return zFightFraction(device.readPixels(0, 0, width, height));
        });
        rows.push({
          convention,
          separation,
          fractions: figures.map((f) => f.fraction),
          covered: figures.map((f) => f.covered),
        });
      } finally {
        r.dispose();
      }
    }
  }
  return { chosen: renderer.depthConvention.name, explain: renderer.explain(), ratios: [...zFightRatios], rows };
};

window.frameTimeByConvention = (json, width, height, frames) => {
  const { scene, camera } = load(json);
  if (device.width !== width || device.height !== height) device.resize(width, height);
  const result: Record<string, number> = {};
  for (const convention of depthConventionNames.filter((n) => supportsDepthConvention(n, device.capabilities))) {
    const r = new Renderer(device, { depthConvention: convention });
    try {
      const times: number[] = [];
      for (let i = 0; i <= frames; i++) {
        const started = performance.now();
        r.render(scene, camera);
        // gl.finish() does not block in Chrome; a 1-pixel read does.
        device.readPixels(0, 0, 1, 1);
        if (i > 0) times.push(performance.now() - started);
      }
      times.sort((a, b) => a - b);
      result[convention] = times[Math.floor(times.length / 2)]!;
    } finally {
      r.dispose();
    }
  }
  return result;
};

installDeformationChecks(device);

window.srgbCanvasAgainstFrameTarget = (json, width, height) => {
  const { scene, camera } = load(json);
  const canvasImage = renderAndRead(scene, camera, width, height);
  const canvasReport = { explain: renderer.explain(), drawCalls: renderer.stats.drawCalls };
  const second = document.createElement('canvas');
  second.width = width;
  second.height = height;
  const other = createBrowserDevice(second, { preserveDrawingBuffer: true, antialias: false });
  // The route of a browser without drawingBufferStorage: the sRGB frame target and its copy.
  Object.defineProperty(other, 'canvasCanStoreSrgb', { value: false });
  const otherRenderer = new Renderer(other);
  try {
    otherRenderer.render(scene, camera);
    return {
      canvas: { ...canvasImage, ...canvasReport },
      frameTarget: {
        pixels: toBase64(other.readPixels(0, 0, width, height)),
        width,
        height,
        explain: otherRenderer.explain(),
        drawCalls: otherRenderer.stats.drawCalls,
      },
    };
  } finally {
    otherRenderer.dispose();
    other.dispose();
  }
};

window.harnessReady = true;
