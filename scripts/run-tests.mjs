#!/usr/bin/env node
// Builds the library (the CLI and README tests run dist/ as a user would), then runs
// every test file with node's test runner, under Xvfb when no X display is present
// (headless-gl needs one). `--update-golden` rewrites the golden images.
import { spawnSync } from 'node:child_process';
import { readdirSync, rmSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const env = { ...process.env };
if (args.includes('--update-golden')) env.UPDATE_GOLDEN = '1';
const only = args.filter((a) => !a.startsWith('--'));
const files =
  only.length > 0
    ? only
    : readdirSync(join(root, 'test'))
        .filter((f) => f.endsWith('.test.ts'))
        .sort()
        .map((f) => join('test', f));

// A clean build: files of moved or deleted sources must not linger in dist and be packed or bundled.
rmSync(join(root, 'dist'), { recursive: true, force: true });
const build = spawnSync(
  process.execPath,
  [join(root, 'node_modules', 'typescript', 'bin', 'tsc'), '-p', 'tsconfig.json'],
  { cwd: root, stdio: 'inherit' },
);
if (build.status !== 0) process.exit(build.status ?? 1);
const bundle = spawnSync(process.execPath, [join(root, 'scripts', 'bundle.mjs')], { cwd: root, stdio: 'inherit' });
if (bundle.status !== 0) process.exit(bundle.status ?? 1);

const nodeArgs = ['--import', 'tsx', '--test', '--test-concurrency=2', ...files];
const [cmd, cmdArgs] = env.DISPLAY
  ? [process.execPath, nodeArgs]
  : ['xvfb-run', ['-a', '-s', '-ac -screen 0 1280x1024x24', process.execPath, ...nodeArgs]];
const result = spawnSync(cmd, cmdArgs, { cwd: root, env, stdio: 'inherit' });
if (result.error) throw result.error;
process.exit(result.status ?? 1);
