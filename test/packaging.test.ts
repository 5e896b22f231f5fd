import assert from 'node:assert/strict';
import { spawnSync, type SpawnSyncReturns } from 'node:child_process';
import {
  existsSync,
  mkdirSync,
  mkdtempSync,
  readFileSync,
  realpathSync,
  rmSync,
  symlinkSync,
  writeFileSync,
} from 'node:fs';
import { builtinModules } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { after, before, describe, test, type TestContext } from 'node:test';
import { build } from 'esbuild';
import { expectMatchesGolden, readPng } from './helpers/image-compare.js';

// The newcomer's path: `npm pack` the built package, install the tarball into an empty
// project from the registry as a user would, and use it from Node, a bundler and
// TypeScript there. The optional peer `gl` (headless-gl, built from source in about
// 20 s with a patch of ours) is not installed: the repository's built copy is linked
// into the fresh project instead.

const root = join(import.meta.dirname, '..');
/** The one-file ES module for CDN use (scripts/bundle.mjs). */
const BUNDLE = 'dist/effectgraph.bundle.js';
const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';
const tsc = join(root, 'node_modules', 'typescript', 'bin', 'tsc');
const work = mkdtempSync(join(tmpdir(), 'effectgraph-pack-'));
const project = join(work, 'project');
after(() => rmSync(work, { recursive: true, force: true }));

function run(command: string, args: readonly string[], cwd: string, timeout = 180_000): SpawnSyncReturns<string> {
  return spawnSync(command, args, {
    cwd,
    encoding: 'utf8',
    timeout,
    env: { ...process.env, npm_config_update_notifier: 'false' },
  });
}

/** The README's marked usage example, exactly as the README shows it. */
function readmeExample(): string {
  const match = /<!-- readme-example[^>]*-->\s*```js\n([\s\S]*?)```/.exec(
    readFileSync(join(root, 'README.md'), 'utf8'),
  );
  assert.ok(match, 'README.md has a marked usage example');
  return match[1]!;
}

/**
 * The example of docs/csg.md (the standalone CSG library), exactly as the page shows it,
 * with its continuation (shading during the transfer) appended and that block's import
 * moved to the top, as a reader pasting both into one module would.
 */
function csgExample(): string {
  const page = readFileSync(join(root, 'docs', 'csg.md'), 'utf8');
  const match = /<!-- csg-example:[^>]*-->\s*```js\n([\s\S]*?)```/.exec(page);
  const continued = /<!-- csg-example-continued[^>]*-->\s*```js\n([\s\S]*?)```/.exec(page);
  assert.ok(match && continued, 'docs/csg.md has a marked example and its continuation');
  const imports = continued[1]!.match(/^import .*$/gm) ?? [];
  return `${imports.join('\n')}\n${match[1]!}\n${continued[1]!.replace(/^import .*$/gm, '')}`;
}

interface Installed {
  /** Set when the registry cannot be reached: the tests skip with it. */
  readonly unreachable?: string;
}

let installed: Installed = {};
let packedFiles: string[] = [];

