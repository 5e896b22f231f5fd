/**
 * The transparency comparison page in Chromium (WebGL2 on SwiftShader): the four ways
 * of Abb. 7 differ where they must — transparency shows what is behind, sorted
 * transparency gets the interpenetrating knot and ball wrong where depth peeling does
 * not, alternatives hide their back layers — and the planning slider cross-fades two
 * designs. Adaptive depth peeling runs on frame-lagged occlusion queries here.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { PNG } from 'pngjs';
import type { Page } from 'puppeteer-core';
import { useGallerySession } from './helpers/gallery-session.js';
import { flipRows, outputDir, writePng } from './helpers/image-compare.js';
import { saveScene } from '../src/scene/scene-file.js';
import { colorError, composite, traceLayers } from './helpers/transparency-reference.js';
import {
  interpenetratingCamera,
  interpenetratingScene,
  materialSurface,
  unlit,
} from './helpers/transparency-scenes.js';
import { Alternative } from '../src/scene/alternative.js';
import { box, plane } from '../src/scene/generators.js';
import { Group } from '../src/scene/group.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { Transform } from '../src/scene/transform.js';

const session = useGallerySession();

async function shot(page: Page, name: string): Promise<PNG> {
  const canvas = await page.$(`#view-${name}`);
  assert.ok(canvas, `the page has a canvas for ${name}`);
  return PNG.sync.read(Buffer.from(await canvas.screenshot({ type: 'png' })));
}

async function waitForFrames(page: Page, count: number): Promise<void> {
  const start = await page.evaluate(() =>
    Math.min(...Object.values(window.effectgraphTransparencyDemo!.views).map((v) => v.frames)),
  );
  await page.waitForFunction(
    (n: number) => Object.values(window.effectgraphTransparencyDemo!.views).every((v) => v.frames >= n),
    { timeout: patient(60_000) },
    start + count,
  );
}

/** Share of pixels whose colour differs by more than `threshold` in some channel, and the mean absolute difference. */
function difference(a: PNG, b: PNG, threshold = 12): { fraction: number; mean: number } {
  // Grid cells may round to canvases a pixel apart in size: compare the common area.
  const width = Math.min(a.width, b.width),
    height = Math.min(a.height, b.height);
  assert.ok(Math.abs(a.width - b.width) <= 2 && Math.abs(a.height - b.height) <= 2, 'the views have one size');
  let over = 0,
    sum = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      let worst = 0;
      for (let c = 0; c < 3; c++) {
        const d = Math.abs(a.data[(y * a.width + x) * 4 + c]! - b.data[(y * b.width + x) * 4 + c]!);
        sum += d;
        worst = Math.max(worst, d);
      }
      if (worst > threshold) over++;
    }
  }
  return { fraction: over / (width * height), mean: sum / (3 * width * height) };
}

