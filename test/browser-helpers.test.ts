/**
 * effectgraph/browser in Chromium: `autoResize` keeps the drawing buffer at the CSS box
 * × devicePixelRatio through resizes, `startRenderLoop` also through ratio changes, draws every
 * animation frame, draws at once after a resize, sleeps while the context is lost and
 * stops on `stop()` or a throwing frame, and `OrbitControls` turns real mouse, wheel
 * and touch input into the camera poses worked out by hand. The page imports the built
 * package as an application would, bundled by esbuild.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { mkdirSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import * as esbuild from 'esbuild';
import type { Page } from 'puppeteer-core';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/static-server.mjs';
import { outputDir } from './helpers/image-compare.js';

declare global {
  interface Window {
    effectgraph: typeof import('../src/index.js');
    effectgraphBrowser: typeof import('../src/browser.js');
    helpersReady?: boolean;
  }
}

const root = join(import.meta.dirname, '..');
const site = join(outputDir, 'browser-helpers');
let server: { url: string; close(): Promise<void> };
let chromium: RunningChromium;

before(async () => {
  rmSync(site, { recursive: true, force: true });
  mkdirSync(join(site, 'node_modules'), { recursive: true });
  // Installed as a dependency would be: esbuild resolves 'effectgraph' through package.json exports.
  symlinkSync(root, join(site, 'node_modules', 'effectgraph'), 'dir');
  writeFileSync(
    join(site, 'page.js'),
    `import * as effectgraph from 'effectgraph';
import * as effectgraphBrowser from 'effectgraph/browser';
window.effectgraph = effectgraph;
window.effectgraphBrowser = effectgraphBrowser;
window.helpersReady = true;
`,
  );
  writeFileSync(
    join(site, 'index.html'),
    `<!doctype html><meta charset="utf-8"><style>body { margin: 0 } canvas { display: block; width: 300px; height: 150px }</style>
<canvas id="view"></canvas><script type="module" src="bundle.js"></script>`,
  );
  await esbuild.build({
    entryPoints: [join(site, 'page.js')],
    outfile: join(site, 'bundle.js'),
    absWorkingDir: site,
    bundle: true,
    format: 'esm',
    platform: 'browser',
    logLevel: 'silent',
  });
  server = await startServer({ port: 0, root: site });
  chromium = await launchChromium();
});

after(async () => {
  await chromium?.close();
  await server?.close();
});

/** Opens the helper page at a device pixel ratio, collecting page errors. */
async function open(deviceScaleFactor: number): Promise<{ page: Page; errors: string[] }> {
  const page = await chromium.browser.newPage();
  await page.setViewport({ width: 800, height: 600, deviceScaleFactor });
  // tsx compiles this file with esbuild's keepNames: functions handed to page.evaluate
  // call its __name helper, which the page does not have.
  await page.evaluateOnNewDocument('globalThis.__name = (target) => target;');
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push((error as Error).message ?? String(error)));
  await page.goto(server.url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.helpersReady === true, { timeout: patient(30_000) });
  return { page, errors };
}

/** Resolves after `n` animation frames in the page: observers and the loop have run by then. */
function frames(page: Page, n: number): Promise<void> {
  return page.evaluate(
    (count) =>
      new Promise<void>((resolve) => {
        let left = count;
        const step = () => (--left <= 0 ? resolve() : requestAnimationFrame(step));
        requestAnimationFrame(step);
      }),
    n,
  );
}

