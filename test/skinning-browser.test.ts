/**
 * GPU skinning and morph targets in Chromium (WebGL2 on SwiftShader): the skinned bar
 * (4 influences with two morph targets, and 8 influences) and the Khronos samples
 * AnimatedMorphCube and SimpleSkin, played to a time, render in the browser the
 * coverage and view depths of the same meshes posed on the CPU (rendered in the browser
 * too) and of the same GPU-deformed scene under headless-gl. The rest pose is the
 * control: it must differ, or the comparison proves nothing.
 */
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { after, test } from 'node:test';
import type { HarnessCoverage, HarnessDeformation } from '../demos/test-harness/deformation.js';
import { loadGLTF } from '../src/gltf-node.js';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { renderIdBuffer } from '../src/techniques/picking/id-pass.js';
import {
  barCase,
  barCaseNames,
  compareCoverage,
  type Coverage,
  coverageOf,
  cpuTwin,
  type DeformedCase,
  sampleCase,
} from './helpers/deformed-scenes.js';
import { useGallerySession } from './helpers/gallery-session.js';
import { patient } from './helpers/patience.js';

const session = useGallerySession();
const device = createHeadlessDevice(64, 64);
after(() => device.dispose());
const size = 160;

function decode(c: HarnessCoverage): Coverage {
  const covered = new Uint8Array(Buffer.from(c.covered, 'base64'));
  const depthBytes = Buffer.from(c.viewDepth, 'base64');
  const viewDepth = new Float32Array(
    depthBytes.buffer.slice(depthBytes.byteOffset, depthBytes.byteOffset + depthBytes.byteLength),
  );
  return { width: c.width, height: c.height, covered, viewDepth };
}

function headless(scene: DeformedCase['gpu'], subject: DeformedCase): Coverage {
  return coverageOf(renderIdBuffer(device, scene, subject.camera, { width: size, height: size }));
}

/** Coverage may differ on this share of the covered pixels: edge pixels of the same triangles, rounded differently. */
const COVERAGE_TOLERANCE = 0.005;
/** View depth, in scene units (the subjects span 2–4 units). */
const DEPTH_TOLERANCE = 1e-3;
/**
 * Between rasterisers (SwiftShader, llvmpipe) edge rules and subpixel vertex snapping
 * differ: this share of the covered pixels may differ in coverage or in depth beyond
 * `DEPTH_TOLERANCE` plus what a quarter-pixel shift of the sample moves the depth there
 * (a quarter of the largest depth step to a neighbour, large on faces seen edge-on).
 */
const BACKEND_TOLERANCE = 0.01;

/** Pixels both cover whose depths differ by more than the tolerance plus a quarter of `b`'s local depth step. */
function depthBeyondSubpixelShift(a: Coverage, b: Coverage): number {
  const { width, height } = b;
  let n = 0;
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const p = y * width + x;
      if (a.covered[p] !== 1 || b.covered[p] !== 1) continue;
      let step = 0;
      for (const [dx, dy] of [
        [1, 0],
        [-1, 0],
        [0, 1],
        [0, -1],
      ] as const) {
        const q = (y + dy) * width + (x + dx);
        if (x + dx >= 0 && x + dx < width && y + dy >= 0 && y + dy < height && b.covered[q] === 1)
          step = Math.max(step, Math.abs(b.viewDepth[q]! - b.viewDepth[p]!));
      }
      if (Math.abs(a.viewDepth[p]! - b.viewDepth[p]!) > DEPTH_TOLERANCE + 0.25 * step) n++;
    }
  return n;
}

function check(label: string, browser: HarnessDeformation, node: DeformedCase): void {
  const gpu = decode(browser.gpu),
    cpu = decode(browser.cpu);
  const vsCpu = compareCoverage(gpu, cpu, DEPTH_TOLERANCE);
  const nodeGpu = headless(node.gpu, node);
  const vsNode = compareCoverage(gpu, nodeGpu, DEPTH_TOLERANCE);
  const shifted = depthBeyondSubpixelShift(gpu, nodeGpu);
  const vsRest = compareCoverage(gpu, headless(cpuTwin(node.gpu, false), node));
  console.log(
    `${label} in Chromium: ${vsCpu.differ} of ${vsCpu.covered} px differ in coverage from the CPU pose (worst view depth ${vsCpu.worstDepth.toExponential(2)}); from headless-gl ${vsNode.differ} in coverage, ${vsNode.depthOff} in depth by more than ${DEPTH_TOLERANCE} (worst ${vsNode.worstDepth.toExponential(2)}), ${shifted} beyond a quarter-pixel shift; from the rest pose ${vsRest.differ} in coverage`,
  );
  assert.ok(vsCpu.covered > 1500, `${label}: only ${vsCpu.covered} px covered`);
  assert.ok(
    vsCpu.differ <= COVERAGE_TOLERANCE * vsCpu.covered,
    `${label}: ${vsCpu.differ} px differ from the CPU pose`,
  );
  assert.ok(
    vsCpu.worstDepth < DEPTH_TOLERANCE,
    `${label}: view depth differs from the CPU pose by ${vsCpu.worstDepth}`,
  );
  assert.ok(
    vsNode.differ + shifted <= BACKEND_TOLERANCE * vsNode.covered,
    `${label}: ${vsNode.differ} px differ from headless-gl in coverage, ${shifted} in depth`,
  );
  assert.ok(vsRest.differ > 0.05 * vsRest.covered, `${label}: the pose hardly differs from the rest pose`);
}

