#!/usr/bin/env node
// Writes the scene file's JSON Schema (schema/effectgraph-scene.schema.json, shipped in
// the package) and its reference page (docs/scene-files.md) from the loader's vocabulary
// in the built library. Run `npx tsc -p tsconfig.json` first;
// test/scene-file-schema.test.ts fails when either file is stale.
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { sceneFileReference } from '../dist/scene/scene-file-reference.js';
import { sceneFileSchema } from '../dist/scene/scene-file-schema.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const schema = sceneFileSchema();
mkdirSync(join(root, 'schema'), { recursive: true });
writeFileSync(join(root, 'schema', 'effectgraph-scene.schema.json'), `${JSON.stringify(schema, null, 2)}\n`);
writeFileSync(join(root, 'docs', 'scene-files.md'), sceneFileReference(schema));
console.log('wrote schema/effectgraph-scene.schema.json and docs/scene-files.md');