describe('autoResize', () => {
  test('the drawing buffer follows the CSS box × devicePixelRatio, before the first frame and through resizes', async () => {
    const { page, errors } = await open(2);
    const first = await page.evaluate(() => {
      const canvas = document.getElementById('view') as HTMLCanvasElement;
      const device = window.effectgraph.createBrowserDevice(canvas);
      const sizes: string[] = [];
      const stop = window.effectgraphBrowser.autoResize(canvas, device, {
        onResize: (w, h) => sizes.push(`${w}x${h}`),
      });
      Object.assign(window, { device, sizes, stop });
      return { canvas: [canvas.width, canvas.height], device: [device.width, device.height], sizes: [...sizes] };
    });
    console.log(`300x150 CSS at DPR 2: canvas ${first.canvas.join('x')}, device ${first.device.join('x')}`);
    assert.deepEqual(first.canvas, [600, 300], 'sized before the first frame, not left at 300x150');
    assert.deepEqual(first.device, [600, 300]);
    assert.deepEqual(first.sizes, ['600x300']);

    await page.evaluate(() => {
      (document.getElementById('view') as HTMLCanvasElement).style.cssText = 'width: 333px; height: 177px';
    });
    await page.waitForFunction(() => (document.getElementById('view') as HTMLCanvasElement).width === 666, {
      timeout: patient(10_000),
    });
    assert.deepEqual(
      await page.evaluate(() => {
        const c = document.getElementById('view') as HTMLCanvasElement;
        return [c.width, c.height];
      }),
      [666, 354],
    );

    // After stop() the canvas keeps its size.
    const stopped = await page.evaluate(() => {
      (window as unknown as { stop: () => void }).stop();
      (document.getElementById('view') as HTMLCanvasElement).style.cssText = 'width: 100px; height: 100px';
      return (document.getElementById('view') as HTMLCanvasElement).width;
    });
    await frames(page, 3);
    assert.equal(await page.evaluate(() => (document.getElementById('view') as HTMLCanvasElement).width), stopped);
    assert.deepEqual(errors, []);
    await page.close();
  });

  test('pixelRatio caps the density: 1 gives the CSS size on a DPR 2 screen', async () => {
    const { page, errors } = await open(2);
    const size = await page.evaluate(() => {
      const canvas = document.getElementById('view') as HTMLCanvasElement;
      const device = window.effectgraph.createBrowserDevice(canvas);
      window.effectgraphBrowser.autoResize(canvas, device, { pixelRatio: () => Math.min(devicePixelRatio, 1) });
      return [canvas.width, canvas.height];
    });
    await frames(page, 2);
    assert.deepEqual(size, [300, 150]);
    assert.deepEqual(
      await page.evaluate(() => {
        const c = document.getElementById('view') as HTMLCanvasElement;
        return [c.width, c.height];
      }),
      [300, 150],
      'the observer keeps the capped size',
    );
    assert.deepEqual(errors, []);
    await page.close();
  });
});

