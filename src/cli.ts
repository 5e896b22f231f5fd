/**
 * `effectgraph render scene.json -o out.png --size 512x512`: renders a scene file
 * headlessly with headless-gl, with the image files it names (relative to the file).
 * Without an X display it re-runs itself under xvfb-run.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, realpathSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { createHeadlessDevice } from './gl/headless-context.js';
import { encodePng } from './png.js';
import { AnimationPlayer } from './scene/animation-player.js';
import { PerspectiveCamera } from './scene/camera.js';
import type { LoadedScene } from './scene/scene-file.js';
import { loadSceneFile } from './scene-file-node.js';
import { Renderer } from './renderer.js';

const usage = `usage: effectgraph render <scene.json> [-o out.png] [--size WxH] [--time SECONDS]
       effectgraph --help | --version

Renders a scene file, with the image files it names (relative to it), to a PNG
image with headless-gl.

  -o, --output   PNG file to write (default: out.png); must not be the scene file
  --size         image size in pixels (default: 512x512)
  --time         seconds into the file's animations, all played from 0 and repeating,
                 at which the scene is posed (default: 0)
  -h, --help     print this help and exit
  --version      print the effectgraph version and exit`;

/** The version in the package's own package.json (one level above dist/ and src/). */
function packageVersion(): string {
  const pkg = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8')) as { version: string };
  return pkg.version;
}

/** The canonical path of a file, following symlinks when it exists, so two names for one file compare equal. */
function canonicalPath(file: string): string {
  const absolute = resolve(file);
  return existsSync(absolute) ? realpathSync(absolute) : absolute;
}

interface RenderArgs {
  scene: string;
  output: string;
  width: number;
  height: number;
  time: number;
}

function parseArgs(argv: string[]): RenderArgs {
  const [command, ...rest] = argv;
  if (command !== 'render') throw new UsageError(command ? `unknown command "${command}"` : 'no command given');
  let scene: string | undefined;
  let output = 'out.png';
  let width = 512;
  let height = 512;
  let time = 0;
  for (let i = 0; i < rest.length; i++) {
    const arg = rest[i]!;
    if (arg === '-o' || arg === '--output') {
      output = rest[++i] ?? '';
      if (!output) throw new UsageError(`${arg} needs a file name`);
    } else if (arg === '--size') {
      const m = /^(\d+)x(\d+)$/.exec(rest[++i] ?? '');
      if (!m) throw new UsageError('--size expects WxH, e.g. 512x512');
      width = Number(m[1]);
      height = Number(m[2]);
      if (width < 1 || height < 1 || width > 8192 || height > 8192)
        throw new UsageError('--size must be between 1x1 and 8192x8192');
    } else if (arg === '--time') {
      const value = rest[++i] ?? '';
      time = Number(value);
      if (value.trim() === '' || !Number.isFinite(time)) throw new UsageError('--time expects seconds, e.g. 1.5');
    } else if (arg.startsWith('-')) {
      throw new UsageError(`unknown option "${arg}"`);
    } else if (scene === undefined) {
      scene = arg;
    } else {
      throw new UsageError(`unexpected argument "${arg}"`);
    }
  }
  if (!scene) throw new UsageError('no scene file given');
  // Writing the PNG over the scene file would destroy the user's input.
  if (canonicalPath(output) === canonicalPath(scene))
    throw new UsageError(`-o "${output}" is the scene file itself; choose another output file`);
  return { scene, output, width, height, time };
}

class UsageError extends Error {}

async function render(args: RenderArgs): Promise<void> {
  let loaded: LoadedScene;
  try {
    loaded = await loadSceneFile(args.scene);
  } catch (error) {
    throw new Error(`${args.scene}: ${(error as Error).message}`);
  }
  const { scene, camera, clips } = loaded;
  if (clips.length > 0) {
    const player = new AnimationPlayer();
    for (const clip of clips) player.action(clip).play();
    player.time = args.time;
  }
  const device = createHeadlessDevice(args.width, args.height);
  try {
    const renderer = new Renderer(device);
    const view = camera ?? new PerspectiveCamera({ position: [0, 0, 5], target: [0, 0, 0] });
    renderer.render(scene, view);
    writeFileSync(args.output, encodePng(device.readPixels(), args.width, args.height));
    const { passes, globalPasses, drawCalls } = renderer.stats;
    console.log(
      `wrote ${args.output} (${args.width}x${args.height}, ${passes + globalPasses} passes, ${drawCalls} draw calls)`,
    );
    renderer.dispose();
  } finally {
    device.dispose();
  }
}

/** Runs the CLI; resolves to the process exit code. */
export async function main(argv: string[]): Promise<number> {
  // Help and version need no display, so they are answered before any xvfb-run re-run.
  if (argv.includes('-h') || argv.includes('--help')) {
    console.log(usage);
    return 0;
  }
  if (argv.includes('--version')) {
    console.log(packageVersion());
    return 0;
  }
  if (!process.env.DISPLAY && !process.env.EFFECTGRAPH_NO_XVFB) {
    const rerun = spawnSync(
      'xvfb-run',
      ['-a', '-s', '-ac -screen 0 1280x1024x24', process.execPath, ...process.execArgv, process.argv[1]!, ...argv],
      {
        stdio: 'inherit',
        env: { ...process.env, EFFECTGRAPH_NO_XVFB: '1' },
      },
    );
    if (!rerun.error) return rerun.status ?? 1;
    console.error('effectgraph: no X display and xvfb-run is not installed (apt-get install xvfb xauth)');
    return 1;
  }
  try {
    await render(parseArgs(argv));
    return 0;
  } catch (error) {
    if (error instanceof UsageError) {
      console.error(`effectgraph: ${error.message}\n\n${usage}`);
      return 2;
    }
    console.error(`effectgraph: ${(error as Error).message}`);
    return 1;
  }
}
