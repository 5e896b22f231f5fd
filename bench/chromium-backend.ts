/**
 * The Chromium backend (WebGL2 on SwiftShader via puppeteer-core): bundles the bench
 * page with esbuild, serves bench/ with the project's static server and drives the
 * page, where effectgraph and three.js run side by side in one session.
 */
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as esbuild from 'esbuild';
import { launchChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/static-server.mjs';
import type { BenchBackend } from './backend.js';
import type { BackendInfo, KnobRequest, KnobTimingWire, RendererTiming, SceneRequest } from './records.js';

const benchDir = dirname(fileURLToPath(import.meta.url));

/** Bundles bench/page/main.ts to bench/results/page/main.js, where bench/page/index.html loads it. */
async function bundlePage(): Promise<void> {
  await esbuild.build({
    entryPoints: [join(benchDir, 'page', 'main.ts')],
    outfile: join(benchDir, 'results', 'page', 'main.js'),
    bundle: true,
    format: 'esm',
    platform: 'browser',
    target: 'es2022',
    sourcemap: true,
    logLevel: 'warning',
  });
}

/** Opens Chromium on the bench page. */
export async function openChromiumBackend(): Promise<BenchBackend> {
  await bundlePage();
  const server = await startServer({ port: 0, root: benchDir });
  // A knob value at 4× supersampling draws 2048² pixels per frame on the CPU; one
  // evaluate may take minutes on a loaded machine.
  const chromium = await launchChromium({ protocolTimeout: 600_000 }).catch(async (error: unknown) => {
    await server.close();
    throw error;
  });
  const close = async () => {
    await chromium.close();
    await server.close();
  };
  try {
    const page = await chromium.browser.newPage();
    const problems: string[] = [];
    page.on('pageerror', (error) => problems.push(String((error as Error).message ?? error)));
    page.on('console', (message) => {
      if (message.type() === 'error') problems.push(message.text());
    });
    await page.goto(new URL('page/', server.url).href, { waitUntil: 'load' });
    await page.waitForFunction('window.bench !== undefined', { timeout: 10_000 }).catch(() => {
      throw new Error(`the bench page did not start: ${problems.join('; ') || 'no error reported'}`);
    });
    const gpu: BackendInfo = await page.evaluate(() => window.bench.info());
    const info: BackendInfo = { ...gpu, version: `${gpu.version}; ${await chromium.browser.version()}` };
    return {
      info,
      renderers: ['effectgraph', 'three', 'raw'],
      timeScene: (request: SceneRequest): Promise<RendererTiming[]> =>
        page.evaluate((r) => window.bench.timeScene(r), request),
      timeKnob: async (request: KnobRequest) => {
        const wire: KnobTimingWire = await page.evaluate((r) => window.bench.timeKnob(r), request);
        return { samples: wire.samples, pixels: new Uint8Array(Buffer.from(wire.pixels, 'base64')) };
      },
      close,
    };
  } catch (error) {
    await close();
    throw error;
  }
}
