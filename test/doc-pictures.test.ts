/**
 * The pictures in README.md and the guides are rendered here, from the example scene
 * files in demos/scenes, so they never go stale: each is rendered again and compared
 * with the committed PNG in docs/images (`UPDATE_GOLDEN=1` rewrites them), and every
 * picture a page shows must exist.
 */
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { loadScene } from '../src/scene/scene-file.js';
import { compareImages, readPng, updatingGoldens, writePng } from './helpers/image-compare.js';

const root = join(import.meta.dirname, '..');
const images = join(root, 'docs', 'images');
const width = 480;
const height = 300;

/** Picture name → the scene file it shows. */
const pictures: Record<string, string> = {
  'shadow-mirror-outline': 'effects.json',
  'csg-shadow': 'csg-shadow.json',
  'glass-halo-toon': 'glass-and-highlights.json',
  'chrome-gooch-filters': 'chrome-and-filters.json',
  'pbr-spheres': 'pbr-spheres.json',
  'bump-studs': 'bump-studs.json',
};

/** Which pictures each page shows. */
const pages: Record<string, string[]> = {
  'README.md': Object.keys(pictures),
  'docs/shadows.md': ['shadow-mirror-outline', 'csg-shadow'],
  'docs/mirrors.md': ['shadow-mirror-outline', 'chrome-gooch-filters'],
  'docs/transparency.md': ['glass-halo-toon'],
  'docs/highlighting.md': ['glass-halo-toon', 'shadow-mirror-outline'],
  'docs/surface-shading.md': ['glass-halo-toon', 'chrome-gooch-filters'],
  'docs/csg.md': ['csg-shadow'],
  'docs/global-effects.md': ['chrome-gooch-filters'],
  'docs/pbr.md': ['pbr-spheres'],
  'docs/bump-mapping.md': ['bump-studs'],
};

describe('pictures of the docs, rendered from the example scene files', () => {
  for (const [name, file] of Object.entries(pictures)) {
    test(`docs/images/${name}.png is what demos/scenes/${file} renders`, () => {
      const device = createHeadlessDevice(width, height);
      const renderer = new Renderer(device);
      try {
        const { scene, camera } = loadScene(JSON.parse(readFileSync(join(root, 'demos', 'scenes', file), 'utf8')));
        renderer.render(scene, camera!);
        const image = { width, height, data: device.readPixels() };
        const path = join(images, `${name}.png`);
        if (updatingGoldens()) {
          mkdirSync(images, { recursive: true });
          writePng(path, image);
          return;
        }
        assert.ok(existsSync(path), `${path} is missing; run the test with UPDATE_GOLDEN=1`);
        compareImages(image, readPng(path), {
          name: `docs/images/${name}`,
          threshold: 0.1,
          maxMismatchFraction: 0.002,
          maxRmse: 2,
        });
      } finally {
        renderer.dispose();
        device.dispose();
      }
    });
  }

  test('README.md and the guides show their pictures, and every picture they link exists', () => {
    for (const [page, names] of Object.entries(pages)) {
      const text = readFileSync(join(root, page), 'utf8');
      for (const name of names) assert.match(text, new RegExp(`images/${name}\\.png`), `${page} shows ${name}`);
      for (const [, link] of text.matchAll(/(?:\]\(|src=")([^)"]*images\/[^)"]+\.png)/g)) {
        const target = join(root, page.includes('/') ? 'docs' : '.', link!);
        assert.ok(existsSync(target), `${page} links ${link}, which exists`);
      }
    }
  });
});
