/**
 * The CSG library in Chromium (WebGL2 on SwiftShader, via puppeteer), through the
 * demos/csg page: there EXT_depth_clamp exists (native clamping instead of the
 * emulation) and occlusion queries answer frames late (the query strategy falls back
 * to stencil counting and says so). And through test/csg-browser-page.ts: the
 * browser's depth image by image against the CPU reference computed here in Node.
 */
import assert from 'node:assert/strict';
import { type BundledPage, openBundledPage } from './helpers/bundled-page.js';
import { patient } from './helpers/patience.js';
import { spawnSync } from 'node:child_process';
import { dirname, join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import type { Page } from 'puppeteer-core';
import { launchChromium, type RunningChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/static-server.mjs';
import type { CSGReport } from '../src/csg/index.js';
import type { BrowserCase, BrowserResult } from './csg-browser-page.js';
import {
  csgSettings,
  matrixSize,
  opencsgCases,
  settingApplies,
  turned,
  type Camera,
  type DataScene,
  type OpenCSGCaseName,
  type ScenePrimitive,
} from './csg-fixtures.js';
import { loadOpenCSGScenes, sceneExtract, toDataScene } from './opencsg-scene-data.js';
import {
  assertCheck,
  compare,
  compareIds,
  describeCheck,
  unionReference,
  unshadedPixels,
  type ReferenceImage,
} from './csg-reference.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');

/** Scenes sent to the page as data, by name: what the Node side traces. */
const exactScenes = new Map<string, { products: ScenePrimitive[][]; camera: Camera }>();

/** `name` of {@link exactScenes} as the page receives it. */
function dataScene(name: string, nearCut: boolean): DataScene {
  const { products, camera } = exactScenes.get(name)!;
  return toDataScene(name, products, camera, nearCut);
}
let server: { url: string; close(): Promise<void> };
let chromium: RunningChromium;
let page: Page;
const problems: string[] = [];

interface DemoReport {
  algorithm: string;
  reason: string;
  depthComplexity: string;
  depthClamp: string;
  variant?: string;
  measuredDepthComplexity?: number;
  queryResults?: string;
}

before(async () => {
  const build = spawnSync(process.execPath, [join(root, 'scripts', 'build-demos.mjs')], { encoding: 'utf8' });
  assert.equal(build.status, 0, `building the demos failed:\n${build.stdout}${build.stderr}`);
  server = await startServer({ port: 0, root: join(root, 'demos') });
  chromium = await launchChromium();
  page = await chromium.browser.newPage();
  await page.setViewport({ width: 400, height: 400 });
  page.on('pageerror', (e) => problems.push(String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });
  await page.goto(new URL('csg/index.html', server.url.endsWith('/') ? server.url : `${server.url}/`).href);
  await page.waitForFunction(() => (window.effectgraphCsgDemo?.frames ?? 0) > 2, { timeout: patient(20000) });
});

after(async () => {
  await chromium?.close();
  await server?.close();
});

/** Selects the page's options and returns the report of a frame rendered with them. */
async function show(scene: string, algorithm: string, depthComplexity: string, distance?: number): Promise<DemoReport> {
  await page.evaluate(
    (s, a, d, dist) => {
      const form = document.getElementById('controls') as HTMLFormElement;
      (form.elements.namedItem('scene') as HTMLSelectElement).value = s;
      (form.elements.namedItem('algorithm') as HTMLSelectElement).value = a;
      (form.elements.namedItem('depthComplexity') as HTMLSelectElement).value = d;
      const demo = window.effectgraphCsgDemo!;
      if (dist !== undefined) {
        demo.orbit.distance = dist;
      }
    },
    scene,
    algorithm,
    depthComplexity,
    distance,
  );
  const start = await page.evaluate(() => window.effectgraphCsgDemo!.frames);
  await page.waitForFunction((f) => window.effectgraphCsgDemo!.frames > f + 1, { timeout: patient(20000) }, start);
  return JSON.parse(await page.evaluate(() => JSON.stringify(window.effectgraphCsgDemo!.report))) as DemoReport;
}

describe('CSG in Chromium', () => {
  test('auto picks SCS for the convex widget; no page errors', async () => {
    const r = await show('widget', 'auto', 'none', 5.5);
    console.log(`chromium widget: ${JSON.stringify(r)}`);
    assert.equal(r.algorithm, 'scs');
    assert.match(r.reason, /convex/);
    assert.deepEqual(problems, []);
  });
  test("occlusion queries arrive frames late: the first frames count by stencil, later frames of the still view reuse the queries' answers", async () => {
    const first = await show('widget', 'goldfeather', 'occlusion-query');
    console.log(`chromium widget GF+OQ, first frames: ${JSON.stringify(first)}`);
    // The demo renders every animation frame; the view is still, so the input repeats exactly.
    await page.waitForFunction(() => window.effectgraphCsgDemo!.report?.queryResults === 'earlier-frame', {
      timeout: patient(10000),
    });
    const later = JSON.parse(
      await page.evaluate(() => JSON.stringify(window.effectgraphCsgDemo!.report)),
    ) as DemoReport;
    console.log(`chromium widget GF+OQ, later: ${JSON.stringify(later)}`);
    assert.equal(later.depthComplexity, 'occlusion-query');
    assert.match(later.reason, /occlusion queries on identical input \d+ call\(s\) ago/);
    assert.deepEqual(problems, []);
  });
  test('the near plane cutting the widget uses native EXT_depth_clamp', async () => {
    const r = await show('widget', 'scs', 'none', 1.4);
    console.log(`chromium near cut: ${JSON.stringify(r)}`);
    assert.equal(r.depthClamp, 'native');
    assert.deepEqual(problems, []);
  });
});

describe('CSG in Chromium against the CPU reference', () => {
  let bundled: BundledPage;
  before(async () => {
    bundled = await openBundledPage(chromium, 'csg-browser-page.ts', 'csg-browser-page', 'csgReference');
  });
  after(async () => {
    await bundled?.close();
  });

  const references = new Map<string, ReferenceImage>();
  /** The reference of frame `f` of a case, computed once per scene, view and size. */
  const referenceOf = (c: BrowserCase, f: number): ReferenceImage => {
    const size = c.size ?? 160,
      angle = f * (c.turn ?? 0);
    const key = `${typeof c.scene === 'string' ? c.scene : c.scene.name}@${angle}@${size}`;
    let ref = references.get(key);
    if (!ref) {
      const source =
        typeof c.scene === 'string'
          ? { products: opencsgCases[c.scene].products(), camera: turned(opencsgCases[c.scene].camera(), angle) }
          : exactScenes.get(c.scene.name)!;
      references.set(key, (ref = unionReference(source.products, source.camera, size, size)));
    }
    return ref;
  };

  /** Renders a case in the page and checks every frame against the reference; returns the frames' reports. */
  async function run(name: string, c: BrowserCase, maxMismatch = 0.005): Promise<CSGReport[][]> {
    const result = JSON.parse(
      await bundled.page.evaluate(async (bc) => JSON.stringify(await window.csgReference.render(bc)), c),
    ) as BrowserResult;
    assert.equal(result.error, 0, 'no GL error');
    result.frames.forEach((frame, f) => {
      const ref = referenceOf(c, f);
      const depth = compare(new Uint8Array(Buffer.from(frame.depth, 'base64')), ref);
      const shadedPixels = new Uint8Array(Buffer.from(frame.shaded, 'base64'));
      const shaded = compare(shadedPixels, ref);
      const ids = compareIds(new Uint8Array(Buffer.from(frame.ids, 'base64')), ref);
      const figures = {
        reports: frame.reports,
        depth,
        shaded,
        ids,
        unshaded: unshadedPixels(shadedPixels, new Uint8Array(Buffer.from(frame.depth, 'base64')), ref),
        ms: frame.ms,
        ref,
      };
      console.log(describeCheck(`chromium ${name}${result.frames.length > 1 ? ` frame ${f}` : ''}`, figures));
      assertCheck(figures, {
        maxMismatch,
        minCoverage: 0.05,
        // SwiftShader snaps vertices to a coarser subpixel grid than llvmpipe: at grazing faces that is a depth error
        // of ~1e-4 (headless-gl: < 1e-6), so the bound is a fraction of a pixel of the local depth slope.
        depthOk: (m) =>
          m.maxSlopeError < 0.125
            ? null
            : `max depth error ${m.maxDepthError} is ${m.maxSlopeError.toFixed(3)} px of the local depth slope`,
      });
      for (const r of frame.reports) {
        if (c.options.algorithm !== 'auto') assert.equal(r.algorithm, c.options.algorithm);
        const nearCut = typeof c.scene === 'string' ? opencsgCases[c.scene].nearCut : c.scene.nearCut;
        assert.equal(r.depthClamp, nearCut ? 'native' : 'off');
      }
    });
    assert.deepEqual(bundled.problems, []);
    return result.frames.map((frame) => frame.reports);
  }

  // Occlusion-query settings render several still frames: the first count by stencil (answers arrive frames late),
  // later ones reuse the answers of the identical earlier frame; every frame must match the reference.
  const stillFrames = 4;
  for (const scene of Object.keys(opencsgCases) as OpenCSGCaseName[]) {
    for (const s of csgSettings.filter((x) => settingApplies(opencsgCases[scene], x))) {
      const oq = s.options.depthComplexity === 'occlusion-query';
      test(`${scene}, ${s.label}: depth attachment and EQUAL shading match the ray tracer${oq ? ` in ${stillFrames} still frames` : ''}`, async () => {
        const reports = await run(`${scene} ${s.label}`, {
          scene,
          options: s.options,
          size: matrixSize(scene),
          ...(oq ? { frames: stillFrames } : {}),
        });
        if (oq) {
          assert.equal(reports[0]![0]!.queryResults, 'pending', 'no answers in the first frame');
          assert.notEqual(reports[0]![0]!.depthComplexity, 'occlusion-query');
          const last = reports[reports.length - 1]!;
          assert.ok(
            last.every((r) => r.queryResults === 'earlier-frame' && r.depthComplexity === 'occlusion-query'),
            `frame ${stillFrames - 1} reuses earlier answers: ${last.map((r) => r.reason).join(' | ')}`,
          );
          // SCS's and layered Goldfeather's readbacks come from the earlier frame's copies of the ID texture, not stalls.
          const readsBack = (r: CSGReport) => r.algorithm === 'scs' || r.variant === 'layered';
          if (last.some(readsBack))
            assert.ok(
              last.every((r) => !readsBack(r) || r.transferBoxes === 'earlier-frame'),
              `frame ${stillFrames - 1}'s transfer boxes: ${last.map((r) => r.transferBoxes).join(', ')}`,
            );
        }
      });
    }
  }
  // OpenCSG's exact Widget with the near plane at 4.9 (per-primitive Goldfeather added 1 387 px of false cap here).
  const widget = loadOpenCSGScenes(sceneExtract);
  exactScenes.set('Widget near 4.9', {
    products: widget.scenes.get('Widget')!,
    camera: widget.cameras.get('outside_rot0_near4.9')!,
  });
  for (const s of csgSettings) {
    test(`OpenCSG's exact Widget cut by the near plane at 4.9, 512², ${s.label}: within 0.1 % of the ray tracer`, async () => {
      await run(
        `Widget near 4.9 ${s.label}`,
        { scene: dataScene('Widget near 4.9', true), options: s.options, size: 512 },
        0.001,
      );
    });
  }

  // OpenCSG's exact Cuberack (cube − 343 spheres, every footprint over every other): a stencil count would saturate at 255.
  exactScenes.set('Cuberack', {
    products: widget.scenes.get('Cuberack')!,
    camera: widget.cameras.get('outside_rot0')!,
  });
  for (const s of [
    { label: 'SCS+OQ', options: { algorithm: 'scs', depthComplexity: 'occlusion-query' } as const },
    { label: 'auto (default depth complexity)', options: { algorithm: 'auto' } as const },
  ]) {
    test(`OpenCSG's exact Cuberack, ${s.label}, 4 still frames: the first, whose answers are pending, does not count by stencil (it would saturate) nor run 255 rounds`, async () => {
      const reports = await run(
        `Cuberack ${s.label}`,
        { scene: dataScene('Cuberack', false), options: s.options, size: 128, frames: 4 },
        0.001,
      );
      const first = reports[0]![0]!;
      const last = reports[reports.length - 1]![0]!;
      console.log(
        `chromium Cuberack ${s.label}: first frame ${first.algorithm}+${first.depthComplexity}, k = ${first.measuredDepthComplexity}, ${first.passes} subtractions, ${first.draws} draws; last frame ${last.depthComplexity} (${last.queryResults}), ${last.passes} subtractions, ${last.draws} draws`,
      );
      // Once, the first frame ran 255 rounds of 343 subtractions: 175 630 draws, 260 s; later it counted by stencil to 255 first.
      assert.equal(first.algorithm, 'scs');
      assert.equal(first.queryResults, 'pending');
      assert.equal(first.measuredDepthComplexity, undefined);
      assert.equal(first.depthComplexity, 'none');
      assert.match(first.reason, /not counted by stencil: the footprints allow \d+ rounds/);
      assert.ok(first.draws < 5000, `${first.draws} draws in the first frame`);
      assert.equal(last.queryResults, 'earlier-frame');
      assert.ok(last.draws <= first.draws, `the queries' schedule is no longer: ${last.draws} draws`);
    });
  }

  test('widget, SCS+OQ, a view turning every frame: no answers ever match the input, every frame counts by stencil and is right', async () => {
    const reports = await run('widget SCS+OQ turning', {
      scene: 'widget',
      options: { algorithm: 'scs', depthComplexity: 'occlusion-query' },
      frames: 4,
      turn: 0.15,
    });
    // Frame 0 repeats the still test's view (it may reuse that test's answers); the others are new views.
    for (const frame of reports.slice(1)) assert.equal(frame[0]!.depthComplexity, 'stencil');
  });
});
