/**
 * The surface-shadings gallery page in Chromium: one column model per surface shading,
 * side by side. Each column's shaft is measured where it projects, with its shading
 * and with the page's switch set to the standard shading, and must differ in the way
 * its shading defines: toon in few flat bands, Gooch towards blue, hatching in two
 * tones, edge enhancement with the same fill but dark lines along the silhouette.
 * And one scene file with every NPR shading renders alike in Chromium and headless-gl.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { mat4, vec4 } from 'gl-matrix';
import { PNG } from 'pngjs';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { loadScene } from '../src/scene/scene-file.js';
import { Renderer } from '../src/renderer.js';
import { useGallerySession } from './helpers/gallery-session.js';
import { compareImages, flipRows, outputDir, writePng } from './helpers/image-compare.js';

const session = useGallerySession();

/** What one column shows on the shaft. */
interface ColumnFigures {
  readonly label: string;
  /** Mean sRGB colour of the shaft's middle 60 %. */
  readonly mean: readonly [number, number, number];
  /** Distinct colours there, quantised to 16 levels per channel. */
  readonly distinct: number;
  /** Share of its pixels bluer than red (the stone is warm: only Gooch's cool tone is). */
  readonly cool: number;
  /** Share of its pixels within 45 levels of the hatching's ink or paper. */
  readonly twoTone: number;
  /** Share of the shaft's rows with a dark pixel (luma < 40) within 3 px of both silhouettes. */
  readonly rimLines: number;
  /** Mean luma change from one pixel to the next across the shaft: relief (flutes) makes it ripple. */
  readonly ripple: number;
}

