/** Types of chromium.mjs, for the TypeScript tests and the benchmark. */
import type { Browser } from 'puppeteer-core';

/** Path of the Chromium executable (`CHROMIUM_PATH` or /usr/bin/chromium). */
export const chromiumPath: string;

/** Options of {@link launchChromium}. */
export interface LaunchChromiumOptions {
  /** Longest time one DevTools call (e.g. a long `page.evaluate`) may take, ms; puppeteer's default is 180 000. */
  protocolTimeout?: number;
}

/** A running Chromium with its own temporary profile. */
export interface RunningChromium {
  browser: Browser;
  /** Closes the browser and deletes the profile. */
  close(): Promise<void>;
}

/** Starts headless Chromium with WebGL2 on SwiftShader. */
export function launchChromium(options?: LaunchChromiumOptions): Promise<RunningChromium>;
