/**
 * The library in a real browser (Chromium, WebGL2 on SwiftShader, via puppeteer):
 * the demos render a lit scene, the shadows page darkens the floor where a caster hides
 * the sun, the mirrors page shows a piece where its reflection must be and not without
 * its Mirrored, the browser and headless-gl agree on the same scene file, and a lost
 * context comes back with the same image. Needs an X display for the headless-gl half: run
 * under xvfb-run (scripts/run-tests.mjs does).
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { mat4, vec4 } from 'gl-matrix';
import { PNG } from 'pngjs';
import type { Page } from 'puppeteer-core';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { decodePngImage } from '../src/png-decode.js';
import { bottomRowFirst } from '../src/scene/gltf-images.js';
import { decodeRadianceHDR } from '../src/scene/radiance-hdr.js';
import { type JsonObject, loadScene } from '../src/scene/scene-file.js';
import { Renderer } from '../src/renderer.js';
import { useGallerySession } from './helpers/gallery-session.js';
import { compareImages, flipRows, outputDir, writePng, type Image } from './helpers/image-compare.js';

// A scene file exercising every light type, smooth and faceted shapes, specular
// highlights, a texture, a transparent shape, a silhouette and a filter, so that
// differences between the two GL stacks show up.
const crossBackendScene = {
  background: [0.1, 0.1, 0.14, 1],
  camera: { type: 'perspective', fovY: 0.8, near: 0.1, far: 50, position: [3.2, 3, 5.5], target: [0, 0.4, 0] },
  children: [
    { type: 'ambient-light', color: [0.6, 0.65, 0.8], intensity: 0.1 },
    { type: 'directional-light', color: [1, 0.95, 0.85], intensity: 0.8, direction: [-0.3, -1, -0.6] },
    { type: 'point-light', color: [0.3, 0.55, 1], intensity: 8, position: [-2, 1.8, 1.5] },
    {
      type: 'spot-light',
      color: [1, 0.5, 0.2],
      intensity: 30,
      position: [2.5, 4, 1],
      direction: [-0.5, -1, -0.2],
      angle: 0.55,
      penumbra: 0.3,
    },
    {
      type: 'group',
      children: [
        { type: 'transform', rotate: { angle: -Math.PI / 2, axis: [1, 0, 0] } },
        {
          type: 'shape',
          geometry: { type: 'plane', width: 8, height: 8 },
          material: { diffuse: [0.7, 0.7, 0.68], specular: [0.1, 0.1, 0.1] },
        },
      ],
    },
    {
      type: 'group',
      children: [
        { type: 'transform', translate: [-1.3, 0.5, 0] },
        { type: 'shape', geometry: { type: 'box', size: 1 }, material: { diffuse: [0.85, 0.2, 0.18] } },
      ],
    },
    {
      type: 'group',
      children: [
        { type: 'transform', translate: [0.3, 0.6, 0.9] },
        {
          type: 'shape',
          geometry: { type: 'sphere', radius: 0.6, widthSegments: 48, heightSegments: 24 },
          material: { diffuse: [0.9, 0.9, 0.9], specular: [0.6, 0.6, 0.6], shininess: 80 },
        },
      ],
    },
    {
      type: 'group',
      children: [
        { type: 'transform', translate: [1.2, 0.7, -0.9] },
        {
          type: 'shape',
          geometry: { type: 'torus', radius: 0.5, tube: 0.2 },
          material: { diffuse: [0.95, 0.75, 0.15], specular: [0.5, 0.45, 0.3], shininess: 48 },
        },
      ],
    },
    {
      type: 'group',
      children: [
        {
          type: 'texture',
          width: 2,
          height: 2,
          data: [230, 40, 40, 255, 40, 200, 60, 255, 40, 60, 220, 255, 240, 240, 240, 255],
          filter: 'nearest',
          mipmaps: false,
        },
        { type: 'transform', translate: [-0.2, 0.35, -1.6] },
        { type: 'shape', geometry: { type: 'box', size: 0.7 }, material: { diffuse: [1, 1, 1] } },
      ],
    },
    {
      type: 'group',
      children: [
        { type: 'silhouette', color: [1, 0.55, 0], width: 2 },
        { type: 'transform', translate: [1.6, 0.35, 1.2] },
        {
          type: 'shape',
          geometry: { type: 'sphere', radius: 0.35 },
          material: { diffuse: [0.3, 0.5, 0.9], alpha: 0.5 },
        },
      ],
    },
  ],
};

/** Everything a page reported that would mean it is broken. */
interface PageProblems {
  readonly list: string[];
}

const session = useGallerySession();

