/**
 * The glTF importer's entry point as a user gets it (the package is built before the
 * tests run): `effectgraph/gltf` resolves under Node to the build that decodes PNG, and
 * the main entry's module graph never reaches @gltf-transform/core, so applications that
 * do not import glTF do not bundle the reader.
 */
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

const dist = join(dirname(fileURLToPath(import.meta.url)), '..', 'dist');

/** Every module reachable from `entry` by relative imports, and the bare packages they import. */
function moduleGraph(entry: string): { files: Set<string>; packages: Set<string> } {
  const files = new Set<string>(),
    packages = new Set<string>();
  const pending = [entry];
  while (pending.length > 0) {
    const file = pending.pop()!;
    if (files.has(file)) continue;
    files.add(file);
    for (const m of readFileSync(file, 'utf8').matchAll(
      /(?:^|\n)\s*(?:import|export)[^'"]*?from\s*['"]([^'"]+)['"]|import\(\s*['"]([^'"]+)['"]\s*\)/g,
    )) {
      const spec = m[1] ?? m[2]!;
      if (spec.startsWith('.')) pending.push(resolve(dirname(file), spec));
      else packages.add(spec);
    }
  }
  return { files, packages };
}

test('effectgraph/gltf resolves to the Node build; the main entries never load @gltf-transform/core', async () => {
  assert.ok(existsSync(join(dist, 'gltf.js')), 'dist/gltf.js is missing: build first (scripts/run-tests.mjs does)');
  const specifier = 'effectgraph/gltf';
  const entry = (await import(specifier)) as { loadGLTF?: unknown; decodePngImage?: unknown };
  assert.equal(typeof entry.loadGLTF, 'function');
  assert.equal(typeof entry.decodePngImage, 'function', 'under Node the "node" export condition gives the pngjs build');
  for (const main of ['index.js', 'node.js']) {
    const { files, packages } = moduleGraph(join(dist, main));
    console.log(`dist/${main}: ${files.size} modules, packages ${[...packages].sort().join(', ')}`);
    assert.ok(!packages.has('@gltf-transform/core'), `dist/${main} reaches @gltf-transform/core`);
  }
  const gltf = moduleGraph(join(dist, 'gltf.js'));
  assert.ok(
    gltf.packages.has('@gltf-transform/core') && !gltf.packages.has('pngjs'),
    'the browser build of the entry reads with gltf-transform and does not pull pngjs',
  );
});
