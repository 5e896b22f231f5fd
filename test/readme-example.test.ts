import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { test } from 'node:test';
import { expectMatchesGolden, outputDir, readPng } from './helpers/image-compare.js';

const root = join(import.meta.dirname, '..');

test('the README usage example runs and draws the scene it describes', () => {
  const readme = readFileSync(join(root, 'README.md'), 'utf8');
  const match = /<!-- readme-example[^>]*-->\s*```js\n([\s\S]*?)```/.exec(readme);
  assert.ok(match, 'README.md has a marked usage example');
  const code = match[1]!;
  assert.ok(code.trim().split('\n').length <= 16, 'the example stays short');
  // Inside the package the example's `effectgraph/node` import resolves to the build
  // by package self-reference, exactly as it does for a user who installed it.
  const dir = join(outputDir, 'readme-example');
  mkdirSync(dir, { recursive: true });
  writeFileSync(join(dir, 'example.mjs'), code);
  const run = spawnSync(process.execPath, ['example.mjs'], { cwd: dir, encoding: 'utf8' });
  assert.equal(run.status, 0, `the example failed:\n${run.stderr}`);
  const image = readPng(join(dir, 'out.png'));
  expectMatchesGolden(image, 'readme-example', { threshold: 0.1, maxMismatchFraction: 0.001, maxRmse: 1.5 });
});