/** Opens `path` on the test server, recording page errors, console errors and failed requests. */
async function open(
  path: string,
  viewport = { width: 800, height: 600 },
): Promise<{ page: Page; problems: PageProblems }> {
  const page = await session.chromium.browser.newPage();
  await page.setViewport(viewport);
  const problems: PageProblems = { list: [] };
  page.on('pageerror', (error) => problems.list.push(`page error: ${(error as Error).message ?? String(error)}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.list.push(`console error: ${message.text()}`);
  });
  page.on('requestfailed', (request) =>
    problems.list.push(`request failed: ${request.url()} (${request.failure()?.errorText})`),
  );
  page.on('response', (response) => {
    if (response.status() >= 400) problems.list.push(`HTTP ${response.status()}: ${response.url()}`);
  });
  const response = await page.goto(new URL(path, session.server.url).href, { waitUntil: 'load' });
  assert.equal(response?.status(), 200, `GET ${path}`);
  return { page, problems };
}

function assertNoProblems(problems: PageProblems): void {
  assert.deepEqual(problems.list, [], `the page reported problems:\n  ${problems.list.join('\n  ')}`);
}

/** Waits until the demo has drawn `count` more frames. */
async function waitForFrames(page: Page, count: number): Promise<void> {
  await page.waitForFunction('window.effectgraphDemo !== undefined', { timeout: patient(30_000) });
  const start = await page.evaluate(() => window.effectgraphDemo!.frames);
  await page.waitForFunction(
    (n: number) => window.effectgraphDemo!.frames >= n,
    { timeout: patient(20_000) },
    start + count,
  );
}

/** Screenshot of the canvas as composited by the browser (top row first, like a PNG). */
async function canvasScreenshot(page: Page): Promise<PNG> {
  const canvas = await page.$('canvas');
  assert.ok(canvas, 'the page has a canvas');
  const bytes = await canvas.screenshot({ type: 'png' });
  return PNG.sync.read(Buffer.from(bytes));
}

/** What an image of a lit scene should show: how much is not background, and how many hues. */
interface SceneFigures {
  /** Fraction of pixels that differ from the background colour by more than 6/255 in some channel. */
  coverage: number;
  /** Hue sectors (of 12) that hold at least 0.3 % of the pixels as saturated, lit colour. */
  hues: number;
  /** Luminance spread (90th − 10th percentile) of the non-background pixels, 0..255: shading, not flat fill. */
  shadingSpread: number;
}

function sceneFigures(data: Uint8Array | Uint8ClampedArray, background: readonly number[]): SceneFigures {
  const pixels = data.length / 4;
  const bg = background.slice(0, 3).map((c) => Math.round(c * 255));
  const hueCounts = new Array<number>(12).fill(0);
  const luminances: number[] = [];
  for (let i = 0; i < data.length; i += 4) {
    const r = data[i]!,
      g = data[i + 1]!,
      b = data[i + 2]!;
    if (Math.abs(r - bg[0]!) <= 6 && Math.abs(g - bg[1]!) <= 6 && Math.abs(b - bg[2]!) <= 6) continue;
    luminances.push(0.2126 * r + 0.7152 * g + 0.0722 * b);
    const max = Math.max(r, g, b),
      min = Math.min(r, g, b);
    // Saturated and not too dark: a lit, coloured surface rather than grey floor or shadow.
    if (max < 40 || (max - min) / max < 0.3) continue;
    const d = max - min;
    const hue = max === r ? ((g - b) / d + 6) % 6 : max === g ? (b - r) / d + 2 : (r - g) / d + 4;
    hueCounts[Math.floor(hue * 2) % 12]!++;
  }
  luminances.sort((a, b) => a - b);
  const at = (q: number) => luminances[Math.floor(q * (luminances.length - 1))] ?? 0;
  return {
    coverage: luminances.length / pixels,
    hues: hueCounts.filter((n) => n >= pixels * 0.003).length,
    shadingSpread: at(0.9) - at(0.1),
  };
}

function decode(image: { pixels: string; width: number; height: number }): Image {
  return { width: image.width, height: image.height, data: new Uint8Array(Buffer.from(image.pixels, 'base64')) };
}

describe('demos in Chromium', () => {
  test('the gallery lists the basic demo and links to it', { timeout: patient(30_000) }, async () => {
    const { page, problems } = await open('/');
    const links = await page.$$eval('ul.demos a', (as) =>
      as.map((a) => ({
        href: a.getAttribute('href'),
        title: a.querySelector('h2')?.textContent,
        text: a.querySelector('p')?.textContent,
      })),
    );
    console.log(`gallery: ${links.map((l) => `${l.title} (${l.href})`).join(', ')}`);
    assert.ok(
      links.some((l) => l.href === 'basic/' && l.title && l.text),
      'the gallery links to basic/ with a title and a description',
    );
    await Promise.all([page.waitForNavigation({ waitUntil: 'load' }), page.click('a[href="basic/"]')]);
    assert.equal(new URL(page.url()).pathname, '/basic/');
    await waitForFrames(page, 3);
    assertNoProblems(problems);
    await page.close();
  });

  test('the basic demo renders a lit scene continuously at the canvas size × devicePixelRatio', {
    timeout: patient(60_000),
  }, async () => {
    const { page, problems } = await open('/basic/', { width: 800, height: 600 });
    await waitForFrames(page, 5);
    const state = await page.evaluate(() => {
      const demo = window.effectgraphDemo!;
      const canvas = document.querySelector('canvas')!;
      return {
        buffer: [canvas.width, canvas.height],
        css: [canvas.clientWidth, canvas.clientHeight],
        dpr: devicePixelRatio,
        background: [...demo.scene.background],
        info: document.getElementById('info')!.textContent,
      };
    });
    assert.deepEqual(
      state.buffer,
      state.css.map((c) => Math.round(c * state.dpr)),
      'drawing buffer = CSS size × devicePixelRatio',
    );
    const started = Date.now();
    await waitForFrames(page, 10);
    const fps = await page.evaluate(() => document.getElementById('info')!.textContent);
    console.log(`basic demo: ${state.buffer.join('×')}, 10 frames in ${Date.now() - started} ms, info line "${fps}"`);
    assert.match(fps ?? '', /\d+ fps/, 'the info line shows the frame rate');

    const shot = await canvasScreenshot(page);
    writePng(join(outputDir, 'basic-demo.png'), {
      width: shot.width,
      height: shot.height,
      data: flipRows(shot.data, shot.width, shot.height),
    });
    const figures = sceneFigures(shot.data, state.background);
    console.log(
      `basic demo: ${(figures.coverage * 100).toFixed(1)}% non-background, ${figures.hues} lit hues, luminance spread ${figures.shadingSpread.toFixed(0)}/255`,
    );
    assert.ok(
      figures.coverage > 0.3,
      `at least 30% of the canvas shows the scene (got ${(figures.coverage * 100).toFixed(1)}%)`,
    );
    assert.ok(figures.hues >= 4, `at least 4 distinct lit hues (got ${figures.hues})`);
    assert.ok(
      figures.shadingSpread > 40,
      `surfaces are shaded, not flat (luminance spread ${figures.shadingSpread.toFixed(0)})`,
    );
    assertNoProblems(problems);
    await page.close();
  });

  test('the basic demo keeps rendering after its context is lost and restored', {
    timeout: patient(60_000),
  }, async () => {
    const { page, problems } = await open('/basic/');
    await waitForFrames(page, 3);
    await page.evaluate(
      () =>
        new Promise<void>((resolve) => {
          const { device } = window.effectgraphDemo!;
          const offLost = device.onLost(() => {
            offLost();
            setTimeout(() => device.simulateContextRestore(), 100);
          });
          const offRestored = device.onRestored(() => {
            offRestored();
            resolve();
          });
          device.simulateContextLoss();
        }),
    );
    await waitForFrames(page, 5);
    const shot = await canvasScreenshot(page);
    const background = await page.evaluate(() => [...window.effectgraphDemo!.scene.background]);
    const figures = sceneFigures(shot.data, background);
    console.log(
      `basic demo after restore: ${(figures.coverage * 100).toFixed(1)}% non-background, ${figures.hues} lit hues`,
    );
    assert.ok(figures.coverage > 0.3 && figures.hues >= 4, 'the scene is drawn again after the restore');
    assertNoProblems(problems);
    await page.close();
  });
});

describe('the browser and headless-gl agree', () => {
  // 256² keeps the base64 round trip and both renders well under a second.
  const width = 256,
    height = 256;

  test('one scene file renders the same in Chromium (SwiftShader) and in Node (headless-gl, llvmpipe)', {
    timeout: patient(60_000),
  }, async () => {
    const { page, problems } = await open('/test-harness/');
    await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
    const browserImage = decode(
      await page.evaluate((json, w, h) => window.renderSceneJSON(json, w, h), crossBackendScene, width, height),
    );

    const device = createHeadlessDevice(width, height);
    const renderer = new Renderer(device);
    try {
      const { scene, camera } = loadScene(crossBackendScene);
      assert.ok(camera, 'the scene file has a camera');
      renderer.render(scene, camera);
      const nodeImage: Image = { width, height, data: device.readPixels(0, 0, width, height) };
      const figures = sceneFigures(nodeImage.data, crossBackendScene.background);
      assert.ok(
        figures.coverage > 0.3,
        `the reference scene covers the view (got ${(figures.coverage * 100).toFixed(1)}%)`,
      );
      // Measured (256², this scene): 98.0 % of pixels identical, 1.9 % off by 1/255 (lighting
      // rounding), 7 edge pixels off by > 16 (coverage differs between SwiftShader and
      // llvmpipe); pixelmatch t=0.1 flags 0.009 %, RMSE 1.27, max 189. Allowed: 0.1 %
      // (10× headroom) and RMSE 3 (2×); max error is not bounded, edges may flip fully.
      compareImages(browserImage, nodeImage, {
        name: 'cross-backend',
        threshold: 0.1,
        maxMismatchFraction: 0.001,
        maxRmse: 3,
      });
    } finally {
      renderer.dispose();
      device.dispose();
    }
    assertNoProblems(problems);
    await page.close();
  });
});

describe('global effects agree between the browser and headless-gl', () => {
  // The chain reads depth under reversed-z with clip control in Chromium and under
  // reversed fragment depth in Node: both store the same value, so the depth-reading
  // filters must agree as well as the accumulation.
  const width = 192,
    height = 192;
  const variants = [
    {
      name: 'depth of field, 8 lens samples',
      effects: [{ type: 'depth-of-field', aperture: 0.3, focusDistance: 6, samples: 8 }],
    },
    {
      name: 'depth edges, then depth of field from the depth buffer',
      effects: [
        { type: 'depth-edges', color: [1, 0.2, 0, 1] },
        { type: 'depth-of-field', aperture: 0.3, focusDistance: 6, mode: 'image' },
      ],
    },
    {
      name: 'side-by-side stereo, then tone mapping',
      effects: [
        { type: 'stereo', mode: 'side-by-side', eyeSeparation: 0.3, convergence: 6 },
        { type: 'tone-mapping', operator: 'reinhard', exposure: 1.5 },
      ],
    },
  ];
  for (const { name, effects } of variants) {
    test(`${name}: Chromium (SwiftShader) and Node (llvmpipe) draw the same image`, {
      timeout: patient(60_000),
    }, async () => {
      const json = { ...crossBackendScene, effects };
      const { page, problems } = await open('/test-harness/');
      await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
      const browserImage = decode(
        await page.evaluate((j, w, h) => window.renderSceneJSON(j, w, h), json, width, height),
      );
      const device = createHeadlessDevice(width, height);
      const renderer = new Renderer(device);
      try {
        const { scene, camera } = loadScene(json);
        renderer.render(scene, camera!);
        const nodeImage: Image = { width, height, data: device.readPixels(0, 0, width, height) };
        // Measured (192²): 0.01 / 0.05 / 0.02 % of pixels flagged, RMSE 1.1 / 2.6 / 2.3 — edge coverage differs
        // between SwiftShader and llvmpipe, and the edge filter and blurs widen those pixels; allowed 0.2 % and RMSE 3.
        compareImages(browserImage, nodeImage, {
          name: `cross-backend ${name}`,
          threshold: 0.1,
          maxMismatchFraction: 0.002,
          maxRmse: 3,
        });
      } finally {
        renderer.dispose();
        device.dispose();
      }
      assertNoProblems(problems);
      await page.close();
    });
  }
});

describe('context loss in the browser', () => {
  test('after loseContext/restoreContext the harness draws the same image with the same resources', {
    timeout: patient(60_000),
  }, async () => {
    const { page, problems } = await open('/test-harness/');
    await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
    const report = await page.evaluate(
      (json, w, h) => window.contextLossRoundTrip(json, w, h),
      crossBackendScene,
      128,
      128,
    );
    console.log(
      `context loss: resources ${report.resourcesBefore} before, ${report.resourcesWhileLost} while lost, ${report.resourcesAfter} after; epoch ${report.epochBefore} → ${report.epochAfter}`,
    );
    assert.equal(report.epochAfter, report.epochBefore + 1, 'the device saw one restore');
    assert.equal(report.resourcesWhileLost, 0, 'a lost context holds no resources');
    assert.equal(report.resourcesAfter, report.resourcesBefore, 'the renderer recreated exactly what it had');
    assert.ok(report.renderWhileLostIsQuiet, 'render() during the loss does not throw');
    const beforeImage = decode(report.before);
    const afterImage = decode(report.after);
    assert.ok(
      sceneFigures(afterImage.data, crossBackendScene.background).coverage > 0.3,
      'the image after the restore shows the scene',
    );
    // The same GL stack renders the same commands: anything but a bit-exact match would be a bug.
    compareImages(afterImage, beforeImage, {
      name: 'context-loss-browser',
      threshold: 0,
      maxMismatchFraction: 0,
      maxRmse: 0,
      includeAA: true,
    });
    assertNoProblems(problems);
    await page.close();
  });
});

describe('effect demos in Chromium', () => {
  const pages = [
    {
      path: '/transparency/',
      passes: ['main', 'transparency'],
      shows: /transparency \[full-shading\] by TransparencyTechnique/,
    },
    {
      path: '/silhouette/',
      passes: ['main', 'silhouette:mark', 'silhouette:outline'],
      shows: /stencil: "silhouette" bits/,
    },
    { path: '/post-processing/', passes: ['main'], shows: /G1\. filter:SepiaFilter/ },
    { path: '/toon/', passes: ['main'], shows: /note: ToonShader draws 2 shape instances/ },
  ];
  for (const { path, passes, shows } of pages) {
    test(`${path} renders and explains its pass plan on the page`, { timeout: patient(60_000) }, async () => {
      const { page, problems } = await open(path, { width: 640, height: 480 });
      await waitForFrames(page, 5);
      const explain = await page.$eval('#explain', (e) => e.textContent ?? '');
      const ran = [...explain.matchAll(/^\d+\. (\S+) /gm)].map((m) => m[1]);
      console.log(`${path}: passes ${ran.join(', ')}`);
      assert.deepEqual(ran, passes);
      assert.match(explain, shows);
      const background = await page.evaluate(() => [...window.effectgraphDemo!.scene.background]);
      const shot = await canvasScreenshot(page);
      const figures = sceneFigures(shot.data, background);
      console.log(
        `${path}: ${(100 * figures.coverage).toFixed(1)} % non-background, ${figures.hues} hues, spread ${figures.shadingSpread.toFixed(0)}`,
      );
      assert.ok(figures.coverage > 0.3, 'the scene fills the view');
      writePng(join(outputDir, `demo${path.replaceAll('/', '-').replace(/-$/, '')}.png`), {
        width: shot.width,
        height: shot.height,
        data: flipRows(shot.data, shot.width, shot.height),
      });
      assertNoProblems(problems);
      await page.close();
    });
  }
});

describe('the depth-of-field demo in Chromium', () => {
  test('the focus series refines while still, restarts when the focus moves, and switches to the depth-buffer blur', {
    timeout: patient(90_000),
  }, async () => {
    const { page, problems } = await open('/depth-of-field/', { width: 640, height: 480 });
    await waitForFrames(page, 4);
    const samples = () => page.evaluate(() => window.effectgraphDemo!.renderer.stats.accumulatedSamples);
    const first = await samples();
    await waitForFrames(page, 4);
    const later = await samples();
    const explain = await page.$eval('#explain', (e) => e.textContent ?? '');
    console.log(`depth-of-field: ${first} then ${later} accumulated samples`);
    assert.match(explain, /accumulate:DepthOfField by DepthOfField "lens": reads what is before it 2 times/);
    assert.ok(later > first, 'a still view keeps refining');
    const shot = await canvasScreenshot(page);
    writePng(join(outputDir, 'demo-depth-of-field.png'), {
      width: shot.width,
      height: shot.height,
      data: flipRows(shot.data, shot.width, shot.height),
    });
    // Moved and read back in the page, one frame later: a test runner polling from outside may see several frames pass.
    // (A string, not a function: the test's transpiler would name the inner function with a helper the page lacks.)
    const restarted = (await page.evaluate(`new Promise((resolve) => {
      const demo = window.effectgraphDemo;
      const focus = document.getElementById('focus');
      focus.value = '12';
      focus.dispatchEvent(new Event('input'));
      const start = demo.frames;
      const tick = () => (demo.frames > start ? resolve(demo.renderer.stats.accumulatedSamples) : requestAnimationFrame(tick));
      requestAnimationFrame(tick);
    })`)) as number;
    console.log(`depth-of-field: ${restarted} samples right after the focus moved`);
    assert.ok(restarted <= 4, 'moving the focus restarts the accumulation');
    await page.click('input[name="mode"][value="image"]');
    await waitForFrames(page, 2);
    assert.match(
      await page.$eval('#explain', (e) => e.textContent ?? ''),
      /filter:DepthOfField by DepthOfField "lens": reads the image before it and the scene's depth/,
    );
    assertNoProblems(problems);
    await page.close();
  });
});

describe('the shadows demo in Chromium', () => {
  const viewport = { width: 640, height: 480 };
  const bare = '.bare .overlay, .bare .controls, .bare details.explain-panel { visibility: hidden; }';

  /** Opens the page with the animation stopped at t = 0, so every measured frame shows the same scene. */
  async function openStill(): Promise<{ page: Page; problems: PageProblems }> {
    const opened = await open('/shadows/', viewport);
    await waitForFrames(opened.page, 2);
    await opened.page.click('input[name="animate"]');
    await opened.page.evaluate(() => {
      window.effectgraphShadowsDemo!.seconds = 0;
    });
    await opened.page.addStyleTag({ content: bare });
    await waitForFrames(opened.page, 2);
    return opened;
  }

  /**
   * Where, in canvas pixels (top row first), the sun's shadow of the rook's top-face centre
   * falls on the floor (y = 0), and a control point of open, sunlit floor beside it:
   * the shadow point moved 1.5 units across the sun's direction, away from the pieces.
   */
  async function floorPoints(page: Page): Promise<{ shadow: [number, number]; control: [number, number] }> {
    const s = await page.evaluate(() => {
      const { camera, device } = window.effectgraphDemo!;
      const { sun, rook } = window.effectgraphShadowsDemo!;
      return {
        view: Array.from(camera.viewMatrix()),
        projection: Array.from(camera.projectionMatrix(device.width / device.height)),
        width: device.width,
        height: device.height,
        direction: [...sun.direction],
        top: [...rook.top],
      };
    });
    const [dx, dy, dz] = s.direction as [number, number, number];
    const [tx, ty, tz] = s.top as [number, number, number];
    const t = ty / -dy;
    const shadow = [tx + t * dx, 0, tz + t * dz] as const;
    const across = Math.hypot(dx, dz);
    const control = [shadow[0] + (1.5 * dz) / across, 0, shadow[2] - (1.5 * dx) / across] as const;
    const viewProjection = mat4.multiply(mat4.create(), s.projection as unknown as mat4, s.view as unknown as mat4);
    const toPixel = (p: readonly number[]): [number, number] => {
      const clip = vec4.transformMat4(vec4.create(), [p[0]!, p[1]!, p[2]!, 1], viewProjection);
      const [x, y] = [clip[0]! / clip[3]!, clip[1]! / clip[3]!];
      assert.ok(
        Math.abs(x) < 0.9 && Math.abs(y) < 0.9,
        `floor point (${p.map((c) => c.toFixed(2)).join(', ')}) is inside the view (NDC ${x.toFixed(2)}, ${y.toFixed(2)})`,
      );
      return [Math.round(((x + 1) / 2) * s.width), Math.round(((1 - y) / 2) * s.height)];
    };
    return { shadow: toPixel(shadow), control: toPixel(control) };
  }

  /** Mean luminance (Rec. 709 weights on the 8-bit values) of the 9×9 pixels around `at`, overlays hidden. */
  async function brightness(page: Page, at: readonly [number, number][]): Promise<number[]> {
    await page.evaluate(() => document.body.classList.add('bare'));
    const shot = await canvasScreenshot(page);
    await page.evaluate(() => document.body.classList.remove('bare'));
    return at.map(([cx, cy]) => {
      let sum = 0;
      for (let y = cy - 4; y <= cy + 4; y++) {
        for (let x = cx - 4; x <= cx + 4; x++) {
          const i = (y * shot.width + x) * 4;
          sum += 0.2126 * shot.data[i]! + 0.7152 * shot.data[i + 1]! + 0.0722 * shot.data[i + 2]!;
        }
      }
      return sum / 81;
    });
  }

  /** Toggles a control of the page's form and waits until frames show the change. */
  async function choose(page: Page, selector: string): Promise<void> {
    await page.click(selector);
    await waitForFrames(page, 2);
  }

  test('/shadows/ shadows both lights, names the technique of each, shows fps, ms and draws, and passes the map settings on', {
    timeout: patient(90_000),
  }, async () => {
    // Wider than the other checks, so the page's screenshot shows the scene around the controls.
    const { page, problems } = await open('/shadows/', { width: 1024, height: 680 });
    await waitForFrames(page, 5);
    await page.screenshot({ path: join(outputDir, 'shadows-page.png') });
    const lights = ['SpotLight "spot"', 'DirectionalLight "sun"'];
    const auto = await page.$eval('#explain', (e) => e.textContent ?? '');
    for (const light of lights) {
      const by = new RegExp(`^\\d+\\. shadow-light:${light} \\[single-light\\] by (\\S+)`, 'm').exec(auto)?.[1];
      console.log(`/shadows/ (auto): ${light}'s shadow drawn by ${by}`);
      assert.ok(by, `the explanation names the technique that adds ${light} with its shadow`);
    }
    await page.waitForFunction(
      () => /\d+ fps · [\d.]+ ms · .* \d+ draws/.test(document.getElementById('info')!.textContent ?? ''),
      { timeout: patient(20_000) },
    );
    console.log(`/shadows/: info line "${await page.$eval('#info', (e) => e.textContent)}"`);

    await page.click('input[name="technique"][value="shadow-map"]');
    await waitForFrames(page, 2);
    const explain = await page.$eval('#explain', (e) => e.textContent ?? '');
    const ran = [...explain.matchAll(/^\d+\. (\S+ ?\S*) \[/gm)].map((m) => m[1]);
    console.log(`/shadows/ (shadow-map): passes ${ran.join(', ')}`);
    for (const light of lights) {
      assert.match(
        explain,
        new RegExp(`shadow-map:${light} \\[geometry-only\\] by ShadowMapTechnique`),
        `a shadow-map pass for ${light}`,
      );
      assert.match(explain, new RegExp(`${light}.*into a 2048² map`), `${light}'s map has the default size`);
      assert.match(
        explain,
        new RegExp(`${light}.*(applies it|shadowed on).*9-tap PCF`),
        `${light}'s lookup filters with the default taps`,
      );
    }

    await page.select('select[name="mapSize"]', '1024');
    await page.select('select[name="filterTaps"]', '25');
    await waitForFrames(page, 2);
    const changed = await page.$eval('#explain', (e) => e.textContent ?? '');
    assert.match(changed, /DirectionalLight "sun".*into a 1024² map/, 'the map size reaches the sun');
    assert.match(
      changed,
      /DirectionalLight "sun".*(applies it|shadowed on).*25-tap PCF/,
      'the filter size reaches the sun',
    );

    const background = await page.evaluate(() => [...window.effectgraphDemo!.scene.background]);
    const figures = sceneFigures((await canvasScreenshot(page)).data, background);
    console.log(
      `/shadows/: ${(100 * figures.coverage).toFixed(1)} % non-background, ${figures.hues} hues, spread ${figures.shadingSpread.toFixed(0)}`,
    );
    assert.ok(figures.coverage > 0.3, 'the scene fills the view');
    assertNoProblems(problems);
    await page.close();
  });

  test("the floor behind the rook, away from the sun, is darker with the sun's shadow than without it", {
    timeout: patient(90_000),
  }, async () => {
    const { page, problems } = await openStill();
    const points = await floorPoints(page);
    const [shadowOn, controlOn] = await brightness(page, [points.shadow, points.control]);
    await choose(page, 'input[name="sunShadow"]');
    const without = await page.$eval('#explain', (e) => e.textContent ?? '');
    assert.doesNotMatch(without, /shadow-map:DirectionalLight "sun"/, 'without its roles the sun has no shadow pass');
    const [shadowOff, controlOff] = await brightness(page, [points.shadow, points.control]);
    console.log(
      `sun shadow at pixel ${points.shadow.join(',')}: luminance ${shadowOn!.toFixed(1)} with, ${shadowOff!.toFixed(1)} without (ratio ${(shadowOn! / shadowOff!).toFixed(3)}); ` +
        `sunlit control at ${points.control.join(',')}: ${controlOn!.toFixed(1)} with, ${controlOff!.toFixed(1)} without`,
    );
    assert.ok(
      shadowOn! < 0.75 * shadowOff!,
      `the shadowed floor is darker than 75 % of the unshadowed floor (${shadowOn!.toFixed(1)} vs ${shadowOff!.toFixed(1)})`,
    );
    assert.ok(
      Math.abs(controlOn! - controlOff!) <= 0.03 * controlOff!,
      `the sunlit floor beside it keeps its brightness within 3 % (${controlOn!.toFixed(1)} vs ${controlOff!.toFixed(1)})`,
    );
    assertNoProblems(problems);
    await page.close();
  });

  test("each technique either draws the sun's shadow or says on the page why not, and the page recovers", {
    timeout: patient(120_000),
  }, async () => {
    const { page, problems } = await openStill();
    const points = await floorPoints(page);
    await choose(page, 'input[name="sunShadow"]');
    const [unshadowed] = await brightness(page, [points.shadow]);
    await choose(page, 'input[name="sunShadow"]');
    for (const technique of ['shadow-map', 'shadow-volume', 'soft-shadow-map', 'auto', 'shadow-map']) {
      await choose(page, `input[name="technique"][value="${technique}"]`);
      const state = await page.evaluate(() => ({
        error: window.effectgraphShadowsDemo!.renderError,
        explain: document.getElementById('explain')!.textContent ?? '',
        failedShown: document.getElementById('explain')!.classList.contains('failed'),
      }));
      if (state.error !== null) {
        console.log(`technique ${technique}: render failed, shown on the page: ${state.error}`);
        assert.ok(
          state.failedShown && state.explain.includes(state.error),
          'the error is shown in the explanation box',
        );
        assert.notEqual(technique, 'shadow-map', 'the shadow map renders');
        continue;
      }
      const [shadowed] = await brightness(page, [points.shadow]);
      const by =
        /shadow-light:DirectionalLight "sun" \[[^\]]+\] by (\S+)/.exec(state.explain)?.[1] ??
        /by (\S+) for DirectionalLight "sun"/.exec(state.explain)?.[1] ??
        '(no technique named)';
      const choice = /^shadow: DirectionalLight "sun" .*$/m.exec(state.explain)?.[0];
      console.log(
        `technique ${technique}: sun's shadow drawn by ${by}${choice ? ` (explain: "${choice}")` : ''}; luminance ${shadowed!.toFixed(1)} vs ${unshadowed!.toFixed(1)} unshadowed (ratio ${(shadowed! / unshadowed!).toFixed(3)})`,
      );
      assert.ok(!state.failedShown, 'no stale error is shown after a frame that rendered');
      assert.ok(
        shadowed! < 0.75 * unshadowed!,
        `with ${technique} the floor behind the rook is in shadow (${shadowed!.toFixed(1)} vs ${unshadowed!.toFixed(1)})`,
      );
    }
    assertNoProblems(problems);
    await page.close();
  });
});

