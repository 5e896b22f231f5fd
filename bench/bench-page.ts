/**
 * Opens one benchmark page in Chromium (WebGL2 on SwiftShader): bundles its entry
 * (bench/NAME.ts) with esbuild into bench/results/NAME/, serves that folder with the
 * project's static server, launches Chromium and waits until the page has set its
 * `window` global — the steps every Chromium-side benchmark repeats.
 */
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { Page } from 'puppeteer-core';
import { launchChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/static-server.mjs';
import { bundlePage } from '../test/helpers/bundled-page.js';

const benchDir = dirname(fileURLToPath(import.meta.url));

/** An open benchmark page. */
export interface BenchPage {
  readonly page: Page;
  /** Chromium's version string. */
  readonly version: string;
  /** Uncaught page errors so far. */
  readonly problems: readonly string[];
  close(): Promise<void>;
}

/**
 * Opens bench/`entry`.ts as a page and waits for `window[global]`; page errors are
 * collected and named when the page does not start.
 */
export async function openBenchPage(entry: string, global: string): Promise<BenchPage> {
  const dir = join(benchDir, 'results', entry);
  await bundlePage(join(benchDir, `${entry}.ts`), dir);
  const server = await startServer({ port: 0, root: dir });
  // Frames of several hundred ms on SwiftShader: one evaluate may take minutes on a loaded machine.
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
    page.on('pageerror', (e) => problems.push(String(e)));
    await page.goto(new URL('index.html', server.url.endsWith('/') ? server.url : `${server.url}/`).href);
    await page
      .waitForFunction(
        (name: string) => (window as unknown as Record<string, unknown>)[name] !== undefined,
        { timeout: 30_000 },
        global,
      )
      .catch(() => {
        throw new Error(`the bench page ${entry} did not start: ${problems.join('; ') || 'no error reported'}`);
      });
    return { page, version: await chromium.browser.version(), problems, close };
  } catch (error) {
    await close();
    throw error;
  }
}
