import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, test } from 'node:test';

const root = join(import.meta.dirname, '..');
const out = mkdtempSync(join(tmpdir(), 'effectgraph-api-'));
after(() => rmSync(out, { recursive: true, force: true }));

test('the API reference builds from TSDoc with every export documented (typedoc, warnings are errors)', () => {
  const config = JSON.parse(readFileSync(join(root, 'typedoc.json'), 'utf8')) as {
    validation?: { notDocumented?: boolean };
    entryPoints?: string[];
  };
  assert.equal(config.validation?.notDocumented, true, 'typedoc.json asks for a comment on every exported symbol');
  assert.deepEqual(
    config.entryPoints,
    [
      'src/index.ts',
      'src/node.ts',
      'src/extend.ts',
      'src/builder.ts',
      'src/csg-entry.ts',
      'src/browser.ts',
      'src/picking.ts',
      'src/gltf.ts',
    ],
    'every entry point of the package is documented',
  );
  const started = Date.now();
  const run = spawnSync(
    process.execPath,
    [join(root, 'node_modules', 'typedoc', 'bin', 'typedoc'), '--treatWarningsAsErrors', '--out', out],
    { cwd: root, encoding: 'utf8', timeout: patient(300_000) },
  );
  // biome-ignore lint/suspicious/noControlCharactersInRegex: strips typedoc's colour escapes
  const log = `${run.stdout}${run.stderr}`.replace(/\x1b\[[0-9;]*m/g, '');
  const warnings = log.split('\n').filter((l) => /\[(warning|error)\]/.test(l));
  console.log(
    `typedoc: exit ${run.status} in ${((Date.now() - started) / 1000).toFixed(1)} s, ${warnings.length} warnings or errors${warnings.length ? `:\n${warnings.slice(0, 20).join('\n')}` : ''}`,
  );
  assert.deepEqual(warnings, []);
  assert.equal(run.status, 0);
  const classes = readdirSync(join(out, 'classes'));
  console.log(
    `API reference: ${classes.length} class pages, ${readdirSync(join(out, 'interfaces')).length} interface pages`,
  );
  for (const page of [
    'index.Renderer.html',
    'index.CoreRenderer.html',
    'index.Scene.html',
    'index.MissingEffectModuleError.html',
  ]) {
    assert.ok(classes.includes(page), `a page for ${page}`);
  }
  // The TSDoc text itself is on the page, not just the signature.
  assert.match(readFileSync(join(out, 'classes', 'index.CoreRenderer.html'), 'utf8'), /effect\s+modules it is given/);
  assert.ok(existsSync(join(out, 'modules', 'node.html')), 'the effectgraph/node entry has its page');
  assert.ok(existsSync(join(out, 'modules', 'csg.html')), 'the effectgraph/csg entry has its page');
  assert.ok(classes.includes('csg.CSGError.html'), "the CSG library's error class has its page");
  assert.ok(existsSync(join(out, 'functions', 'csg.renderCSG.html')), 'renderCSG has its page');
  assert.ok(
    existsSync(join(out, 'classes', 'browser.OrbitControls.html')),
    'the effectgraph/browser entry has its pages',
  );
  assert.ok(existsSync(join(out, 'functions', 'gltf.loadGLTF.html')), 'the effectgraph/gltf entry has its pages');
});