describe('the surface-shadings page in Chromium', () => {
  test('each column differs from the standard one where its shading must', { timeout: patient(90_000) }, async () => {
    const page = await session.chromium.browser.newPage();
    const problems: string[] = [];
    page.on('pageerror', (error) => problems.push(`page error: ${(error as Error).message ?? String(error)}`));
    page.on('console', (message) => {
      if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
    });
    await page.setViewport({ width: 900, height: 420 });
    const response = await page.goto(new URL('/surface-shadings/', session.server.url).href, { waitUntil: 'load' });
    assert.equal(response?.status(), 200);
    await page.waitForFunction('window.effectgraphDemo !== undefined && window.effectgraphDemo.frames >= 3', {
      timeout: patient(20_000),
    });
    await page.addStyleTag({ content: '.overlay, .controls, details.explain-panel { visibility: hidden; }' });
    const start = await page.evaluate(() => window.effectgraphDemo!.frames);
    await page.waitForFunction(
      (n: number) => window.effectgraphDemo!.frames >= n,
      { timeout: patient(20_000) },
      start + 2,
    );
    const explain = await page.$eval('#explain', (e) => e.textContent ?? '');
    const s = await page.evaluate(() => {
      const { camera, device } = window.effectgraphDemo!;
      return {
        view: Array.from(camera.viewMatrix()),
        projection: Array.from(camera.projectionMatrix(device.width / device.height)),
        columns: window.effectgraphSurfaceShadingsDemo!.columns,
      };
    });
    const screenshot = async () =>
      PNG.sync.read(Buffer.from(await (await page.$('canvas'))!.screenshot({ type: 'png' })));
    const shaded = await screenshot();
    // Hidden for the screenshots, so clicked from the page: a checkbox's click() fires its change event.
    await page.$eval('#shadings', (e) => (e as HTMLInputElement).click());
    const next = await page.evaluate(() => window.effectgraphDemo!.frames);
    await page.waitForFunction(
      (n: number) => window.effectgraphDemo!.frames >= n,
      { timeout: patient(20_000) },
      next + 2,
    );
    const plain = await screenshot();
    const plainExplain = await page.$eval('#explain', (e) => e.textContent ?? '');
    for (const [name, shot] of [
      ['demo-surface-shadings', shaded],
      ['demo-surface-shadings-off', plain],
    ] as const) {
      writePng(join(outputDir, `${name}.png`), {
        width: shot.width,
        height: shot.height,
        data: flipRows(shot.data, shot.width, shot.height),
      });
    }
    const { width, height } = shaded;
    const viewProjection = mat4.multiply(mat4.create(), s.projection as unknown as mat4, s.view as unknown as mat4);
    const toPixel = (x: number, y: number, z: number): [number, number] => {
      const clip = vec4.transformMat4(vec4.create(), [x, y, z, 1], viewProjection);
      return [((clip[0]! / clip[3]! + 1) / 2) * width, ((1 - clip[1]! / clip[3]!) / 2) * height];
    };
    const luma = (c: readonly number[]) => 0.2126 * c[0]! + 0.7152 * c[1]! + 0.0722 * c[2]!;
    const ink = [20, 20, 26],
      paper = [247, 242, 230];
    const near = (c: readonly number[], d: readonly number[]) =>
      Math.max(...c.map((v, k) => Math.abs(v - d[k]!))) <= 45;

    const measure = (shot: PNG, col: (typeof s.columns)[number]): ColumnFigures => {
      const at = (x: number, y: number) => {
        const i = (Math.round(y) * width + Math.round(x)) * 4;
        return [shot.data[i]!, shot.data[i + 1]!, shot.data[i + 2]!] as const;
      };
      const [, yTop] = toPixel(col.x, col.shaftTop - 0.25, 0);
      const [, yBottom] = toPixel(col.x, col.shaftBottom + 0.25, 0);
      const sum = [0, 0, 0];
      const colours = new Set<number>();
      let pixels = 0,
        twoTone = 0,
        cool = 0,
        rows = 0,
        rimRows = 0,
        steps = 0,
        change = 0;
      for (let y = Math.ceil(yTop); y <= yBottom; y++) {
        const world =
          col.shaftBottom + 0.25 + ((yBottom - y) / (yBottom - yTop)) * (col.shaftTop - col.shaftBottom - 0.5);
        const [left] = toPixel(col.x - col.shaftRadius, world, 0);
        const [right] = toPixel(col.x + col.shaftRadius, world, 0);
        const w = right - left;
        for (let x = Math.ceil(left + 0.2 * w); x <= right - 0.2 * w; x++) {
          const c = at(x, y);
          c.forEach((v, k) => {
            sum[k]! += v;
          });
          colours.add(((c[0] >> 4) << 8) | ((c[1] >> 4) << 4) | (c[2] >> 4));
          if (near(c, ink) || near(c, paper)) twoTone++;
          if (c[2] > c[0]) cool++;
          if (x > Math.ceil(left + 0.2 * w)) {
            change += Math.abs(luma(c) - luma(at(x - 1, y)));
            steps++;
          }
          pixels++;
        }
        const dark = (edge: number) => {
          for (let x = Math.floor(edge - 3); x <= edge + 3; x++) if (luma(at(x, y)) < 40) return true;
          return false;
        };
        rows++;
        if (dark(left) && dark(right)) rimRows++;
      }
      const mean = sum.map((v) => v / pixels) as unknown as [number, number, number];
      return {
        label: col.label,
        mean,
        distinct: colours.size,
        cool: cool / pixels,
        twoTone: twoTone / pixels,
        rimLines: rimRows / rows,
        ripple: change / steps,
      };
    };
    const describeFigures = (f: ColumnFigures) =>
      `mean ${f.mean.map((v) => v.toFixed(0)).join(',')}, ${f.distinct} colours, bluer than red ${(100 * f.cool).toFixed(0)}%, two-tone ${(100 * f.twoTone).toFixed(0)}%, rim lines ${(100 * f.rimLines).toFixed(0)}% of rows, ripple ${f.ripple.toFixed(2)}`;
    const meanDifference = (a: ColumnFigures, b: ColumnFigures) =>
      Math.max(...a.mean.map((v, k) => Math.abs(v - b.mean[k]!)));
    const figures = new Map(
      s.columns.map((col) => {
        const on = measure(shaded, col),
          off = measure(plain, col);
        console.log(`${col.label}: ${describeFigures(on)} | without its shading: ${describeFigures(off)}`);
        return [col.label, { on, off }] as const;
      }),
    );
    const standard = figures.get('Blinn-Phong')!,
      toon = figures.get('toon')!,
      gooch = figures.get('Gooch')!;
    const hatching = figures.get('hatching')!,
      edges = figures.get('edge enhancement')!,
      bump = figures.get('bump mapping')!;
    assert.ok(meanDifference(standard.on, standard.off) < 1, 'the standard column is the same either way');
    assert.ok(toon.on.distinct * 2 <= toon.off.distinct, 'toon shading has few flat bands');
    assert.ok(
      bump.on.ripple > 3 * bump.off.ripple && bump.on.ripple > 2,
      'the flutes of the bump map ripple the shading across the shaft',
    );
    assert.ok(gooch.on.cool > 0.15 && gooch.off.cool === 0, 'Gooch shading turns blue away from the light');
    assert.ok(hatching.on.twoTone > 0.6 && hatching.off.twoTone < 0.1, 'hatching is ink on paper');
    assert.ok(edges.on.rimLines > 0.8 && edges.off.rimLines < 0.2, 'edge enhancement draws the silhouette');
    assert.ok(meanDifference(edges.on, edges.off) <= 2, 'edge enhancement keeps the Blinn-Phong fill');
    for (const f of [gooch, hatching])
      assert.ok(meanDifference(f.on, f.off) > 10, `${f.on.label} differs from Blinn-Phong`);
    assert.doesNotMatch(plainExplain, /edge-enhancement|NPR/, 'without the attributes, no NPR shader and no edge pass');
    const ran = [...explain.matchAll(/^\d+\. (\S+) /gm)].map((m) => m[1]);
    assert.deepEqual(ran, ['main', 'edge-enhancement:geometry', 'edge-enhancement:detect', 'edge-enhancement:lines']);
    assert.match(explain, /BumpShader for Bumpmap draws 3 shape instances/);
    assert.match(
      explain,
      /ToonShader draws 3 shape instances, GoochShader draws 3 shape instances, HatchingShader draws 3 shape instances, EdgeEnhancementShader draws 3 shape instances; NPR shading ignores shadows/,
    );
    assert.deepEqual(problems, []);
    await page.close();
  });
});