describe('the npm package installs into a fresh project and works there', () => {
  before(() => {
    const pack = run(npm, ['pack', '--ignore-scripts', '--json', '--pack-destination', work], root);
    assert.equal(pack.status, 0, `npm pack failed:\n${pack.stderr}`);
    const [info] = JSON.parse(pack.stdout) as {
      filename: string;
      size: number;
      unpackedSize: number;
      entryCount: number;
      files: { path: string }[];
    }[];
    packedFiles = info!.files.map((f) => f.path);
    console.log(
      `tarball ${info!.filename}: ${info!.size} bytes packed, ${info!.unpackedSize} unpacked, ${info!.entryCount} files`,
    );
    mkdirSync(project);
    writeFileSync(
      join(project, 'package.json'),
      JSON.stringify({ name: 'fresh-project', private: true, type: 'module' }, null, 2),
    );
    const started = Date.now();
    const install = run(
      npm,
      ['install', join(work, info!.filename), '--no-audit', '--no-fund', '--prefer-offline'],
      project,
    );
    if (install.status !== 0) {
      const ping = run(npm, ['ping'], project, 30_000);
      if (ping.status !== 0) {
        installed = {
          unreachable: `the npm registry is unreachable (npm ping: ${(ping.stderr || ping.error?.message || '').trim().split('\n').pop()}), so the tarball's dependencies cannot be installed`,
        };
        return;
      }
      assert.fail(`npm install of the tarball failed although the registry answers:\n${install.stderr}`);
    }
    console.log(`npm install of the tarball into an empty project: ${((Date.now() - started) / 1000).toFixed(1)} s`);
    // The optional peer, as built by scripts/setup.mjs, and Node's types for the TypeScript check.
    symlinkSync(realpathSync(join(root, 'node_modules', 'gl')), join(project, 'node_modules', 'gl'), 'dir');
    mkdirSync(join(project, 'node_modules', '@types'), { recursive: true });
    symlinkSync(
      realpathSync(join(root, 'node_modules', '@types', 'node')),
      join(project, 'node_modules', '@types', 'node'),
      'dir',
    );
  });

  const ready = (t: TestContext): boolean => {
    if (installed.unreachable) t.skip(installed.unreachable);
    return !installed.unreachable;
  };

  test('the tarball holds the build, the one-file bundle, the CLI, the scene-file schema, the docs, README and LICENSE, and nothing else', () => {
    const outside = packedFiles.filter(
      (f) =>
        !/^(dist\/.+\.(js|d\.ts)|bin\/effectgraph\.js|schema\/effectgraph-scene\.schema\.json|docs\/.+\.(md|png|svg)|README\.md|LICENSE|package\.json)$/.test(
          f,
        ),
    );
    assert.deepEqual(outside, [], 'no tests, demos, sources or source maps (their sources are not shipped)');
    // Every built file comes from a current source: a stale dist would ship deleted modules.
    const stale = packedFiles.filter(
      (f) =>
        f.startsWith('dist/') &&
        f !== BUNDLE &&
        !existsSync(join(root, 'src', f.slice(5).replace(/\.d\.ts$|\.js$/, '.ts'))),
    );
    assert.deepEqual(stale, [], 'no built file without its source');
    for (const entry of [
      'dist/index.js',
      'dist/index.d.ts',
      'dist/node.js',
      'dist/node.d.ts',
      'dist/cli.js',
      'dist/csg-entry.js',
      'dist/csg-entry.d.ts',
      'bin/effectgraph.js',
      'schema/effectgraph-scene.schema.json',
      BUNDLE,
      'docs/shadows.md',
      'LICENSE',
    ]) {
      assert.ok(packedFiles.includes(entry), `the tarball has ${entry}`);
    }
  });

  test("the one-file bundle imports nothing and exports the main and browser entries' names", async (t) => {
    if (!ready(t)) return;
    const installedBundle = join(project, 'node_modules', 'effectgraph', BUNDLE);
    const text = readFileSync(installedBundle, 'utf8');
    // Minified static imports read `import{…}from"…"`, `import*as…` or `import"…"`; dynamic ones `import(`.
    assert.doesNotMatch(text, /\bimport\s*[{*("']/, 'the bundle imports no other module');
    const names = (entry: string) =>
      run(
        process.execPath,
        [
          '--input-type=module',
          '-e',
          `console.log(JSON.stringify(Object.keys(await import(${JSON.stringify(entry)})).sort()))`,
        ],
        project,
      );
    const bundle = names(pathToFileURL(installedBundle).href);
    const main = names('effectgraph');
    const browser = names('effectgraph/browser');
    for (const r of [bundle, main, browser]) assert.equal(r.status, 0, r.stderr);
    const expected = [...new Set([...JSON.parse(main.stdout), ...JSON.parse(browser.stdout)])].sort();
    assert.deepEqual(JSON.parse(bundle.stdout), expected);
    console.log(`${BUNDLE}: ${(text.length / 1024).toFixed(0)} kB, ${expected.length} exports`);
  });

  test('installing the package without picking installs no three.js: three and three-mesh-bvh are optional peers', (t) => {
    const manifest = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')) as {
      dependencies: Record<string, string>;
      peerDependencies: Record<string, string>;
      peerDependenciesMeta: Record<string, { optional?: boolean }>;
    };
    for (const name of ['three', 'three-mesh-bvh']) {
      assert.equal(manifest.dependencies[name], undefined, `${name} is not a dependency`);
      assert.ok(manifest.peerDependencies[name], `${name} is a peer dependency`);
      assert.equal(manifest.peerDependenciesMeta[name]?.optional, true, `${name} is optional`);
    }
    if (!ready(t)) return;
    const tree = run(npm, ['ls', '--all', '--json'], project, 60_000);
    type Node = { version?: string; missing?: boolean; dependencies?: Record<string, Node> };
    const names: string[] = [];
    const walk = (deps: Record<string, Node> | undefined): void => {
      for (const [name, dep] of Object.entries(deps ?? {})) {
        if (name === 'gl') continue;
        if (dep.version && !dep.missing) names.push(name);
        walk(dep.dependencies);
      }
    };
    // `gl` is the repository's build linked in by this test (with its own dev tree), not installed from the tarball.
    const {
      gl: _linked,
      '@types/node': _types,
      ...installedDeps
    } = (JSON.parse(tree.stdout) as { dependencies?: Record<string, Node> }).dependencies ?? {};
    walk(installedDeps);
    console.log(`installed from the tarball: ${names.length} packages (${[...new Set(names)].sort().join(', ')})`);
    assert.ok(names.includes('effectgraph') && names.includes('gl-matrix'), 'the tree lists the package and its deps');
    for (const name of ['three', 'three-mesh-bvh'])
      assert.ok(!existsSync(join(project, 'node_modules', name)) && !names.includes(name), `${name} is not installed`);
    // The picking entry says what is missing when used without its peers.
    const picking = run(
      process.execPath,
      ['--input-type=module', '-e', 'await import("effectgraph/picking")'],
      project,
    );
    assert.notEqual(picking.status, 0);
    assert.match(picking.stderr, /Cannot find package 'three/);
  });

  test('Node: the README example, unchanged, renders its golden image from the installed package', (t) => {
    if (!ready(t)) return;
    writeFileSync(join(project, 'example.mjs'), readmeExample());
    const example = run(process.execPath, ['example.mjs'], project, 60_000);
    assert.equal(example.status, 0, `the README example failed in the fresh project:\n${example.stderr}`);
    const resolved = run(
      process.execPath,
      ['-e', 'console.log(import.meta.resolve("effectgraph/node"))', '--input-type=module'],
      project,
    );
    assert.match(
      resolved.stdout,
      /node_modules\/effectgraph\/dist\/node\.js/,
      'the example used the installed package',
    );
    expectMatchesGolden(readPng(join(project, 'out.png')), 'readme-example', {
      threshold: 0.1,
      maxMismatchFraction: 0.001,
      maxRmse: 1.5,
    });
  });

  test("effectgraph/csg: docs/csg.md's example, unchanged, cuts a notch into a cube from the installed package", (t) => {
    if (!ready(t)) return;
    writeFileSync(join(project, 'csg-example.mjs'), csgExample());
    const example = run(process.execPath, ['csg-example.mjs'], project, 60_000);
    assert.equal(example.status, 0, `the CSG example failed in the fresh project:\n${example.stderr}`);
    const resolved = run(
      process.execPath,
      ['-e', 'console.log(import.meta.resolve("effectgraph/csg"))', '--input-type=module'],
      project,
    );
    assert.match(
      resolved.stdout,
      /node_modules\/effectgraph\/dist\/csg-entry\.js/,
      'the example used the installed package',
    );
    // Head-on: the cube's front face (grey) frames the notch, whose floor is the cut-out cube's back face (red).
    const image = readPng(join(project, 'csg.png'));
    const counts = { grey: 0, red: 0, background: 0, other: 0 };
    for (let i = 0; i < image.data.length; i += 4) {
      const [r, g, b] = [image.data[i]!, image.data[i + 1]!, image.data[i + 2]!];
      if (r === 0 && g === 0 && b === 0) counts.background++;
      else if (Math.abs(r - 179) <= 1 && Math.abs(g - 179) <= 1 && Math.abs(b - 179) <= 1) counts.grey++;
      else if (Math.abs(r - 230) <= 1 && Math.abs(g - 51) <= 1 && Math.abs(b - 26) <= 1) counts.red++;
      else counts.other++;
    }
    const centre = ((image.height / 2) * image.width + image.width / 2) * 4;
    console.log(
      `CSG example (${example.stdout.trim()}): ${image.width}², grey ${counts.grey}, red ${counts.red}, background ${counts.background}, other ${counts.other} px`,
    );
    assert.deepEqual([...image.data.subarray(centre, centre + 3)], [230, 51, 26], 'the notch shows in the middle');
    assert.equal(counts.other, 0, 'flat colours only: nothing but the two faces and the background');
    // The front face is 2 × 2 at distance 4 (45° view: ~0.6 of the width), the notch half of it.
    assert.ok(
      counts.red > 0.2 * counts.grey && counts.red < 0.6 * counts.grey,
      'the notch is a hole in the front face',
    );
    assert.ok(counts.background > counts.grey, 'the cube does not fill the image');
  });

  test('CLI: npx effectgraph renders a scene file in the fresh project', (t) => {
    if (!ready(t)) return;
    const scene = join(root, 'demos', 'scenes', 'basic.json');
    const cli = run(
      npm,
      ['exec', '--offline', '--', 'effectgraph', 'render', scene, '-o', 'cli.png', '--size', '64x48'],
      project,
      60_000,
    );
    assert.equal(cli.status, 0, `effectgraph render failed:\n${cli.stderr}`);
    const image = readPng(join(project, 'cli.png'));
    let lit = 0;
    for (let i = 0; i < image.data.length; i += 4)
      if (image.data[i]! + image.data[i + 1]! + image.data[i + 2]! > 120) lit++;
    console.log(`CLI: ${image.width}x${image.height} image, ${lit} pixels brighter than 40/255 on average`);
    assert.deepEqual([image.width, image.height], [64, 48]);
    assert.ok(lit > 300, 'the scene is drawn, not just the background');
  });

  test('bundler: esbuild bundles a browser entry importing effectgraph from the installed package, with no Node built-in', async (t) => {
    if (!ready(t)) return;
    writeFileSync(
      join(project, 'browser.js'),
      `
import { AmbientLight, DirectionalLight, PerspectiveCamera, Renderer, Scene, Shape, box, createBrowserDevice } from 'effectgraph';
const device = createBrowserDevice(document.querySelector('canvas'));
new Renderer(device).render(new Scene([new AmbientLight({ intensity: 0.1 }), new DirectionalLight({ direction: [-1, -2, -1] }), new Shape(box())]),
  new PerspectiveCamera({ position: [2, 2, 5], target: [0, 0, 0] }));
`,
    );
    const result = await build({
      entryPoints: [join(project, 'browser.js')],
      absWorkingDir: project,
      bundle: true,
      minify: true,
      format: 'esm',
      platform: 'browser',
      write: false,
      metafile: true,
      logLevel: 'silent',
    });
    const inputs = Object.keys(result.metafile.inputs);
    const bytes = result.outputFiles[0]!.contents.length;
    console.log(
      `browser bundle from the installed package: ${bytes} bytes, ${inputs.length} inputs, ${result.warnings.length} warnings`,
    );
    assert.deepEqual(result.errors, []);
    assert.ok(
      inputs.some((f) => f.startsWith('node_modules/effectgraph/dist/')),
      'the bundle is made from the installed package',
    );
    const builtins = new Set([...builtinModules, ...builtinModules.map((m) => `node:${m}`)]);
    const nodeOnly = inputs.filter(
      (f) => builtins.has(f) || /node_modules\/(gl|pngjs|@gltf-transform\/[^/]+|draco3d|meshoptimizer)\//.test(f),
    );
    assert.deepEqual(
      nodeOnly,
      [],
      'no Node built-in, headless-gl, PNG encoder, glTF reader or mesh decoder in a browser bundle of the main entry',
    );
    const imports = Object.values(result.metafile.outputs)[0]!.imports.map((i) => i.path);
    assert.deepEqual(imports, [], 'the bundle imports nothing at run time');
  });

  test('effectgraph/gltf without the optional decoders installed: a plain GLB imports, a Draco file is refused naming draco3d', (t) => {
    if (!ready(t)) return;
    for (const pkg of ['draco3d', 'meshoptimizer'])
      assert.ok(!existsSync(join(project, 'node_modules', pkg)), `${pkg}, an optional peer, is not installed`);
    const samples = '/usr/share/assimp/models/glTF2';
    writeFileSync(
      join(project, 'compressed.js'),
      `
import { readFileSync } from 'node:fs';
import { loadGLTF } from 'effectgraph/gltf';
const plain = await loadGLTF(readFileSync('${samples}/2CylinderEngine-glTF-Binary/2CylinderEngine.glb'));
console.log('plain: ' + plain.shapes.length + ' shapes');
try {
  await loadGLTF(readFileSync('${samples}/draco/2CylinderEngine.gltf'), {
    resources: { '2CylinderEngine.bin': readFileSync('${samples}/draco/2CylinderEngine.bin') },
  });
  console.log('draco: imported');
} catch (error) {
  console.log('draco: ' + error.name + ': ' + error.message);
}
`,
    );
    const result = run(process.execPath, ['compressed.js'], project);
    console.log(result.stdout.trim());
    assert.equal(result.status, 0, result.stderr);
    assert.match(result.stdout, /^plain: 115 shapes$/m);
    assert.match(
      result.stdout,
      /^draco: GLTFImportError: extension "KHR_draco_mesh_compression": the file is compressed with it and its decoder could not be loaded .*install the npm package "draco3d"/m,
    );
  });

  test("types: tsc checks code using the public API against the package's .d.ts, and rejects wrong use", (t) => {
    if (!ready(t)) return;
    const compilerOptions = {
      target: 'ES2022',
      module: 'NodeNext',
      moduleResolution: 'NodeNext',
      strict: true,
      noEmit: true,
      skipLibCheck: false,
      lib: ['ES2022', 'DOM'],
    };
    writeFileSync(
      join(project, 'browser.ts'),
      `
import { CoreRenderer, DirectionalLight, MissingEffectModuleError, PerspectiveCamera, Renderer, Scene, Shape, box, createBrowserDevice, csgEffects, shadowEffects, type RenderStats } from 'effectgraph';
const device = createBrowserDevice(document.createElement('canvas'));
const core = new CoreRenderer(device, { effects: [shadowEffects, csgEffects] });
core.render(new Scene([new DirectionalLight({ direction: [0, -1, 0] }), new Shape(box())]), new PerspectiveCamera({ position: [0, 0, 5], target: [0, 0, 0] }));
const stats: RenderStats = core.stats;
export const passes: number = stats.passes;
export const full = new Renderer(device, { mergeShadowLookups: false });
export const refused = (e: unknown): boolean => e instanceof MissingEffectModuleError;
`,
    );
    writeFileSync(
      join(project, 'csg.ts'),
      `
import { CSGError, renderCSG, shadeCSG, type CSGReport, type Primitive } from 'effectgraph/csg';
const gl = document.createElement('canvas').getContext('webgl2')!;
const cube: Primitive = { operation: 'subtraction', convexity: 1, bounds: { min: [-1, -1, -1], max: [1, 1, 1] }, transform: new Float32Array(16), draw: (g) => g.drawArrays(g.TRIANGLES, 0, 36) };
const report: CSGReport = renderCSG(gl, [cube], { algorithm: 'scs', depthComplexity: 'stencil' });
shadeCSG(gl, () => {});
export const draws: number = report.draws;
export const refused = (e: unknown): boolean => e instanceof CSGError;
`,
    );
    writeFileSync(
      join(project, 'headless.ts'),
      `
import { writeFileSync } from 'node:fs';
import { Renderer, Scene, PerspectiveCamera, createHeadlessDevice, encodePng } from 'effectgraph/node';
const device = createHeadlessDevice(8, 8);
new Renderer(device).render(new Scene([]), new PerspectiveCamera({ position: [0, 0, 5], target: [0, 0, 0] }));
writeFileSync('tiny.png', encodePng(device.readPixels(), 8, 8));
`,
    );
    writeFileSync(
      join(project, 'wrong.ts'),
      `
import { Renderer, createBrowserDevice } from 'effectgraph';
export const r = new Renderer(createBrowserDevice(document.createElement('canvas')), { depthConvention: 'sideways' });
`,
    );
    const check = (name: string, files: string[], types: string[]) => {
      writeFileSync(
        join(project, `tsconfig.${name}.json`),
        JSON.stringify({ compilerOptions: { ...compilerOptions, types }, files }),
      );
      return run(process.execPath, [tsc, '-p', `tsconfig.${name}.json`], project, 120_000);
    };
    // The browser entry's types need nothing of Node's.
    const browser = check('browser', ['browser.ts', 'csg.ts'], []);
    assert.equal(browser.status, 0, `tsc on browser.ts:\n${browser.stdout}${browser.stderr}`);
    const headless = check('headless', ['headless.ts'], ['node']);
    assert.equal(headless.status, 0, `tsc on headless.ts:\n${headless.stdout}${headless.stderr}`);
    const wrong = check('wrong', ['wrong.ts'], []);
    console.log(`tsc on code using the wrong depth convention: ${wrong.stdout.trim().split('\n')[0]}`);
    assert.notEqual(wrong.status, 0, 'a wrong option is a type error: the types are real, not any');
    assert.match(wrong.stdout, /wrong\.ts.*error TS2322.*"sideways"/);
  });
});