async function harness() {
  const page = await session.chromium.browser.newPage();
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  await page.goto(new URL('/test-harness/', session.server.url).href, { waitUntil: 'load' });
  await page.waitForFunction('window.harnessReady === true', { timeout: patient(45_000) });
  return { page, errors };
}

test('in Chromium a skinned and morphed bar renders the coverage and depths of its CPU pose and of headless-gl', {
  timeout: patient(120_000),
}, async () => {
  const { page, errors } = await harness();
  for (const name of barCaseNames) {
    const browser = await page.evaluate((n, s) => window.deformedBar(n, s, s), name, size);
    check(name, browser, barCase(name));
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('in Chromium the Khronos samples AnimatedMorphCube and SimpleSkin, played, render like their CPU pose and headless-gl', {
  timeout: patient(120_000),
}, async () => {
  const { page, errors } = await harness();
  const samples = [
    ['AnimatedMorphCube.gltf', 1.7],
    ['simple_skin.gltf', 2.2],
  ] as const;
  for (const [file, time] of samples) {
    const browser = await page.evaluate((f, t, s) => window.deformedSample(f, t, s, s), file, time, size);
    // The same file the page fetched, imported under Node.
    const dir = new URL('../demos/animation/models/', import.meta.url);
    const bytes = new Uint8Array(readFileSync(new URL(file, dir)));
    const json = JSON.parse(new TextDecoder().decode(bytes)) as { buffers?: { uri?: string }[] };
    const resources: Record<string, Uint8Array> = {};
    for (const { uri } of json.buffers ?? [])
      if (uri && !uri.startsWith('data:')) resources[uri] = new Uint8Array(readFileSync(new URL(uri, dir)));
    check(`${file} at ${time} s`, browser, sampleCase(file, await loadGLTF(bytes, { resources }), time));
  }
  assert.deepEqual(errors, []);
  await page.close();
});

/** Pixels of two RGBA8 frames whose colour differs by more than `tolerance` in a channel. */
function pixelsDiffering(a: string, b: string, tolerance: number): number {
  const x = Buffer.from(a, 'base64'),
    y = Buffer.from(b, 'base64');
  let n = 0;
  for (let p = 0; p < x.length; p += 4)
    if (Math.max(Math.abs(x[p]! - y[p]!), Math.abs(x[p + 1]! - y[p + 1]!), Math.abs(x[p + 2]! - y[p + 2]!)) > tolerance)
      n++;
  return n;
}

for (const outlined of [false, true])
  test(`in Chromium a shadowed skinned bar${outlined ? ' under a Silhouette' : ''} posed once a frame by transform feedback renders the frame skinned per draw and its CPU pose`, {
    timeout: patient(120_000),
  }, async () => {
    const { page, errors } = await harness();
    const s = 256;
    const f = await page.evaluate((n, o) => window.posedFrames(n, n, o), s, outlined);
    const vsPerDraw = pixelsDiffering(f.posedOnce, f.perDraw, 1);
    const vsCpu = pixelsDiffering(f.posedOnce, f.cpu, 8);
    const control = pixelsDiffering(f.rest, f.cpu, 8);
    console.log(
      `Chromium${outlined ? ', outlined' : ''}, posed once (${f.notes.posedOnce.slice(0, 80)}…): ${vsPerDraw} px differ by more than 1/255 from the frame skinned per draw, ${vsCpu} by more than 8/255 from the CPU pose; the rest pose differs from the CPU pose in ${control}`,
    );
    assert.match(
      f.notes.posedOnce,
      /^1 deforming shape instance posed once this frame by transform feedback \(1 posing draw/,
    );
    if (outlined) assert.match(f.notes.posedOnce, /outline normals posed too for the 1 outlined/);
    assert.match(f.notes.perDraw, /^1 deforming shape instance deformed in each draw's program/);
    assert.ok(control > 2000, `the rest pose differs in only ${control} px; the test cannot tell`);
    assert.ok(vsPerDraw <= 0.001 * s * s, `${vsPerDraw} px differ from the frame skinned per draw`);
    assert.ok(vsCpu <= 0.01 * control, `${vsCpu} px differ from the CPU pose`);
    assert.deepEqual(errors, []);
    await page.close();
  });
