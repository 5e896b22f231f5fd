#!/usr/bin/env node
// Bundles every demos/<name>/main.ts (the test harness included) to demos/dist/<name>.js
// with esbuild, so the static server can serve the demos without a dev server.
import { existsSync, readdirSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as esbuild from 'esbuild';
import { writeSampleGLB } from './sample-gltf.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const demosDir = join(root, 'demos');
const outdir = join(demosDir, 'dist');

// Every folder with a main.ts is an entry (test-harness is one of them); shared/ and
// dist/ hold none.
const entryPoints = readdirSync(demosDir, { withFileTypes: true })
  .filter((d) => d.isDirectory() && existsSync(join(demosDir, d.name, 'main.ts')))
  .map((d) => ({ in: join(demosDir, d.name, 'main.ts'), out: d.name }))
  .sort((a, b) => a.out.localeCompare(b.out));

if (entryPoints.length === 0) {
  console.error('[build-demos] no demos/<name>/main.ts found');
  process.exit(1);
}

const started = performance.now();
try {
  const result = await esbuild.build({
    entryPoints,
    outdir,
    bundle: true,
    format: 'esm',
    platform: 'browser',
    target: 'es2022',
    sourcemap: true,
    minify: false,
    metafile: true,
    // @gltf-transform/core's NodeIO (unused in the browser) imports these dynamically.
    external: ['node:fs', 'node:path'],
    logLevel: 'warning',
  });
  const ms = Math.round(performance.now() - started);
  for (const [file, info] of Object.entries(result.metafile.outputs)) {
    if (file.endsWith('.map')) continue;
    console.log(`[build-demos] ${relative(root, join(root, file))}  ${(info.bytes / 1024).toFixed(1)} KiB`);
  }
  console.log(`[build-demos] built ${entryPoints.length} bundle(s) in ${ms} ms`);
} catch {
  // esbuild has already printed the errors with file and line.
  console.error('[build-demos] failed');
  process.exit(1);
}

// The glTF page's sample model, made from the bunny package (no binary in the repository).
const sampleGLB = join(outdir, 'models', 'bunny.glb');
console.log(`[build-demos] ${relative(root, sampleGLB)}  ${((await writeSampleGLB(sampleGLB)) / 1024).toFixed(1)} KiB`);
