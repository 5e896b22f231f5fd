/**
 * docs/extending.md's example, run as written against the built package: a technique
 * of one's own joins the frame's plan, and the image is the one without it.
 */
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { Renderer } from '../src/renderer.js';
import { PerspectiveCamera } from '../src/scene/camera.js';
import { box } from '../src/scene/generators.js';
import { AmbientLight, DirectionalLight } from '../src/scene/light.js';
import { Scene } from '../src/scene/scene.js';
import { Shape } from '../src/scene/shape.js';
import { compareImages, outputDir, readPng } from './helpers/image-compare.js';

const root = join(import.meta.dirname, '..');
const device = createHeadlessDevice(128, 128);
after(() => device.dispose());

test("the extending guide's technique runs from effectgraph/extend, adds its pass, and leaves the image as it was", () => {
  const guide = readFileSync(join(root, 'docs', 'extending.md'), 'utf8');
  const match = /<!-- extending-example[^>]*-->\s*```js\n([\s\S]*?)```/.exec(guide);
  assert.ok(match, 'docs/extending.md has a marked example');
  // Inside the package, `effectgraph/extend` resolves to the build by package self-reference, as for a user.
  const dir = join(outputDir, 'extending-guide');
  mkdirSync(dir, { recursive: true });
  writeFileSync(join(dir, 'example.mjs'), match[1]!);
  const run = spawnSync(process.execPath, ['example.mjs'], { cwd: dir, encoding: 'utf8' });
  assert.equal(run.status, 0, `the example failed:\n${run.stderr}`);
  console.log(
    run.stdout
      .split('\n')
      .filter((l) => /^\d+\./.test(l))
      .join('\n'),
  );
  assert.match(run.stdout, /own-light \[single-light\] by OwnLightPass/);
  assert.match(run.stdout, /main \[full-shading\] by MainTechnique/);
  const sun = new DirectionalLight({ direction: [-1, -2, -1] });
  const scene = new Scene([
    new AmbientLight({ intensity: 0.1 }),
    sun,
    new Shape(box(), { material: { diffuse: [0.9, 0.2, 0.2] } }),
  ]);
  new Renderer(device).render(scene, new PerspectiveCamera({ position: [2, 2, 3], target: [0, 0, 0] }));
  // The light added in a pass of its own rounds once more than in the main pass: a level at most.
  compareImages(
    readPng(join(dir, 'out.png')),
    { width: 128, height: 128, data: device.readPixels() },
    {
      name: 'extending-guide',
      threshold: 0.02,
      maxMismatchFraction: 0.01,
      maxRmse: 1,
    },
  );
});