describe('startRenderLoop', () => {
  test('draws every frame, draws at once after a resize, sleeps while the context is lost, stops on stop()', async () => {
    const { page, errors } = await open(2);
    await page.evaluate(() => {
      const { createBrowserDevice, Renderer, Scene, PerspectiveCamera } = window.effectgraph;
      const canvas = document.getElementById('view') as HTMLCanvasElement;
      const device = createBrowserDevice(canvas);
      const renderer = new Renderer(device);
      const scene = new Scene([], { background: [0.2, 0.3, 0.4, 1] });
      const camera = new PerspectiveCamera({ position: [0, 0, 5], target: [0, 0, 0] });
      const log: string[] = [];
      const state = { frames: 0, deltas: [] as number[], lostFrames: 0 };
      const stop = window.effectgraphBrowser.startRenderLoop(
        canvas,
        device,
        ({ delta, frame }) => {
          if (device.lost) state.lostFrames++;
          state.frames = frame + 1;
          state.deltas.push(delta);
          log.push(`frame ${device.width}x${device.height}`);
          renderer.render(scene, camera);
        },
        { onResize: (w, h) => log.push(`resize ${w}x${h}`) },
      );
      Object.assign(window, { loop: { device, log, state, stop } });
    });
    type Loop = {
      device: import('../src/extend.js').GLDevice;
      log: string[];
      state: { frames: number; deltas: number[]; lostFrames: number };
      stop: () => void;
    };
    const loop = () => (window as unknown as { loop: Loop }).loop;
    await page.waitForFunction(`(${loop})().state.frames >= 3`, { timeout: patient(20_000) });
    const start = await page.evaluate(`(${loop})().log.slice(0, 2)`);
    assert.deepEqual(start, ['resize 600x300', 'frame 600x300']);

    // A resize draws in the same frame, so the cleared canvas is never composited.
    await page.evaluate(() => {
      (document.getElementById('view') as HTMLCanvasElement).style.cssText = 'width: 200px; height: 120px';
    });
    await page.waitForFunction(`(${loop})().log.includes('resize 400x240')`, { timeout: patient(10_000) });
    const log = (await page.evaluate(`(${loop})().log`)) as string[];
    assert.equal(log[log.indexOf('resize 400x240') + 1], 'frame 400x240', 'a frame follows the resize at once');

    // Lost: no frame until the restore; then the loop resumes with delta 0.
    await page.evaluate(
      `new Promise((resolve) => { const d = (${loop})().device; const off = d.onLost(() => { off(); resolve(); }); d.simulateContextLoss(); })`,
    );
    const whileLost = (await page.evaluate(`(${loop})().state.frames`)) as number;
    await frames(page, 4);
    assert.equal(await page.evaluate(`(${loop})().state.frames`), whileLost, 'no frame while the context is lost');
    await page.evaluate(
      `new Promise((resolve) => { const d = (${loop})().device; const off = d.onRestored(() => { off(); resolve(); }); d.simulateContextRestore(); })`,
    );
    await page.waitForFunction(
      (n: number) => (window as unknown as { loop: Loop }).loop.state.frames >= n + 2,
      { timeout: patient(20_000) },
      whileLost,
    );
    const state = (await page.evaluate(`(${loop})().state`)) as Loop['state'];
    assert.equal(state.deltas[whileLost], 0, 'the first frame after the restore has delta 0');
    assert.equal(state.lostFrames, 0);
    console.log(`render loop: ${state.frames} frames, resumed after the restore at frame ${whileLost}`);

    await page.evaluate(`(${loop})().stop()`);
    const stoppedAt = (await page.evaluate(`(${loop})().state.frames`)) as number;
    await frames(page, 4);
    assert.equal(await page.evaluate(`(${loop})().state.frames`), stoppedAt, 'no frame after stop()');
    assert.deepEqual(errors, []);
    await page.close();
  });

  test('a pixel-ratio change without a CSS change resizes by the next frame', async () => {
    // Chromium's DPR emulation fires neither the resolution media query nor the observer;
    // the loop's per-frame check is what catches it (browser zoom fires both as well).
    const { page, errors } = await open(2);
    await page.evaluate(() => {
      const canvas = document.getElementById('view') as HTMLCanvasElement;
      canvas.style.cssText = 'width: 333px; height: 177px';
      const device = window.effectgraph.createBrowserDevice(canvas);
      window.effectgraphBrowser.startRenderLoop(canvas, device, () => {});
    });
    await page.waitForFunction(() => (document.getElementById('view') as HTMLCanvasElement).width === 666, {
      timeout: patient(10_000),
    });
    // A ratio change without a CSS change (as browser zoom or another screen makes).
    await page.setViewport({ width: 800, height: 600, deviceScaleFactor: 1.5 });
    await page.waitForFunction(() => (document.getElementById('view') as HTMLCanvasElement).width < 600, {
      timeout: patient(10_000),
    });
    const after = await page.evaluate(() => {
      const c = document.getElementById('view') as HTMLCanvasElement;
      const rect = c.getBoundingClientRect();
      return { size: [c.width, c.height], want: [rect.width * devicePixelRatio, rect.height * devicePixelRatio] };
    });
    const error = Math.max(Math.abs(after.size[0]! - after.want[0]!), Math.abs(after.size[1]! - after.want[1]!));
    console.log(
      `333x177 CSS at DPR 1.5: canvas ${after.size.join('x')}, CSS × DPR ${after.want.join('x')}, error ${error} px`,
    );
    assert.ok(error <= 1, 'within the one device pixel the browser snaps to');

    assert.deepEqual(errors, []);
    await page.close();
  });

  test('a throwing frame stops the loop with one error; with onError the loop goes on', async () => {
    const { page, errors } = await open(1);
    await page.evaluate(() => {
      const canvas = document.getElementById('view') as HTMLCanvasElement;
      const device = window.effectgraph.createBrowserDevice(canvas);
      const counts = { throwing: 0, handled: 0, reported: 0 };
      window.effectgraphBrowser.startRenderLoop(canvas, device, () => {
        counts.throwing++;
        throw new Error('broken frame');
      });
      window.effectgraphBrowser.startRenderLoop(
        canvas,
        device,
        () => {
          counts.handled++;
          throw new Error('handled frame');
        },
        { resize: false, onError: () => counts.reported++ },
      );
      Object.assign(window, { counts });
    });
    const counts = () => (window as unknown as { counts: Record<string, number> }).counts;
    await page.waitForFunction(`(${counts})().reported >= 5`, { timeout: patient(20_000) });
    const figures = (await page.evaluate(`(${counts})()`)) as Record<string, number>;
    console.log(
      `throwing loop: ${figures.throwing} frame(s), ${errors.length} page error(s); with onError: ${figures.reported} reported`,
    );
    assert.equal(figures.throwing, 1);
    assert.deepEqual(errors, ['broken frame']);
    assert.equal(figures.reported, figures.handled);
    await page.close();
  });
});

