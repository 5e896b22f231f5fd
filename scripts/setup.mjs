#!/usr/bin/env node
// Installs what `npm start` and `npm test` need on a fresh Debian machine, and does
// nothing when everything is present: apt packages (root only; otherwise prints the
// command), npm dependencies, and headless-gl 9.0.0-rc.10 built from source with the
// MRT fix (its drawBuffers enum override lacks a default return, ../shared/platform.md).
import { execFileSync, spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, writeFileSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const quiet = process.argv.includes('--quiet');
const log = (msg) => {
  if (!quiet) console.log(`[setup] ${msg}`);
};

// `npm start` only bundles and serves the gallery: it needs npm packages, not the
// headless-gl build, Xvfb or Chromium, which only the tests and benchmarks use.
const forStart = process.argv.includes('--start');
const aptPackages = forStart
  ? []
  : [
      'build-essential',
      'python3',
      'pkg-config',
      'libxi-dev',
      'libglew-dev',
      'xvfb',
      'xauth',
      'libgl1-mesa-dri',
      'libegl1',
      'libegl-mesa0',
      'chromium',
      // Khronos glTF sample models (AnimatedMorphCube, SimpleSkin, the primitive-mode,
      // texture-transform and Draco samples) that the glTF tests import.
      'assimp-testmodels',
    ];

function missingAptPackages() {
  if (aptPackages.length === 0) return [];
  // biome-ignore lint/suspicious/noTemplateCurlyInString: dpkg-query's own format syntax
  const out = spawnSync('dpkg-query', ['-W', '-f=${Package} ${db:Status-Status}\n', ...aptPackages], {
    encoding: 'utf8',
  });
  const installed = new Set(
    out.stdout
      .split('\n')
      .filter((l) => l.endsWith(' installed'))
      .map((l) => l.split(' ')[0]),
  );
  return aptPackages.filter((p) => !installed.has(p));
}

function run(cmd, args, options = {}) {
  log(`$ ${cmd} ${args.join(' ')}`);
  execFileSync(cmd, args, { stdio: quiet ? 'ignore' : 'inherit', cwd: root, ...options });
}

function ensureAptPackages() {
  const missing = missingAptPackages();
  if (missing.length === 0) return;
  const command = `apt-get update && apt-get install -y ${missing.join(' ')}`;
  if (process.getuid?.() !== 0) {
    console.error(`[setup] missing system packages: ${missing.join(' ')}\n[setup] run as root: ${command}`);
    process.exit(1);
  }
  const env = { ...process.env, DEBIAN_FRONTEND: 'noninteractive' };
  run('apt-get', ['update', '-qq'], { env });
  run('apt-get', ['install', '-y', '-qq', ...missing], { env });
}

// Native addons build against the running Node's own headers: node-gyp would
// otherwise download a header tarball, which a machine without network cannot.
function nodeHeadersDir() {
  const prefix = join(dirname(process.execPath), '..');
  if (existsSync(join(prefix, 'include', 'node', 'node.h'))) return prefix;
  throw new Error(
    `setup: no Node headers at ${join(prefix, 'include', 'node')}; use a Node ${process.version} installation that ships its headers in include/node, as the official packages and tarballs do`,
  );
}

function ensureNpmDependencies() {
  const lock = join(root, 'package-lock.json');
  const installedLock = join(root, 'node_modules', '.package-lock.json');
  const manifest = join(root, 'package.json');
  const fresh =
    existsSync(installedLock) &&
    statSync(installedLock).mtimeMs >= statSync(manifest).mtimeMs &&
    (!existsSync(lock) || statSync(installedLock).mtimeMs >= statSync(lock).mtimeMs);
  if (fresh) return;
  // Scripts are skipped: the only native package is gl, built below with its fix;
  // its own install script would first try a prebuilt download that cannot work here.
  const args = existsSync(lock) ? ['ci', '--ignore-scripts'] : ['install', '--ignore-scripts'];
  run('npm', [...args, '--no-audit', '--no-fund']);
}

const glDir = join(root, 'node_modules', 'gl');
const glSource = join(glDir, 'src', 'native', 'webgl.cc');
const glBinary = join(glDir, 'build', 'Release', 'webgl.node');
const glStamp = join(glDir, 'build', 'effectgraph-build.stamp');

// The override maps BACK/DEPTH/STENCIL and falls off the end for COLOR_ATTACHMENTi,
// so drawBuffers gets garbage. Adding the missing default return fixes MRT.
function patchDrawBuffers(source) {
  const head = 'GLenum OverrideDrawBufferEnum(GLenum buffer) {';
  const start = source.indexOf(head);
  if (start < 0) throw new Error('setup: gl source layout changed; OverrideDrawBufferEnum not found');
  const end = source.indexOf('\n}\n', start);
  const body = source.slice(start, end);
  if (body.includes('return buffer;')) return source;
  return `${source.slice(0, end)}\n  return buffer;${source.slice(end)}`;
}

function ensureHeadlessGl() {
  if (!existsSync(glSource)) throw new Error('setup: node_modules/gl is missing after npm install');
  const patched = patchDrawBuffers(readFileSync(glSource, 'utf8'));
  const hash = createHash('sha256').update(patched).digest('hex');
  if (existsSync(glBinary) && existsSync(glStamp) && readFileSync(glStamp, 'utf8') === hash) return;
  writeFileSync(glSource, patched);
  const nodeGyp = join(root, 'node_modules', 'node-gyp', 'bin', 'node-gyp.js');
  run(process.execPath, [nodeGyp, 'rebuild', `--nodedir=${nodeHeadersDir()}`], { cwd: glDir });
  writeFileSync(glStamp, hash);
}

ensureAptPackages();
ensureNpmDependencies();
if (!forStart) ensureHeadlessGl();
log('ready');