describe('the transparency comparison page in Chromium', () => {
  test('opaque, depth peeling, sorted and alternatives differ where they must; the planning slider cross-fades', {
    timeout: patient(180_000),
  }, async () => {
    const page = await session.chromium.browser.newPage();
    await page.setViewport({ width: 1000, height: 900 });
    const problems: string[] = [];
    page.on('pageerror', (e) => problems.push(`page error: ${(e as Error).message}`));
    page.on('console', (m) => {
      if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
    });
    const response = await page.goto(new URL('/transparency-comparison/', session.server.url).href, {
      waitUntil: 'load',
    });
    assert.equal(response?.status(), 200);
    await page.waitForFunction(() => window.effectgraphTransparencyDemo !== undefined, { timeout: patient(30_000) });
    await waitForFrames(page, 4);
    // Occlusion queries answer a frame or two later in a browser: then adaptive peeling knows its layer count.
    await page.waitForFunction(
      () => /the last answer had/.test(document.getElementById('explain-peeling')!.textContent ?? ''),
      { timeout: patient(60_000) },
    );
    const explain = Object.fromEntries(
      await Promise.all(
        ['opaque', 'peeling', 'sorted', 'alternatives', 'planning'].map(async (n) => [
          n,
          await page.$eval(`#explain-${n}`, (e) => e.textContent ?? ''),
        ]),
      ),
    );
    assert.match(explain.opaque!, /left out: TransparencyTechnique/);
    const lagged =
      /depth-peeling:composite .*: (\d+) depth layers? peeled \(adaptive, frame-lagged occlusion queries: the last answer had (\d+) depth layers? with fragments/.exec(
        explain.peeling!,
      );
    assert.ok(lagged, 'the peeling view explains its frame-lagged layer count');
    assert.equal(Number(lagged[1]), Number(lagged[2]) + 1, 'one layer more than the last answer had is peeled');
    assert.ok(
      Number(lagged[2]) >= 4 && Number(lagged[2]) < 8,
      'the knot, the ball and the floor stack four or more layers, fewer than maxLayers',
    );
    assert.match(explain.sorted!, /transparency \[full-shading\] by TransparencyTechnique/);
    assert.match(explain.alternatives!, /alternative:object .*\n.*\n\d+\. alternative:floor /);
    console.log(explain.peeling!.split('\n').find((l: string) => l.includes('composite')));
    const images = Object.fromEntries(
      await Promise.all(
        ['opaque', 'peeling', 'sorted', 'alternatives'].map(async (n) => [n, await shot(page, n)] as const),
      ),
    );
    for (const [n, image] of Object.entries(images))
      writePng(join(outputDir, `transparency-comparison-${n}.png`), {
        width: image.width,
        height: image.height,
        data: flipRows(image.data, image.width, image.height),
      });
    const opaqueVsPeeling = difference(images.opaque!, images.peeling!);
    const sortedVsPeeling = difference(images.sorted!, images.peeling!);
    const alternativesVsPeeling = difference(images.alternatives!, images.peeling!);
    console.log(
      `differences (> 12 steps): opaque/peeling ${(100 * opaqueVsPeeling.fraction).toFixed(1)} %, sorted/peeling ${(100 * sortedVsPeeling.fraction).toFixed(1)} %, alternatives/peeling ${(100 * alternativesVsPeeling.fraction).toFixed(1)} %`,
    );
    assert.ok(opaqueVsPeeling.fraction > 0.2, 'transparency shows what lies behind the knot, the ball and the floor');
    assert.ok(sortedVsPeeling.fraction > 0.01, 'sorting whole shapes gets the interpenetrating knot and ball wrong');
    assert.ok(alternativesVsPeeling.fraction > 0.02, 'alternatives show only front layers');

    const planning = async (t: number) => {
      await page.evaluate((v: number) => window.effectgraphTransparencyDemo!.setBlend(v), t);
      await waitForFrames(page, 2);
      return shot(page, 'planning');
    };
    const [a, half, b] = [await planning(1), await planning(0.5), await planning(0)];
    writePng(join(outputDir, 'transparency-comparison-planning-half.png'), {
      width: half.width,
      height: half.height,
      data: flipRows(half.data, half.width, half.height),
    });
    const ab = difference(a, b),
      ah = difference(a, half),
      hb = difference(half, b);
    console.log(
      `planning: design A vs B ${(100 * ab.fraction).toFixed(1)} %, A vs half ${(100 * ah.fraction).toFixed(1)} %, half vs B ${(100 * hb.fraction).toFixed(1)} %`,
    );
    assert.ok(ab.fraction > 0.03, 'the two designs look different');
    assert.ok(ah.fraction > 0.02 && hb.fraction > 0.02, 'half-way is neither design');
    assert.deepEqual(problems, []);
    await page.close();
  });
});

describe('depth peeling and alternatives in Chromium against the ray-traced references', () => {
  test('reversed-Z with clip control (rasterised depth): peeling finds the right layers, an alternative its front layer', {
    timeout: patient(90_000),
  }, async () => {
    const size = 128;
    const page = await session.chromium.browser.newPage();
    await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
    await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
    const exact = traceLayers(interpenetratingScene({}), interpenetratingCamera, size, size, materialSurface).map((p) =>
      composite(p),
    );
    const errors: string[] = [];
    for (const layers of [2, 6] as const) {
      const json = JSON.parse(
        JSON.stringify(
          saveScene(interpenetratingScene({ technique: 'depth-peeling', layers }), interpenetratingCamera),
        ),
      );
      const image = await page.evaluate((j, w) => window.renderSceneJSON(j, w, w), json, size);
      const e = colorError(new Uint8Array(Buffer.from(image.pixels, 'base64')), exact);
      errors.push(`${layers} layers: mean ${e.mean.toFixed(3)} (${(100 * e.over8).toFixed(2)} % > 8)`);
      if (layers === 6) assert.ok(e.mean < 0.6 && e.over8 < 0.01, `6 layers cover depth complexity 5: mean ${e.mean}`);
      else assert.ok(e.mean > 1.5, 'two layers leave the farther ones out');
    }
    console.log(`Chromium depth peeling against the reference: ${errors.join('; ')}`);
    // Alternatives: depth EQUAL on the rasterised depth (no depth written by the shader here).
    const membership = new Map<Shape, string>();
    const box1 = new Shape(box({ size: 1.2 }), { material: unlit([0.1, 0.35, 0.95]) });
    membership.set(box1, 'a');
    const scene = new Scene([
      new Group([
        Transform.translate(0, 0, -1.5),
        new Shape(plane({ width: 6, height: 6 }), { material: unlit([0.5, 0.48, 0.45], 1, false) }),
      ]),
      new Group([new Alternative({ id: 'a', alpha: 0.5 }), Transform.rotate(0.5, [0.3, 1, 0.1]), box1]),
    ]);
    const json = JSON.parse(JSON.stringify(saveScene(scene, interpenetratingCamera)));
    const image = await page.evaluate((j, w) => window.renderSceneJSON(j, w, w), json, size);
    const front = traceLayers(scene, interpenetratingCamera, size, size, (shape) => ({
      color: shape.material!.emissive,
      alpha: membership.has(shape) ? 0.5 : 1,
      ...(membership.has(shape) ? { group: 'a' } : {}),
    })).map((p) => {
      const layer = p.layers[0];
      return layer ? p.opaque.map((v, k) => 0.5 * v + 0.5 * layer.color[k]!) : p.opaque;
    });
    const e = colorError(new Uint8Array(Buffer.from(image.pixels, 'base64')), front);
    console.log(
      `Chromium alternative (closed double-sided box, front layer only): mean ${e.mean.toFixed(3)} (${(100 * e.over8).toFixed(2)} % > 8)`,
    );
    assert.ok(e.mean < 0.6 && e.over8 < 0.01, 'the front layer, blended by alpha');
    await page.close();
  });
});
