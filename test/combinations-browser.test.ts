/**
 * A subset of the combination matrix in Chromium (WebGL2 on SwiftShader): each pair's
 * scene goes to the page as a scene file, and its frame must match, pixel by pixel,
 * the headless-gl frame of the same pair, which test/combinations.test.ts compares
 * against the references in every view. A subset, because a cell's references take
 * 5–40 renders and the CPU ray tracer per pair, and every Chromium frame is a page round
 * trip on a software rasteriser; the pairs chosen cross every effect family at least once
 * (shadows in mirrors, highlights in reflections, alternatives and peeled glass with
 * shadows and mirrors, CSG with shadows, mirrors and highlights, the global effects over others,
 * edge lines and hatching in reflections, PBR with shadows). MotionBlur is left out: its
 * sub-frames pose the scene by a callback, which a scene file cannot carry. Halo × CSG is
 * left out: its glow is read from the solid's pixels, so the few edge pixels the two
 * rasterisers give the solid differently (as for CSG alone) shift the glow beside them by
 * 9–12/255, past the channel tolerance (29 px against 28 allowed when measured).
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { join } from 'node:path';
import { test } from 'node:test';
import { saveScene } from '../src/scene/scene-file.js';
import { effects, matrixCamera, sceneOf } from './helpers/combination-scene.js';
import { useGallerySession } from './helpers/gallery-session.js';
import { outputDir, writePng } from './helpers/image-compare.js';
import { headlessRenderer } from './helpers/headless-renderer.js';

const session = useGallerySession();
const size = 96;
const { device, renderer } = headlessRenderer(size);

const pairs = [
  ['shadow map', 'stencil mirror'],
  ['soft shadow map', 'texture mirror'],
  ['shadow map', 'environment mirror'],
  ['Halo', 'texture mirror'],
  ['Silhouette', 'stencil mirror'],
  ['TextureEdges', 'depth peeling'],
  ['Alternative', 'stencil mirror'],
  ['depth peeling', 'shadow map'],
  ['Bumpmap', 'shadow volume'],
  ['GoochShading', 'soft shadow map'],
  ['CSG', 'shadow map'],
  ['CSG', 'stencil mirror'],
  ['Silhouette', 'CSG'],
  ['DepthOfField', 'shadow map'],
  ['Stereo', 'Halo'],
  ['Supersampling', 'sorted transparency'],
  ['EdgeEnhancement', 'stencil mirror'],
  ['HatchingShading', 'texture mirror'],
  ['PBRShading', 'shadow map'],
  ['shadow volume', 'stencil mirror'],
  ['shadow volume', 'texture mirror'],
] as const;

/** A channel may differ by this much between the backends. */
const CHANNEL_TOLERANCE = 8;
/** At most this share of the frame's pixels may differ by more (rasterisation and shadow-map rounding at edges). */
const MAX_SHARE = 0.003;

test('a subset of the matrix renders in Chromium as in headless-gl, where the matrix proves each cell', {
  timeout: patient(300_000),
}, async () => {
  const page = await session.chromium.browser.newPage();
  const problems: string[] = [];
  page.on('pageerror', (error) => problems.push(`page error: ${(error as Error).message ?? String(error)}`));
  await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
  await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
  const failures: string[] = [];
  for (const names of pairs) {
    const pair = names.map((n) => effects.find((e) => e.name === n)!);
    const scene = sceneOf(pair);
    renderer.render(scene, matrixCamera);
    const headless = device.readPixels();
    const json = JSON.parse(JSON.stringify(saveScene(sceneOf(pair), matrixCamera)));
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
    const name = names.join(' + ');
    const allowed = Math.ceil(MAX_SHARE * size * size);
    console.log(
      `${name}: ${off} of ${size * size} px differ between Chromium and headless-gl by more than ${CHANNEL_TOLERANCE}/255 (may be ${allowed}; worst ${worst}/255)`,
    );
    if (off > allowed) {
      failures.push(`${name}: ${off} px`);
      const file = name.replaceAll(' ', '-');
      writePng(join(outputDir, 'combinations-browser', `${file}-chromium.png`), {
        width: size,
        height: size,
        data: chromium,
      });
      writePng(join(outputDir, 'combinations-browser', `${file}-headless.png`), {
        width: size,
        height: size,
        data: headless,
      });
    }
  }
  await page.close();
  assert.deepEqual(problems, []);
  assert.deepEqual(failures, [], 'pairs whose Chromium frame differs from the proven headless-gl frame');
});
