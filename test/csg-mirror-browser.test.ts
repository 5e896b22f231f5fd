/**
 * Transparent CSG in mirrors and a CSG solid as an environment mirror in Chromium
 * (WebGL2 on SwiftShader): each scene of test/csg-mirror.test.ts goes to the page as a
 * scene file, and its frame must match, pixel by pixel, the headless-gl frame that test
 * proves against its references (with EdgeEnhancement, the lines of each layer: see
 * test/csg-transparent-edges.test.ts). Chromium answers occlusion queries frames later, so
 * its reflected views peel the fixed layers these scenes ask for just the same.
 */
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import type { PerspectiveCamera } from '../src/scene/camera.js';
import { Group } from '../src/scene/group.js';
import { EnvironmentMirror, Mirrored, PlanarMirror } from '../src/scene/mirror.js';
import { EdgeEnhancement } from '../src/scene/npr-shading.js';
import { Scene } from '../src/scene/scene.js';
import { saveScene } from '../src/scene/scene-file.js';
import { Renderer } from '../src/renderer.js';
import {
  camera,
  cutBall,
  cutBallSurroundings,
  cutBallView,
  options,
  pieces,
  wallMirror,
} from './helpers/csg-mirror-scenes.js';
import { useGallerySession } from './helpers/gallery-session.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { patient } from './helpers/patience.js';

const session = useGallerySession();
const size = 128;
const device = createHeadlessDevice(size, size);
after(() => device.dispose());
/** A channel may differ by this much between the backends … */
const CHANNEL_TOLERANCE = 8;
/** … in at most this share of the frame's pixels (edge pixels of the two rasterisers). */
const MAX_SHARE = 0.005;

function scenes(): { name: string; scene: Scene; view: PerspectiveCamera }[] {
  const wall = (technique: 'stencil' | 'texture') => {
    const mirror = new PlanarMirror({ brightness: 1, technique });
    return new Scene([new Mirrored({ mirror }), ...pieces(false), wallMirror(mirror)], options);
  };
  const chrome = new EnvironmentMirror({ brightness: 1, size });
  // Lines on every layer the reflected view peels (test/csg-transparent-edges.test.ts proves them in headless-gl).
  const lined = (technique: 'stencil' | 'texture') => {
    const mirror = new PlanarMirror({ brightness: 1, technique });
    const ink = new EdgeEnhancement({ name: 'ink', color: [0, 1, 0], width: 1 });
    return new Scene([new Mirrored({ mirror }), new Group([ink, ...pieces(false)]), wallMirror(mirror)], options);
  };
  return [
    { name: 'transparent CSG in a stencil mirror', scene: wall('stencil'), view: camera },
    { name: 'transparent CSG in a texture mirror', scene: wall('texture'), view: camera },
    { name: 'transparent CSG under EdgeEnhancement in a stencil mirror', scene: lined('stencil'), view: camera },
    { name: 'transparent CSG under EdgeEnhancement in a texture mirror', scene: lined('texture'), view: camera },
    {
      name: 'a CSG solid as an environment mirror',
      scene: new Scene([new Mirrored({ mirror: chrome }), ...cutBallSurroundings(), cutBall(chrome)], options),
      view: cutBallView,
    },
  ];
}

test('transparent CSG in mirrors and a CSG environment mirror render in Chromium as in headless-gl', {
  timeout: patient(300_000),
}, async () => {
  const page = await session.chromium.browser.newPage();
  const problems: string[] = [];
  page.on('pageerror', (error) => problems.push(`page error: ${(error as Error).message ?? String(error)}`));
  await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
  await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
  const failures: string[] = [];
  const renderer = new Renderer(device);
  try {
    for (const { name, scene, view } of scenes()) {
      renderer.render(scene, view);
      const headless = device.readPixels();
      const json = JSON.parse(JSON.stringify(saveScene(scene, view)));
      const image = await page.evaluate((j, w) => window.renderSceneJSON(j, w, w), json, size);
      const chromium = new Uint8Array(Buffer.from(image.pixels, 'base64'));
      let off = 0,
        worst = 0;
      for (let p = 0; p < size * size; p++) {
        let d = 0;
        for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(chromium[4 * p + c]! - headless[4 * p + c]!));
        worst = Math.max(worst, d);
        if (d > CHANNEL_TOLERANCE) off++;
      }
      const allowed = Math.ceil(MAX_SHARE * size * size);
      console.log(
        `${name}: ${off} of ${size * size} px differ between Chromium and headless-gl by more than ${CHANNEL_TOLERANCE}/255 (may be ${allowed}; worst ${worst}/255)`,
      );
      const file = name.replaceAll(' ', '-');
      writePng(join(outputDir, 'csg-mirror-browser', `${file}-chromium.png`), {
        width: size,
        height: size,
        data: chromium,
      });
      writePng(join(outputDir, 'csg-mirror-browser', `${file}-headless.png`), {
        width: size,
        height: size,
        data: headless,
      });
      if (off > allowed) failures.push(`${name}: ${off} px`);
    }
  } finally {
    renderer.dispose();
    await page.close();
  }
  assert.deepEqual(problems, []);
  assert.deepEqual(failures, [], 'scenes whose Chromium frame differs from the proven headless-gl frame');
});
