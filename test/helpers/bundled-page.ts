/**
 * A test page of its own in Chromium: a TypeScript entry under test/ bundled with
 * esbuild into test/output/<name>/, served, and opened in a new page of `chromium`
 * that collects page errors and console errors, ready once the entry has set
 * `window[global]`.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as esbuild from 'esbuild';
import type { Page } from 'puppeteer-core';
import type { RunningChromium } from '../../scripts/chromium.mjs';
import { startServer } from '../../scripts/static-server.mjs';
import { patient } from './patience.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');

/** The opened page, what it reported, and how to stop serving it. */
export interface BundledPage {
  readonly page: Page;
  /** Page errors and console errors, in order. */
  readonly problems: string[];
  /** Stops the page's server (the browser is the caller's). */
  close(): Promise<void>;
}

/** Bundles the TypeScript module `entryFile` for the browser into `dir`, as main.js beside an index.html that loads it. */
export async function bundlePage(entryFile: string, dir: string): Promise<void> {
  mkdirSync(dir, { recursive: true });
  await esbuild.build({
    entryPoints: [entryFile],
    outfile: join(dir, 'main.js'),
    bundle: true,
    format: 'esm',
    platform: 'browser',
    target: 'es2022',
    logLevel: 'warning',
  });
  writeFileSync(
    join(dir, 'index.html'),
    '<!doctype html><meta charset="utf-8"><link rel="icon" href="data:,"><script type="module" src="main.js"></script>\n',
  );
}

/** Bundles `test/<entry>`, serves it from test/output/<name>/ and opens it, waiting for `window[global]`. */
export async function openBundledPage(
  chromium: RunningChromium,
  entry: string,
  name: string,
  global: string,
): Promise<BundledPage> {
  const pageDir = join(root, 'test', 'output', name);
  await bundlePage(join(root, 'test', entry), pageDir);
  const server = await startServer({ port: 0, root: pageDir });
  const page = await chromium.browser.newPage();
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });
  await page.goto(new URL('index.html', server.url.endsWith('/') ? server.url : `${server.url}/`).href);
  await page.waitForFunction(
    (g: string) => (window as unknown as Record<string, unknown>)[g] !== undefined,
    {
      timeout: patient(20000),
    },
    global,
  );
  return { page, problems, close: () => server.close() };
}