describe('OrbitControls', () => {
  /** Sets up a camera and controls on the page; returns nothing, the page keeps them. */
  async function setUp(page: Page, options: Record<string, unknown>, orthographic = false): Promise<void> {
    await page.evaluate(
      (opts, ortho) => {
        const { PerspectiveCamera, OrthographicCamera } = window.effectgraph;
        const canvas = document.getElementById('view') as HTMLCanvasElement;
        canvas.style.cssText = 'width: 400px; height: 300px';
        const pose = {
          position: [0, 0, 10] as [number, number, number],
          target: [0, 0, 0] as [number, number, number],
        };
        const camera = ortho
          ? new OrthographicCamera({ ...pose, left: -2, right: 2, bottom: -1.5, top: 1.5 })
          : new PerspectiveCamera({ ...pose, fovY: Math.PI / 3 });
        const controls = new window.effectgraphBrowser.OrbitControls(camera, canvas, opts);
        Object.assign(window, { camera, controls });
      },
      options,
      orthographic,
    );
  }
  type Pose = {
    position: number[];
    target: number[];
    distance: number;
    azimuth: number;
    elevation: number;
    volume: number[];
  };
  const pose = (): Pose => {
    const w = window as unknown as {
      camera: { position: number[]; target: number[]; left?: number; top?: number };
      controls: { distance: number; azimuth: number; elevation: number };
    };
    return {
      position: [...w.camera.position],
      target: [...w.camera.target],
      distance: w.controls.distance,
      azimuth: w.controls.azimuth,
      elevation: w.controls.elevation,
      volume: [w.camera.left ?? 0, w.camera.top ?? 0],
    };
  };
  const readPose = async (page: Page) => (await page.evaluate(`(${pose})()`)) as Pose;
  function close(name: string, got: readonly number[], want: readonly number[], tolerance: number): void {
    const error = Math.max(...got.map((g, i) => Math.abs(g - want[i]!)));
    console.log(
      `${name}: got [${got.map((g) => g.toFixed(6))}], want [${want.map((g) => g.toFixed(6))}], error ${error.toExponential(2)}`,
    );
    assert.ok(error <= tolerance, `${name}: error ${error} exceeds ${tolerance}`);
  }

  test('a left drag orbits by 2π × drag / height; the wheel zooms by e^(Δ/1000); a right drag pans with the pointer', async () => {
    const { page, errors } = await open(1);
    await setUp(page, { enableDamping: false });
    // Canvas at (0, 0), 400×300 CSS pixels: a drag of 60 px right and 30 px down.
    await page.mouse.move(200, 150);
    await page.mouse.down();
    await page.mouse.move(260, 180, { steps: 6 });
    await page.mouse.up();
    let p = await readPose(page);
    const azimuth = (-2 * Math.PI * 60) / 300;
    const elevation = (2 * Math.PI * 30) / 300;
    close('orbit angles', [p.azimuth, p.elevation], [azimuth, elevation], 1e-9);
    const ce = Math.cos(elevation);
    close(
      'orbit position',
      p.position,
      [10 * ce * Math.sin(azimuth), 10 * Math.sin(elevation), 10 * ce * Math.cos(azimuth)],
      1e-6,
    );
    close('orbit target', p.target, [0, 0, 0], 0);

    await page.mouse.wheel({ deltaY: 100 });
    await page.waitForFunction(`(${pose})().distance !== 10`, { timeout: patient(5_000) });
    p = await readPose(page);
    close('wheel zoom', [p.distance], [10 * Math.exp(0.1)], 1e-9);

    // Reset to look along −Z, then pan 40 px left with the right button: the target
    // moves right by 40 px worth of the plane through it.
    await page.evaluate(() => {
      const c = (window as unknown as { controls: { azimuth: number; elevation: number; distance: number } }).controls;
      c.azimuth = 0;
      c.elevation = 0;
      c.distance = 10;
    });
    await page.mouse.move(200, 150);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(160, 150, { steps: 4 });
    await page.mouse.up({ button: 'right' });
    p = await readPose(page);
    const perPixel = (2 * 10 * Math.tan(Math.PI / 6)) / 300;
    close('pan target', p.target, [40 * perPixel, 0, 0], 1e-9);
    close('pan position', p.position, [40 * perPixel, 0, 10], 1e-9);
    assert.deepEqual(errors, []);
    await page.close();
  });

  test('with damping the camera glides to the same pose as without', async () => {
    const { page, errors } = await open(1);
    await setUp(page, { enableDamping: true, dampingFactor: 0.2 });
    await page.mouse.move(200, 150);
    await page.mouse.down();
    await page.mouse.move(245, 150, { steps: 3 });
    await page.mouse.up();
    const before = await readPose(page);
    assert.equal(before.azimuth, 0, 'nothing moves before update()');
    const steps = await page.evaluate(
      () =>
        new Promise<number>((resolve) => {
          const controls = (window as unknown as { controls: { update(): boolean } }).controls;
          let steps = 0;
          const step = () => {
            steps++;
            if (controls.update()) requestAnimationFrame(step);
            else resolve(steps);
          };
          requestAnimationFrame(step);
        }),
    );
    const p = await readPose(page);
    console.log(`damped orbit: at rest after ${steps} updates`);
    assert.ok(steps > 3, 'the motion is spread over several frames');
    close('damped orbit comes to rest at', [p.azimuth, p.elevation], [(-2 * Math.PI * 45) / 300, 0], 1e-6);
    assert.deepEqual(errors, []);
    await page.close();
  });

  test('touch: one finger orbits, two fingers pinch to zoom and drag to pan', async () => {
    const { page, errors } = await open(1);
    await setUp(page, { enableDamping: false });
    const cdp = await page.createCDPSession();
    const touch = (type: 'touchStart' | 'touchMove' | 'touchEnd', points: Array<[number, number]>) =>
      cdp.send('Input.dispatchTouchEvent', {
        type,
        touchPoints: points.map(([x, y], id) => ({ x, y, id })),
      });
    // One finger, 30 px right.
    await touch('touchStart', [[200, 150]]);
    for (let x = 205; x <= 230; x += 5) await touch('touchMove', [[x, 150]]);
    await touch('touchEnd', []);
    let p = await readPose(page);
    close('one-finger orbit', [p.azimuth], [(-2 * Math.PI * 30) / 300], 1e-9);

    // Two fingers spreading from 100 px to 200 px apart about a fixed midpoint: half the distance.
    await page.evaluate(() => {
      const c = (window as unknown as { controls: { azimuth: number } }).controls;
      c.azimuth = 0;
    });
    await touch('touchStart', [
      [150, 150],
      [250, 150],
    ]);
    for (let s = 10; s <= 50; s += 10)
      await touch('touchMove', [
        [150 - s, 150],
        [250 + s, 150],
      ]);
    await touch('touchEnd', []);
    p = await readPose(page);
    close('pinch zoom', [p.distance], [5], 1e-6);
    close('pinch keeps the target', p.target, [0, 0, 0], 1e-9);

    // Two fingers moving 30 px up together: the target moves down by 30 px of the plane.
    await touch('touchStart', [
      [150, 150],
      [250, 150],
    ]);
    for (let s = 10; s <= 30; s += 10)
      await touch('touchMove', [
        [150, 150 - s],
        [250, 150 - s],
      ]);
    await touch('touchEnd', []);
    p = await readPose(page);
    const perPixel = (2 * 5 * Math.tan(Math.PI / 6)) / 300;
    close('two-finger pan', p.target, [0, -30 * perPixel, 0], 1e-6);
    assert.deepEqual(errors, []);
    await page.close();
  });

  test('an orthographic camera zooms by scaling its volume', async () => {
    const { page, errors } = await open(1);
    await setUp(page, { enableDamping: false }, true);
    await page.mouse.move(200, 150);
    await page.mouse.wheel({ deltaY: -200 });
    await page.waitForFunction(`(${pose})().volume[1] !== 1.5`, { timeout: patient(5_000) });
    const p = await readPose(page);
    close('orthographic zoom (left, top)', p.volume, [-2 * Math.exp(-0.2), 1.5 * Math.exp(-0.2)], 1e-9);
    close('the camera stays put', p.position, [0, 0, 10], 1e-9);
    assert.deepEqual(errors, []);
    await page.close();
  });
});

