/**
 * One Chromium session on the demo gallery for a test file: the demos are bundled
 * from the current sources (so a file run alone never tests a stale build), served on
 * a free loopback port, and Chromium is launched; all of it is closed after the file.
 */
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { dirname, join } from 'node:path';
import { after, before } from 'node:test';
import { fileURLToPath } from 'node:url';
import { launchChromium, type RunningChromium } from '../../scripts/chromium.mjs';
import { startServer } from '../../scripts/static-server.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');

/** The running server and browser, available once the file's `before` hook has run. */
export interface GallerySession {
  readonly server: { url: string; close(): Promise<void> };
  readonly chromium: RunningChromium;
}

/** Registers the file's before/after hooks and returns the session they fill in. */
export function useGallerySession(): GallerySession {
  const session = {} as { server: GallerySession['server']; chromium: RunningChromium };
  before(async () => {
    const build = spawnSync(process.execPath, [join(root, 'scripts', 'build-demos.mjs')], { encoding: 'utf8' });
    assert.equal(build.status, 0, `building the demos failed:\n${build.stdout}${build.stderr}`);
    session.server = await startServer({ port: 0, root: join(root, 'demos') });
    session.chromium = await launchChromium();
  });
  after(async () => {
    await session.chromium?.close();
    await session.server?.close();
  });
  return session;
}