describe('the mirrors demo in Chromium', () => {
  const viewport = { width: 640, height: 480 };
  const bare = '.bare .overlay, .bare .controls, .bare details.explain-panel { visibility: hidden; }';

  /**
   * Opens the page and waits for its first frame, which compiles every program and may take
   * longer than waitForFrames allows on a loaded machine (SwiftShader compiles on the CPU).
   */
  async function openMirrors(size: { width: number; height: number }): Promise<{ page: Page; problems: PageProblems }> {
    const opened = await open('/mirrors/', size);
    await opened.page.waitForFunction(() => (window.effectgraphDemo?.frames ?? 0) >= 1, { timeout: patient(60_000) });
    return opened;
  }

  /** Opens the page with the animation stopped at t = 0, so every measured frame shows the same scene. */
  async function openStill(): Promise<{ page: Page; problems: PageProblems }> {
    const opened = await openMirrors(viewport);
    await waitForFrames(opened.page, 2);
    await opened.page.click('input[name="animate"]');
    // No outline anywhere near the measured pixels: what is measured is the reflection alone.
    await opened.page.select('select[name="highlight"]', '');
    await opened.page.evaluate(() => {
      window.effectgraphMirrorsDemo!.seconds = 0;
    });
    await opened.page.addStyleTag({ content: bare });
    await waitForFrames(opened.page, 2);
    return opened;
  }

  /** Toggles a control of the page's form and waits until frames show the change. */
  async function choose(page: Page, selector: string): Promise<void> {
    await page.click(selector);
    await waitForFrames(page, 2);
  }

  /** A point on the king's axis, where it shows directly, and where its reflection in the wall mirror must show. */
  interface Landmark {
    point: number[];
    direct: [number, number];
    reflected: [number, number];
    glass: [number, number];
  }

  /**
   * Reflects points on the red king's axis in the wall mirror's plane and projects them with
   * the page's camera: each must be seen through the glass (the ray from the eye to the
   * reflected point crosses the plane inside the glass, 0.1 from its edges), away from the
   * king itself, and inside the view.
   */
  async function kingInWallMirror(page: Page): Promise<Landmark[]> {
    const s = await page.evaluate(() => {
      const { camera, device } = window.effectgraphDemo!;
      const { mirrors, king } = window.effectgraphMirrorsDemo!;
      const wall = mirrors.find((m) => m.name === 'wall mirror')!;
      return {
        view: Array.from(camera.viewMatrix()),
        projection: Array.from(camera.projectionMatrix(device.width / device.height)),
        eye: [...camera.position],
        width: device.width,
        height: device.height,
        corners: wall.corners.map((c) => [...c]),
        normal: [...wall.normal],
        axis: king.axis.map((p) => [...p]),
      };
    });
    const dot = (a: readonly number[], b: readonly number[]) => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
    const sub = (a: readonly number[], b: readonly number[]) => [a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!];
    const [origin, right, , up] = [
      s.corners[0]!,
      sub(s.corners[1]!, s.corners[0]!),
      null,
      sub(s.corners[3]!, s.corners[0]!),
    ];
    const viewProjection = mat4.multiply(mat4.create(), s.projection as unknown as mat4, s.view as unknown as mat4);
    const toPixel = (p: readonly number[]): [number, number] => {
      const clip = vec4.transformMat4(vec4.create(), [p[0]!, p[1]!, p[2]!, 1], viewProjection);
      const [x, y] = [clip[0]! / clip[3]!, clip[1]! / clip[3]!];
      assert.ok(
        Math.abs(x) < 0.95 && Math.abs(y) < 0.95,
        `(${p.map((c) => c.toFixed(2)).join(', ')}) is inside the view (NDC ${x.toFixed(2)}, ${y.toFixed(2)})`,
      );
      return [Math.round(((x + 1) / 2) * s.width), Math.round(((1 - y) / 2) * s.height)];
    };
    return s.axis.map((point) => {
      const distance = dot(sub(point, origin), s.normal);
      const reflected = point.map((c, i) => c - 2 * distance * s.normal[i]!);
      // Where the eye's ray to the reflected point crosses the mirror plane, in the glass's own units.
      const t = dot(sub(origin, s.eye), s.normal) / dot(sub(reflected, s.eye), s.normal);
      const hit = s.eye.map((c, i) => c + t * (reflected[i]! - c));
      const u = dot(sub(hit, origin), right) / Math.hypot(...right),
        v = dot(sub(hit, origin), up) / Math.hypot(...up);
      const [w, h] = [Math.hypot(...right), Math.hypot(...up)];
      assert.ok(
        t > 0 && t < 1 && u > 0.1 && u < w - 0.1 && v > 0.1 && v < h - 0.1,
        `the reflection of (${point.map((c) => c.toFixed(2)).join(', ')}) is seen through the wall mirror (at ${u.toFixed(2)}, ${v.toFixed(2)} on ${w} × ${h})`,
      );
      const landmark = {
        point,
        direct: toPixel(point),
        reflected: toPixel(reflected),
        glass: [u, v] as [number, number],
      };
      assert.ok(
        Math.hypot(landmark.direct[0] - landmark.reflected[0], landmark.direct[1] - landmark.reflected[1]) > 20,
        'the reflection lies apart from the king itself',
      );
      return landmark;
    });
  }

  /** Mean 8-bit sRGB colour of the 5×5 pixels around each point, overlays hidden. */
  async function colours(page: Page, at: readonly [number, number][]): Promise<[number, number, number][]> {
    await page.evaluate(() => document.body.classList.add('bare'));
    const shot = await canvasScreenshot(page);
    await page.evaluate(() => document.body.classList.remove('bare'));
    return at.map(([cx, cy]) => {
      const sum = [0, 0, 0];
      for (let y = cy - 2; y <= cy + 2; y++) {
        for (let x = cx - 2; x <= cx + 2; x++)
          for (let c = 0; c < 3; c++) sum[c] += shot.data[(y * shot.width + x) * 4 + c]!;
      }
      return sum.map((v) => v / 25) as [number, number, number];
    });
  }

  /** Red-dominant: the red channel more than twice the green and the blue, and not black. */
  const reddish = ([r, g, b]: readonly number[]) => r! > 40 && r! > 2 * Math.max(g!, b!);
  const show = (c: readonly number[]) => `(${c.map((v) => v.toFixed(0)).join(', ')})`;

  test("/mirrors/ renders frames without errors, shows fps, ms, passes and draws, and explains the StencilMirrorTechnique's passes", {
    timeout: patient(90_000),
  }, async () => {
    // Wider than the other checks, so the page's screenshot shows the scene around the controls.
    const { page, problems } = await openMirrors({ width: 1024, height: 680 });
    await waitForFrames(page, 5);
    await page.waitForFunction(
      () => /\d+ fps · [\d.]+ ms · \d+ passes .* \d+ draws/.test(document.getElementById('info')!.textContent ?? ''),
      { timeout: patient(20_000) },
    );
    await page.screenshot({ path: join(outputDir, 'mirrors-page.png') });
    console.log(`/mirrors/: info line "${await page.$eval('#info', (e) => e.textContent)}"`);
    const explain = await page.$eval('#explain', (e) => e.textContent ?? '');
    const ran = [...explain.matchAll(/^\d+\. (\S+(?: "[^"]+"#\d)?) \[/gm)].map((m) => m[1]);
    console.log(`/mirrors/: passes ${ran.join(', ')}`);
    for (const mirror of ['wall mirror', 'side mirror']) {
      assert.match(
        explain,
        new RegExp(
          `^\\d+\\. mirror:Shape "${mirror}"#\\d \\[full-shading\\] by StencilMirrorTechnique.*reflected camera`,
          'm',
        ),
        `a reflection pass for the ${mirror}`,
      );
      assert.match(
        explain,
        new RegExp(`^\\d+\\. mirror-surface:Shape "${mirror}"#\\d \\[full-shading\\] by StencilMirrorTechnique`, 'm'),
        `a surface pass for the ${mirror}`,
      );
    }
    assert.match(
      explain,
      /shadow-map:DirectionalLight "sun" \[geometry-only\] by ShadowMapTechnique/,
      "the sun's shadow is a shadow map, so it appears in the reflections",
    );
    console.log(`/mirrors/: ${/^shadow: DirectionalLight "sun" .*$/m.exec(explain)?.[0]}`);
    assert.match(
      explain,
      /^shadow: DirectionalLight "sun" by ShadowMapTechnique \(auto: .*mirror/m,
      'auto chose the shadow map because of the mirrors',
    );
    assert.match(explain, /silhouette:outline .* outlines \d+ shape instances/, 'the highlighted piece is outlined');

    await choose(page, 'input[name="sideMirror"]');
    const oneMirror = await page.$eval('#explain', (e) => e.textContent ?? '');
    assert.match(oneMirror, /mirror:Shape "wall mirror"/);
    assert.doesNotMatch(oneMirror, /mirror:Shape "side mirror"/, 'the hidden side mirror has no passes');
    await page.select('select[name="highlight"]', '');
    await waitForFrames(page, 2);
    assert.doesNotMatch(
      await page.$eval('#explain', (e) => e.textContent ?? ''),
      /silhouette:/,
      'no highlight, no silhouette passes',
    );
    const state = await page.evaluate(() => ({
      error: window.effectgraphMirrorsDemo!.renderError,
      failed: document.getElementById('explain')!.classList.contains('failed'),
    }));
    assert.deepEqual(state, { error: null, failed: false }, 'every frame rendered');
    const background = await page.evaluate(() => [...window.effectgraphDemo!.scene.background]);
    const figures = sceneFigures((await canvasScreenshot(page)).data, background);
    console.log(
      `/mirrors/: ${(100 * figures.coverage).toFixed(1)} % non-background, ${figures.hues} hues, spread ${figures.shadingSpread.toFixed(0)}`,
    );
    assert.ok(figures.coverage > 0.5, 'the scene fills the view');
    assertNoProblems(problems);
    await page.close();
  });

  test('the red king appears in the wall mirror where its reflection must be, and not without its Mirrored or with brightness 0', {
    timeout: patient(90_000),
  }, async () => {
    const { page, problems } = await openStill();
    const landmarks = await kingInWallMirror(page);
    const reflected = landmarks.map((l) => l.reflected);
    const direct = await colours(
      page,
      landmarks.map((l) => l.direct),
    );
    const withKing = await colours(page, reflected);
    await choose(page, 'input[name="kingMirrored"]');
    const withoutKing = await colours(page, reflected);
    await choose(page, 'input[name="kingMirrored"]');
    await page.$eval('input[name="brightness"]', (input) => {
      (input as HTMLInputElement).value = '0';
      input.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await waitForFrames(page, 2);
    const dull = await colours(page, reflected);
    landmarks.forEach((l, i) => {
      console.log(
        `king axis point (${l.point.map((c) => c.toFixed(2)).join(', ')}): direct at ${l.direct.join(',')} ${show(direct[i]!)}; ` +
          `reflection at ${l.reflected.join(',')} (glass ${l.glass.map((c) => c.toFixed(2)).join(', ')}): ${show(withKing[i]!)} Mirrored, ${show(withoutKing[i]!)} without, ${show(dull[i]!)} at brightness 0`,
      );
    });
    landmarks.forEach((_, i) => {
      assert.ok(reddish(direct[i]!), `the king itself is red at ${landmarks[i]!.direct.join(',')} ${show(direct[i]!)}`);
      assert.ok(
        reddish(withKing[i]!),
        `the king's reflection is red-dominant at ${reflected[i]!.join(',')} ${show(withKing[i]!)}`,
      );
      assert.ok(
        !reddish(withoutKing[i]!),
        `without its Mirrored the king is not in the mirror at ${reflected[i]!.join(',')} ${show(withoutKing[i]!)}`,
      );
      assert.ok(
        !reddish(dull[i]!),
        `at brightness 0 the mirror shows only its own surface at ${reflected[i]!.join(',')} ${show(dull[i]!)}`,
      );
    });
    assertNoProblems(problems);
    await page.close();
  });
});

describe('the highlighting demo in Chromium', () => {
  const viewport = { width: 640, height: 480 };
  const bare = '.bare .overlay, .bare .controls, .bare details.explain-panel { visibility: hidden; }';

  /** The page with the board still (t = 0) and the overlays hidden, under the style sheet `sheet`. */
  async function openStill(): Promise<{ page: Page; problems: PageProblems }> {
    const opened = await open('/highlighting/', viewport);
    // The first frame compiles every program; SwiftShader compiles on the CPU.
    await opened.page.waitForFunction(() => (window.effectgraphDemo?.frames ?? 0) >= 1, { timeout: patient(60_000) });
    await opened.page.click('input[name="animate"]');
    await opened.page.evaluate(() => {
      window.effectgraphHighlightingDemo!.seconds = 0;
    });
    await opened.page.addStyleTag({ content: bare });
    await opened.page.evaluate(() => document.body.classList.add('bare'));
    await waitForFrames(opened.page, 2);
    return opened;
  }

  /** Pixel boxes (±32 px) around the highlighted pieces and around one piece without a Highlight. */
  async function regions(page: Page): Promise<Record<string, [number, number, number, number]>> {
    const s = await page.evaluate(() => {
      const { camera, device } = window.effectgraphDemo!;
      return {
        viewProjection: Array.from(
          mat4Multiply(camera.projectionMatrix(device.width / device.height), camera.viewMatrix()),
        ),
        width: device.width,
        height: device.height,
        pieces: window.effectgraphHighlightingDemo!.pieces.map((p) => ({
          style: p.style,
          axis: p.axis.map((a) => [...a]),
        })),
      };
      function mat4Multiply(a: ArrayLike<number>, b: ArrayLike<number>): number[] {
        const out: number[] = [];
        for (let c = 0; c < 4; c++)
          for (let r = 0; r < 4; r++) {
            let v = 0;
            for (let k = 0; k < 4; k++) v += a[k * 4 + r]! * b[c * 4 + k]!;
            out.push(v);
          }
        return out;
      }
    });
    const toPixel = (p: readonly number[]): [number, number] => {
      const clip = vec4.transformMat4(vec4.create(), [p[0]!, p[1]!, p[2]!, 1], s.viewProjection as unknown as mat4);
      return [
        Math.round(((clip[0]! / clip[3]! + 1) / 2) * s.width),
        Math.round(((1 - clip[1]! / clip[3]!) / 2) * s.height),
      ];
    };
    const around = (points: readonly number[][]): [number, number, number, number] => {
      const px = points.map(toPixel);
      return [
        Math.min(...px.map((p) => p[0])) - 32,
        Math.min(...px.map((p) => p[1])) - 32,
        Math.max(...px.map((p) => p[0])) + 32,
        Math.max(...px.map((p) => p[1])) + 32,
      ];
    };
    const result: Record<string, [number, number, number, number]> = {};
    for (const p of s.pieces) result[p.style] = around(p.axis);
    // The white king on g1 carries no Highlight: no sheet may change it.
    result.plain = around([
      [1.25, 0.4, 1.75],
      [1.25, 1.1, 1.75],
    ]);
    return result;
  }

  const count = (shot: PNG, box: readonly number[], is: (r: number, g: number, b: number) => boolean) => {
    let n = 0;
    for (let y = Math.max(0, box[1]!); y < Math.min(shot.height, box[3]!); y++) {
      for (let x = Math.max(0, box[0]!); x < Math.min(shot.width, box[2]!); x++) {
        const o = (y * shot.width + x) * 4;
        if (is(shot.data[o]!, shot.data[o + 1]!, shot.data[o + 2]!)) n++;
      }
    }
    return n;
  };
  /** Pixels in `box` whose colour changed by more than 24/255 in some channel. */
  const difference = (a: PNG, b: PNG, box: readonly number[]) => {
    let n = 0;
    for (let y = Math.max(0, box[1]!); y < Math.min(a.height, box[3]!); y++) {
      for (let x = Math.max(0, box[0]!); x < Math.min(a.width, box[2]!); x++) {
        const o = (y * a.width + x) * 4;
        if (
          Math.max(
            Math.abs(a.data[o]! - b.data[o]!),
            Math.abs(a.data[o + 1]! - b.data[o + 1]!),
            Math.abs(a.data[o + 2]! - b.data[o + 2]!),
          ) > 24
        )
          n++;
      }
    }
    return n;
  };
  const orange = (r: number, g: number, b: number) => r > 230 && g > 110 && g < 170 && b < 50;
  const cyan = (r: number, g: number, b: number) => b > 170 && g > 150 && r < 120 && b - r > 80;

  test('/highlighting/ draws the three logical styles through the sheet, and switching the sheet restyles only the highlighted pieces', {
    timeout: patient(120_000),
  }, async () => {
    const { page, problems } = await openStill();
    const explain = await page.$eval('#explain', (e) => e.textContent ?? '');
    const ran = [...explain.matchAll(/^\d+\. (\S+) \[/gm)].map((m) => m[1]);
    console.log(`/highlighting/: passes ${ran.join(', ')}`);
    for (const pass of ['halo:composite', 'silhouette:outline', 'texture-edges'])
      assert.ok(ran.includes(pass), `the seed's sheet runs ${pass}`);
    const boxes = await regions(page);
    const seed = await canvasScreenshot(page);
    writePng(join(outputDir, 'demo-highlighting-seed.png'), {
      width: seed.width,
      height: seed.height,
      data: flipRows(seed.data, seed.width, seed.height),
    });
    await page.select('select[name="sheet"]', 'blueprint');
    await waitForFrames(page, 2);
    const blueprint = await canvasScreenshot(page);
    writePng(join(outputDir, 'demo-highlighting-blueprint.png'), {
      width: blueprint.width,
      height: blueprint.height,
      data: flipRows(blueprint.data, blueprint.width, blueprint.height),
    });
    const figures = {
      orangeAtKnight: [count(seed, boxes.selected!, orange), count(blueprint, boxes.selected!, orange)],
      cyanAtKnight: [count(seed, boxes.selected!, cyan), count(blueprint, boxes.selected!, cyan)],
      changed: Object.fromEntries(Object.entries(boxes).map(([k, b]) => [k, difference(seed, blueprint, b)])),
    };
    console.log(
      `/highlighting/: knight (selected) orange px seed/blueprint ${figures.orangeAtKnight.join('/')}, cyan px ${figures.cyanAtKnight.join('/')}; pixels changed by the switch: ${JSON.stringify(figures.changed)}`,
    );
    assert.ok(
      figures.orangeAtKnight[0]! > 30 && figures.orangeAtKnight[1] === 0,
      'seed sheet: the selected knight is outlined in orange; blueprint: not',
    );
    assert.ok(
      figures.cyanAtKnight[1]! > 30 && figures.cyanAtKnight[0] === 0,
      'blueprint sheet: the selected knight glows cyan; seed: not',
    );
    for (const style of ['planned', 'selected', 'emphasised'])
      assert.ok(figures.changed[style]! > 40, `the ${style} piece is restyled`);
    assert.equal(figures.changed.plain, 0, 'a piece without a Highlight looks the same under both sheets');
    // With the wall mirror, every highlight shows in the reflection too (Abb. 28).
    await page.select('select[name="sheet"]', 'classic');
    // The controls are hidden for the screenshots: click the checkbox from the page.
    await page.evaluate(() => (document.querySelector('input[name="mirror"]') as HTMLInputElement).click());
    await waitForFrames(page, 2);
    const mirrored = await page.$eval('#explain', (e) => e.textContent ?? '');
    const shot = await canvasScreenshot(page);
    writePng(join(outputDir, 'demo-highlighting-mirror.png'), {
      width: shot.width,
      height: shot.height,
      data: flipRows(shot.data, shot.width, shot.height),
    });
    for (const pass of [
      /^\d+\. halo:composite:Shape "wall mirror"#1 /m,
      /^\d+\. silhouette:outline:Shape "wall mirror"#1 /m,
      /^\d+\. mirror:Shape "wall mirror"#1 \[full-shading\] by StencilMirrorTechnique for PlanarMirror with TextureEdgesTechnique/m,
    ]) {
      assert.match(mirrored, pass, 'the highlights are drawn in the reflection');
    }
    const error = await page.evaluate(() => window.effectgraphHighlightingDemo!.renderError);
    assert.equal(error, null);
    assertNoProblems(problems);
    await page.close();
  });
});

describe('scene files with image files in Chromium', () => {
  const size = 64;
  const fixtures = join(import.meta.dirname, '..', 'demos', 'test-harness', 'scene-images');
  const read = (name: string) => JSON.parse(readFileSync(join(fixtures, name), 'utf8')) as JsonObject;

  /** The fixture with its named images written inline, as decoded in Node. */
  function inline(name: string): JsonObject {
    const json = read(name);
    for (const node of json.children as JsonObject[]) {
      if (node.type === 'texture') {
        const pixels = bottomRowFirst(
          decodePngImage(new Uint8Array(readFileSync(join(fixtures, node.image as string))), 'image/png', 'png'),
        );
        delete node.image;
        Object.assign(node, { width: pixels.width, height: pixels.height, data: Array.from(pixels.data) });
      }
      if (node.type === 'environment-light') {
        const image = decodeRadianceHDR(new Uint8Array(readFileSync(join(fixtures, node.equirectangular as string))));
        node.equirectangular = { width: image.width, height: image.height, data: Array.from(image.data) };
      }
    }
    return json;
  }

  test('loadSceneFromURL fetches and decodes the images a file names: the frames equal the inline files', {
    timeout: patient(60_000),
  }, async () => {
    const { page, problems } = await open('/test-harness/');
    await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
    for (const name of ['quad.json', 'sky.json']) {
      const fetched = decode(
        await page.evaluate((url, w) => window.renderSceneURL(url, w, w), `scene-images/${name}`, size),
      );
      const given = decode(await page.evaluate((json, w) => window.renderSceneJSON(json, w, w), inline(name), size));
      let differing = 0;
      let lit = 0;
      for (let i = 0; i < fetched.data.length; i += 4) {
        if ([0, 1, 2].some((c) => fetched.data[i + c] !== given.data[i + c])) differing++;
        if (given.data[i]! + given.data[i + 1]! + given.data[i + 2]! > 30) lit++;
      }
      console.log(`${name} from its URL: ${differing} of ${size * size} px differ from the inline file; ${lit} px lit`);
      assert.equal(differing, 0, name);
      assert.ok(lit > 500, `${name} shows the scene`);
    }
    const refusal = (url: string) =>
      page.evaluate(async (u) => {
        try {
          await window.renderSceneURL(u, 8, 8);
          return 'loaded';
        } catch (error) {
          return (error as Error).message;
        }
      }, url);
    assert.match(
      await refusal('scene-images/none.json'),
      /^scene: .*scene-images\/none\.json could not be fetched: HTTP 404$/,
    );
    assert.match(
      await refusal('scene-images/broken.json'),
      /^scene\.children\[0\]\.image: image "nothere\.png" \(.*scene-images\/nothere\.png\) could not be fetched: HTTP 404$/,
    );
    await page.close();
    // The two 404s above were asked for (Chromium logs each as a console error without its URL).
    const asked = problems.list.filter((p) => /none\.json|nothere\.png|status of 404/.test(p));
    assert.equal(asked.length, 4, problems.list.join('\n'));
    assertNoProblems({ list: problems.list.filter((p) => !asked.includes(p)) });
  });
});

describe('textures from browser images in Chromium', () => {
  test('a texture from an ImageBitmap stands as the texture from the ImageData it was drawn from', {
    timeout: patient(60_000),
  }, async () => {
    const { page, problems } = await open('/test-harness/');
    await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
    const size = 32;
    const shots = await page.evaluate((w) => window.bitmapAgainstImageData(w, w), size);
    const bitmap = decode(shots.bitmap);
    const imageData = decode(shots.imageData);
    let differing = 0;
    for (let i = 0; i < bitmap.data.length; i += 4)
      if ([0, 1, 2].some((c) => bitmap.data[i + c] !== imageData.data[i + c])) differing++;
    console.log(`ImageBitmap against ImageData: ${differing} of ${size * size} px differ`);
    assert.equal(differing, 0);
    assertNoProblems(problems);
    await page.close();
  });
});
