#!/usr/bin/env node
// Bundles the built main and browser entries, with gl-matrix, into one minified ES
// module, dist/effectgraph.bundle.js, for pages that load the library from a CDN with
// <script type="module"> and no bundler or import map. Run after tsc (it reads dist/).
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as esbuild from 'esbuild';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const result = await esbuild.build({
  stdin: {
    contents: "export * from './dist/index.js';\nexport * from './dist/browser.js';\n",
    resolveDir: root,
    sourcefile: 'effectgraph-bundle-entry.js',
  },
  bundle: true,
  format: 'esm',
  platform: 'browser',
  target: 'es2022',
  minify: true,
  outfile: join(root, 'dist', 'effectgraph.bundle.js'),
  logLevel: 'warning',
});
// esbuild has already printed the errors with file and line.
if (result.errors.length > 0) process.exit(1);
