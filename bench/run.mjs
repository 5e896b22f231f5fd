#!/usr/bin/env node
// Starts the benchmark (bench/main.ts, through tsx) under Xvfb when no X display is
// present, as scripts/run-tests.mjs does for the tests: headless-gl needs one.
// Flags pass through: --quick, --scene NAME, --backend node|chromium, --csg, --csg-exact (--csg-setting LABEL, --opencsg-peer PROGRAM, --peer-rounds N, --peer-head-to-head N, --opencsg-peer-setting LABEL), --shadows, --skinning, --pbr, --mirrors, --transparency, --global, --combo, --culling, --profile, --cpu-profile, --skip-knobs.
import { spawnSync } from 'node:child_process';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const nodeArgs = ['--import', 'tsx', join('bench', 'main.ts'), ...process.argv.slice(2)];
const [cmd, cmdArgs] = process.env.DISPLAY
  ? [process.execPath, nodeArgs]
  : ['xvfb-run', ['-a', '-s', '-ac -screen 0 1280x1024x24', process.execPath, ...nodeArgs]];
const result = spawnSync(cmd, cmdArgs, { cwd: root, stdio: 'inherit' });
if (result.error) throw result.error;
process.exit(result.status ?? 1);
