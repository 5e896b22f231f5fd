/**
 * `effectgraph render scene.json -o out.png --size 512x512`: renders a scene file
 * headlessly with headless-gl. Without an X display it re-runs itself under xvfb-run.
 */
import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { createHeadlessDevice } from './gl/headless-context.js';
import { encodePng } from './png.js';
import { PerspectiveCamera } from './scene/camera.js';
import { loadScene } from './scene/scene-file.js';
import { Renderer } from './renderer.js';

const usage = `usage: effectgraph render <scene.json> [-o out.png] [--size WxH]

  -o, --output   PNG file to write (default: out.png)
  --size         image size in pixels (default: 512x512)`;

interface RenderArgs {
  scene: string;
  output: string;
  width: number;
  height: number;
}

function parseArgs(argv: string[]): RenderArgs {
  const [command, ...rest] = argv;
  if (command !== 'render') throw new UsageError(command ? `unknown command "${command}"` : 'no command given');
  let scene: string | undefined;
  let output = 'out.png';
  let width = 512;
  let height = 512;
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
    } else if (arg.startsWith('-')) {
      throw new UsageError(`unknown option "${arg}"`);
    } else if (scene === undefined) {
      scene = arg;
    } else {
      throw new UsageError(`unexpected argument "${arg}"`);
    }
  }
  if (!scene) throw new UsageError('no scene file given');
  return { scene, output, width, height };
}

class UsageError extends Error {}

function render(args: RenderArgs): void {
  let json: unknown;
  try {
    json = JSON.parse(readFileSync(args.scene, 'utf8'));
  } catch (error) {
    throw new Error(`${args.scene}: ${(error as Error).message}`);
  }
  const { scene, camera } = loadScene(json);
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

/** Runs the CLI; returns the process exit code. */
export function main(argv: string[]): number {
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
    render(parseArgs(argv));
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