describe('createBrowserDevice', () => {
  test('a canvas without alpha shows a stencil mirror as one with alpha does (its reflection cannot be copied from such a canvas)', async () => {
    const { page, errors } = await open(1);
    const frames = await page.evaluate(() => {
      const eg = window.effectgraph;
      return [true, false].map((alpha) => {
        const canvas = document.createElement('canvas');
        canvas.width = 96;
        canvas.height = 96;
        document.body.append(canvas);
        const device = eg.createBrowserDevice(canvas, { alpha, antialias: false });
        const mirror = new eg.PlanarMirror({ brightness: 0.9, technique: 'stencil' });
        const scene = new eg.Scene(
          [
            new eg.AmbientLight({ intensity: 0.2 }),
            new eg.DirectionalLight({ direction: [-0.5, -1, -1] }),
            new eg.Mirrored({ mirror }),
            new eg.Group([
              eg.Transform.translate(0.4, 0, 0.5),
              new eg.Shape(eg.sphere({ radius: 0.4 }), { material: { diffuse: [0.9, 0.3, 0.1] } }),
            ]),
            new eg.Group([eg.Transform.translate(0, 0, -1), mirror, new eg.Shape(eg.plane({ width: 4, height: 4 }))]),
          ],
          { background: [0.3, 0.3, 0.35, 1] },
        );
        const camera = new eg.PerspectiveCamera({
          fovY: 0.9,
          near: 0.1,
          far: 20,
          position: [-1.2, 0.3, 3],
          target: [0, 0, 0],
        });
        const renderer = new eg.Renderer(device);
        renderer.render(scene, camera);
        const pixels = Array.from(device.readPixels());
        const frame =
          renderer
            .explain()
            .split('\n')
            .find((line) => line.includes('frame:')) ?? '';
        const glError = device.gl.getError();
        renderer.dispose();
        return { pixels, frame, glError };
      });
    });
    const [withAlpha, withoutAlpha] = frames as [
      { pixels: number[]; frame: string; glError: number },
      { pixels: number[]; frame: string; glError: number },
    ];
    console.log(`alpha: ${withAlpha.frame.trim()}\nno alpha: ${withoutAlpha.frame.trim()}`);
    let worst = 0;
    let off = 0;
    for (let i = 0; i < withAlpha.pixels.length; i += 4)
      for (let c = 0; c < 3; c++) {
        const d = Math.abs(withAlpha.pixels[i + c]! - withoutAlpha.pixels[i + c]!);
        worst = Math.max(worst, d);
        if (d > 2) off++;
      }
    console.log(`canvas without alpha against with alpha: worst ${worst}/255, ${off} channel values over 2/255`);
    assert.equal(withoutAlpha.glError, 0, 'no GL error on the canvas without alpha');
    assert.match(withAlpha.frame, /draws into the canvas directly/);
    assert.match(withoutAlpha.frame, /a canvas without alpha does not allow/);
    assert.ok(worst <= 2, `the canvas without alpha shows the same image (worst ${worst}/255)`);
    assert.deepEqual(errors, []);
    await page.close();
  });
});