// Every NPR shading in one scene file, with a light that leaves part of each shape unlit.
const nprScene = {
  background: [0.85, 0.86, 0.88, 1],
  camera: { type: 'perspective', fovY: 0.8, near: 0.1, far: 50, position: [0.5, 2.2, 5.5], target: [0, 0.5, 0] },
  children: [
    { type: 'ambient-light', intensity: 0.15 },
    { type: 'directional-light', direction: [-0.9, -0.5, -0.2] },
    {
      type: 'group',
      children: [
        { type: 'transform', rotate: { angle: -Math.PI / 2, axis: [1, 0, 0] } },
        { type: 'shape', geometry: { type: 'plane', width: 8, height: 8 }, material: { diffuse: [0.6, 0.6, 0.62] } },
      ],
    },
    {
      type: 'group',
      children: [
        { type: 'toon-shading', bands: 3 },
        { type: 'transform', translate: [-1.6, 0.6, 0] },
        {
          type: 'shape',
          geometry: { type: 'sphere', radius: 0.55, widthSegments: 48, heightSegments: 24 },
          material: { diffuse: [0.9, 0.4, 0.2] },
        },
      ],
    },
    {
      type: 'group',
      children: [
        { type: 'gooch-shading' },
        { type: 'transform', translate: [-0.5, 0.6, 0] },
        {
          type: 'shape',
          geometry: { type: 'sphere', radius: 0.55, widthSegments: 48, heightSegments: 24 },
          material: { diffuse: [0.9, 0.4, 0.2] },
        },
      ],
    },
    {
      type: 'group',
      children: [
        { type: 'hatching-shading', spacing: 6 },
        { type: 'transform', translate: [0.6, 0.6, 0] },
        {
          type: 'shape',
          geometry: { type: 'sphere', radius: 0.55, widthSegments: 48, heightSegments: 24 },
          material: { diffuse: [0.9, 0.9, 0.9] },
        },
      ],
    },
    {
      type: 'group',
      children: [
        { type: 'edge-enhancement', width: 2 },
        { type: 'transform', translate: [1.7, 0.5, 0], rotate: { angle: 0.5, axis: [0, 1, 0] } },
        { type: 'shape', geometry: { type: 'box', size: 0.9 }, material: { diffuse: [0.3, 0.5, 0.9] } },
      ],
    },
  ],
};

describe('NPR shadings on both backends', () => {
  test('one scene file with every NPR shading renders the same in Chromium and in headless-gl', {
    timeout: patient(60_000),
  }, async () => {
    const width = 256,
      height = 192;
    const page = await session.chromium.browser.newPage();
    await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
    await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
    const shot = await page.evaluate((json, w, h) => window.renderSceneJSON(json, w, h), nprScene, width, height);
    await page.close();
    const browserImage = { width, height, data: new Uint8Array(Buffer.from(shot.pixels, 'base64')) };
    const device = createHeadlessDevice(width, height);
    const renderer = new Renderer(device);
    try {
      const { scene, camera } = loadScene(nprScene);
      renderer.render(scene, camera!);
      assert.match(renderer.explain(), /edge-enhancement:lines/);
      const nodeImage = { width, height, data: device.readPixels(0, 0, width, height) };
      // Hatching strokes and edge lines are hard-edged: a pixel that flips between the
      // rasterisers flips fully, so the share of differing pixels is what is bounded.
      const figures = compareImages(browserImage, nodeImage, {
        name: 'npr-cross-backend',
        threshold: 0.1,
        maxMismatchFraction: 0.005,
        maxRmse: 6,
      });
      console.log(
        `NPR scene, Chromium vs headless-gl: ${(figures.fraction * 100).toFixed(3)} % pixels differ, RMSE ${figures.rmse.toFixed(2)}`,
      );
    } finally {
      renderer.dispose();
      device.dispose();
    }
  });
});
