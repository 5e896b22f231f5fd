import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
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
});
