import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, readFileSync, symlinkSync, unlinkSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { AnimationPlayer } from '../src/scene/animation-player.js';
import { loadScene } from '../src/scene/scene-file.js';
import { Renderer } from '../src/renderer.js';
import { compareImages, expectMatchesGolden, outputDir, readPng } from './helpers/image-compare.js';

const root = join(import.meta.dirname, '..');
const cli = join(root, 'bin', 'effectgraph.js');
const sceneFile = join(root, 'demos', 'scenes', 'basic.json');

function runCli(...args: string[]) {
  return spawnSync(process.execPath, [cli, ...args], { cwd: root, encoding: 'utf8' });
}

describe('effectgraph render (CLI)', () => {
  test('renders a scene file to a PNG that matches the reviewed golden image and the library', () => {
    mkdirSync(outputDir, { recursive: true });
    const out = join(outputDir, 'cli-basic.png');
    const run = runCli('render', sceneFile, '-o', out, '--size', '320x240');
    assert.equal(run.status, 0, run.stderr);
    // Drawn straight into the canvas: the main pass only, no copy of a frame target.
    assert.match(run.stdout, /wrote .*cli-basic\.png \(320x240, 1 passes, 6 draw calls\)/);
    const image = readPng(out);
    assert.equal(image.width, 320);
    assert.equal(image.height, 240);
    expectMatchesGolden(image, 'basic-scene', { threshold: 0.1, maxMismatchFraction: 0.001, maxRmse: 1.5 });

    // The CLI is a thin shell: the library renders the same pixels in-process.
    const device = createHeadlessDevice(320, 240);
    const { scene, camera } = loadScene(JSON.parse(readFileSync(sceneFile, 'utf8')));
    const renderer = new Renderer(device);
    renderer.render(scene, camera!);
    compareImages({ width: 320, height: 240, data: device.readPixels() }, image, {
      name: 'cli-vs-library',
      threshold: 0,
      includeAA: true,
      maxRmse: 0,
    });
    renderer.dispose();
    device.dispose();
  });

  test('reports a scene file error with its JSON path and exit code 1', () => {
    const bad = join(outputDir, 'bad-scene.json');
    mkdirSync(outputDir, { recursive: true });
    const json = { children: [{ type: 'shape', geometry: { type: 'box' }, material: { alpha: 'x' } }] };
    writeFileSync(bad, JSON.stringify(json));
    const run = runCli('render', bad, '-o', join(outputDir, 'never.png'));
    assert.equal(run.status, 1);
    assert.match(run.stderr, /scene\.children\[0\]\.material\.alpha: expected number in \[0,1\], got "x"/);
  });

  test('rejects bad usage with exit code 2 and the usage text', () => {
    const run = runCli('render', sceneFile, '--size', 'big');
    assert.equal(run.status, 2);
    assert.match(run.stderr, /--size expects WxH/);
    assert.match(run.stderr, /usage: effectgraph render/);
  });

  for (const flag of ['--help', '-h']) {
    test(`${flag} prints the usage on stdout and exits 0`, () => {
      const run = runCli(flag);
      assert.equal(run.status, 0, run.stderr);
      assert.match(run.stdout, /^usage: effectgraph render <scene\.json>/);
      assert.match(run.stdout, /--version/);
      assert.equal(run.stderr, '');
    });
  }

  test('--version prints the package version and exits 0', () => {
    const { version } = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')) as { version: string };
    const run = runCli('--version');
    assert.equal(run.status, 0, run.stderr);
    assert.equal(run.stdout.trim(), version);
  });

  test('refuses -o naming the scene file (also through a symlink) with exit code 2 and leaves it untouched', () => {
    mkdirSync(outputDir, { recursive: true });
    const input = join(outputDir, 'cli-own-output.json');
    copyFileSync(sceneFile, input);
    const before = readFileSync(input, 'utf8');
    const link = join(outputDir, 'cli-own-output-link.json');
    try {
      unlinkSync(link);
    } catch {
      // No link left from an earlier run.
    }
    symlinkSync(input, link);
    for (const output of [input, link]) {
      const run = runCli('render', input, '-o', output);
      assert.equal(run.status, 2, run.stderr);
      assert.match(run.stderr, /is the scene file itself; choose another output file/);
      assert.equal(readFileSync(input, 'utf8'), before);
    }
  });

  test("--time poses the file's animations before rendering, as an AnimationPlayer does in the library", () => {
    mkdirSync(outputDir, { recursive: true });
    const file = join(outputDir, 'cli-animated.json');
    // A box sliding 1.5 to the right over 2 s, turning a quarter turn on the way.
    const json = {
      camera: { type: 'perspective', position: [0, 1, 5], target: [0, 0, 0] },
      children: [
        { type: 'directional-light', direction: [-0.3, -1, -0.5] },
        { type: 'transform', id: 'mover' },
        { type: 'shape', geometry: { type: 'box' }, material: { diffuse: [0.9, 0.5, 0.2] } },
      ],
      animations: [
        {
          name: 'slide',
          channels: [
            { target: 'mover', path: 'translation', sampler: { times: [0, 2], values: [-1, 0, 0, 0.5, 0, 0] } },
            {
              target: 'mover',
              path: 'rotation',
              sampler: { times: [0, 2], values: [0, 0, 0, 1, 0, Math.SQRT1_2, 0, Math.SQRT1_2] },
            },
          ],
        },
      ],
    };
    writeFileSync(file, JSON.stringify(json));
    const images = ['0', '1.3'].map((time) => {
      const out = join(outputDir, `cli-animated-${time}.png`);
      const run = runCli('render', file, '-o', out, '--size', '96x96', '--time', time);
      assert.equal(run.status, 0, run.stderr);
      return readPng(out);
    });
    let moved = 0;
    for (let i = 0; i < images[0]!.data.length; i += 4) if (images[0]!.data[i] !== images[1]!.data[i]) moved++;
    console.log(`--time 0 and --time 1.3: ${moved} of ${96 * 96} pixels differ`);
    assert.ok(moved > 200, 'the box moved');
    const device = createHeadlessDevice(96, 96);
    const renderer = new Renderer(device);
    try {
      const { scene, camera, clips } = loadScene(json);
      const player = new AnimationPlayer();
      player.action(clips[0]!).play();
      player.time = 1.3;
      renderer.render(scene, camera!);
      compareImages({ width: 96, height: 96, data: device.readPixels() }, images[1]!, {
        name: 'cli-animated-vs-library',
        threshold: 0,
        includeAA: true,
        maxRmse: 0,
      });
    } finally {
      renderer.dispose();
      device.dispose();
    }
    const bad = runCli('render', file, '--time', 'soon');
    assert.equal(bad.status, 2);
    assert.match(bad.stderr, /--time expects seconds/);
  });

  test('renders the example scene file with effects: shadow map, planar mirror and silhouette, as the library does', () => {
    mkdirSync(outputDir, { recursive: true });
    const file = join(root, 'demos', 'scenes', 'effects.json');
    const out = join(outputDir, 'cli-effects.png');
    const run = runCli('render', file, '-o', out, '--size', '240x160');
    assert.equal(run.status, 0, run.stderr);
    const image = readPng(out);
    const device = createHeadlessDevice(240, 160);
    const renderer = new Renderer(device);
    try {
      const { scene, camera } = loadScene(JSON.parse(readFileSync(file, 'utf8')));
      renderer.render(scene, camera!);
      const plan = renderer.explain();
      console.log(`effects.json: ${run.stdout.trim()}`);
      for (const technique of ['ShadowMapTechnique', 'StencilMirrorTechnique', 'SilhouetteTechnique'])
        assert.match(plan, new RegExp(technique), `the scene file declares what ${technique} draws`);
      compareImages({ width: 240, height: 160, data: device.readPixels() }, image, {
        name: 'cli-effects-vs-library',
        threshold: 0,
        includeAA: true,
        maxRmse: 0,
      });
    } finally {
      renderer.dispose();
      device.dispose();
    }
  });
});
