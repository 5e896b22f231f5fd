/**
 * The mirror benchmark (`npm run bench -- --mirrors`): per mirror setting — stencil
 * and texture planar mirror on a wall, environment mirror (chrome ball) at cube sizes
 * 64–512 — on headless-gl and in Chromium, the median ms/frame of static frames
 * (nothing changes: a cube map is reused) and dynamic frames (the centre ball moves
 * every frame: the cube is rendered again), the id mismatch of the mirror against the
 * ray-traced one-bounce reflection (bench/mirror-error.ts; computed once per setting
 * and backend), and in Chromium the three.js twin (Reflector, CubeCamera updated
 * every frame) timed interleaved with effectgraph's frames.
 * A technique the renderer does not offer (rendering throws, or `explain()` shows
 * another technique drawing it) is reported as not available.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createHeadlessDevice } from '../src/gl/headless-context.js';
import { writePng } from '../test/helpers/image-compare.js';
import { openBenchPage } from './bench-page.js';
import { summarize, type TimeSummary } from './frame-timer.js';
import {
  decodeIds,
  mirrorError,
  mirrorReference,
  paintIds,
  type MirrorError,
  type MirrorReference,
} from './mirror-error.js';
import {
  effectgraphMirrorFrame,
  effectgraphMirrorIds,
  type MirrorFrameFigures,
  type MirrorIdFrame,
} from './mirror-frame.js';
import type { MirrorRenderer, MirrorTimeRequest, MirrorTimeResult } from './mirror-page.js';
import {
  drawnBy,
  mirrorBenchScene,
  mirrorSettings,
  settingLabel,
  type MirrorKind,
  type MirrorSetting,
} from './mirror-scenes.js';
import { openNodeBackend } from './node-backend.js';
import type { Backend } from './records.js';
import { timeWithinBudget, type ShadowTiming } from './shadow-frame.js';

/** One setting × backend. */
export interface MirrorRun {
  readonly backend: Backend;
  readonly scene: MirrorKind;
  readonly setting: string;
  /** effectgraph, nothing moving (a cube map is reused). */
  readonly static: TimeSummary;
  /** effectgraph, the centre ball moving: the reflection (and a cube) rendered every frame. */
  readonly dynamic: TimeSummary;
  /** three.js twin (Chromium only), reflection rendered every frame, the ball moving. */
  readonly three?: TimeSummary;
  /** Draw calls of the last frame of each. */
  readonly draws: Partial<Record<MirrorRenderer, number>>;
  readonly techniques: readonly string[];
  readonly error: MirrorError;
  /** The three.js twin's id frame against the same reference (Chromium only). */
  readonly threeError?: MirrorError;
}

/** A setting that could not be measured on a backend, and why. */
export interface MirrorUnavailable {
  readonly backend: Backend;
  readonly setting: string;
  readonly reason: string;
}

/** Everything one mirror run measured. */
export interface MirrorResults {
  readonly date: string;
  readonly seconds: number;
  readonly quick: boolean;
  readonly machine: {
    readonly cpus: number;
    readonly cpuModel: string;
    readonly node: string;
    readonly platform: string;
    /** 1-minute load average at the start and the end: how busy the shared machine was. */
    readonly load: readonly [number, number];
  };
  readonly renderers: Partial<Record<Backend, string>>;
  readonly settings: { readonly width: number; readonly height: number } & ShadowTiming;
  readonly scenes: readonly {
    readonly name: MirrorKind;
    readonly description: string;
    readonly referenceSeconds: number;
    readonly mirrorPixels: number;
    readonly instancesSeen: number;
  }[];
  readonly runs: readonly MirrorRun[];
  readonly unavailable: readonly MirrorUnavailable[];
}

/** What a backend does for the harness. */
interface MirrorBackend {
  readonly name: Backend;
  readonly renderer: string;
  /** Throws when the renderer cannot draw the setting. */
  ids(setting: MirrorSetting): Promise<MirrorIdFrame>;
  threeIds?(setting: MirrorSetting): Promise<MirrorIdFrame>;
  time(request: MirrorTimeRequest): Promise<MirrorTimeResult>;
  close(): Promise<void>;
}

const benchDir = dirname(fileURLToPath(import.meta.url));
const size = 512;

async function openNode(): Promise<MirrorBackend> {
  const { info, close } = await openNodeBackend();
  await close();
  return {
    name: 'node',
    renderer: `${info.renderer}, ${info.version}`,
    ids: async (setting) => {
      const device = createHeadlessDevice(size, size);
      try {
        return effectgraphMirrorIds(device, setting);
      } finally {
        device.dispose();
      }
    },
    time: async (request) => {
      const runs = request.renderers
        .filter((r) => r !== 'three')
        .map((motion) => {
          const device = createHeadlessDevice(request.width, request.height);
          return [
            motion,
            device,
            effectgraphMirrorFrame(device, request.setting, motion as 'static' | 'dynamic'),
          ] as const;
        });
      try {
        const samples = timeWithinBudget(Object.fromEntries(runs.map(([m, , run]) => [m, run.frame])), request);
        return {
          samples,
          figures: Object.fromEntries(runs.map(([m, , run]) => [m, run.figures()])) as Record<
            string,
            MirrorFrameFigures
          >,
        };
      } finally {
        for (const [, device, run] of runs) {
          run.dispose();
          device.dispose();
        }
      }
    },
    close: async () => {},
  };
}

async function openChromium(): Promise<MirrorBackend> {
  const { page, version, close } = await openBenchPage('mirror-page', 'mirrorBench');
  try {
    const renderer = `${await page.evaluate(() => window.mirrorBench.info())}; ${version}`;
    return {
      name: 'chromium',
      renderer,
      ids: async (setting) => {
        const w = await page.evaluate((r) => window.mirrorBench.ids(r), { setting, width: size, height: size });
        return { pixels: new Uint8Array(Buffer.from(w.pixels, 'base64')), techniques: w.techniques };
      },
      threeIds: async (setting) => {
        const w = await page.evaluate((r) => window.mirrorBench.threeIds(r), { setting, width: size, height: size });
        return { pixels: new Uint8Array(Buffer.from(w.pixels, 'base64')), techniques: w.techniques };
      },
      time: (request) => page.evaluate((r) => window.mirrorBench.time(r), request),
      close,
    };
  } catch (error) {
    await close();
    throw error;
  }
}

const pct = (f: number | undefined): string =>
  f === undefined || Number.isNaN(f) ? '—' : `${(f * 100).toFixed(f < 0.001 ? 3 : 2)} %`;

/** Runs the mirror benchmark on the given backends. */
export async function runMirrorBench(options: {
  quick: boolean;
  backends: readonly Backend[];
  log: (line: string) => void;
}): Promise<MirrorResults> {
  const started = performance.now();
  const loadAtStart = loadavg()[0]!;
  const { log, quick } = options;
  // 12 timed frames per renderer and setting (4 in --quick), fewer where that would exceed the budget.
  const timing = { warmup: 2, rounds: quick ? 2 : 4, framesPerRound: quick ? 2 : 3, budgetMs: quick ? 3000 : 10000 };
  const settings = quick ? mirrorSettings.filter((s) => s.kind === 'wall' || s.size === 128) : mirrorSettings;
  const references = new Map<MirrorKind, MirrorReference>();
  for (const kind of ['wall', 'sphere'] as const) {
    const ref = mirrorReference(mirrorBenchScene(kind), size, size);
    references.set(kind, ref);
    log(
      `mirrors ${kind}: ray-traced reference in ${ref.seconds.toFixed(1)} s, ${ref.region} mirror px showing ${ref.seen} instances`,
    );
  }
  const imageDir = join(benchDir, 'results', 'mirror-images');
  mkdirSync(imageDir, { recursive: true });
  const image = (file: string, data: Uint8Array) =>
    writePng(join(imageDir, `${file.replace(/[^\w.-]+/g, '-')}.png`), { width: size, height: size, data });
  for (const [kind, ref] of references) {
    image(`reference ${kind}`, paintIds(ref.exact));
    if (ref.cubeModel) image(`reference ${kind} cube-model`, paintIds(ref.cubeModel));
  }

  const runs: MirrorRun[] = [];
  const unavailable: MirrorUnavailable[] = [];
  const renderers: MirrorResults['renderers'] = {};
  for (const backendName of options.backends) {
    const backend = backendName === 'node' ? await openNode() : await openChromium();
    renderers[backendName] = backend.renderer;
    try {
      for (const setting of settings) {
        const label = settingLabel(setting);
        const tag = `${backendName} ${label}`;
        const reference = references.get(setting.kind)!;
        // Probe: the id frame shows whether the renderer draws this technique at all.
        let ids: MirrorIdFrame | undefined;
        let reason = '';
        try {
          ids = await backend.ids(setting);
          if (!ids.techniques.some((t) => drawnBy(setting).test(t)))
            reason = `the renderer drew it with ${ids.techniques.filter((t) => t !== 'MainTechnique').join(', ') || 'no mirror technique'}`;
        } catch (error) {
          reason = `rendering throws ${(error instanceof Error ? `${error.name}: ${error.message}` : String(error)).split('\n')[0]}`;
        }
        if (reason) {
          unavailable.push({ backend: backendName, setting: label, reason });
          log(`mirrors ${tag}: not available (${reason})`);
          continue;
        }
        const error = mirrorError(ids!.pixels, reference);
        image(`${tag} ids`, ids!.pixels);
        image(`${tag} decoded`, paintIds(decodeIds(ids!.pixels, reference.instances)));
        let threeError: MirrorError | undefined;
        if (backend.threeIds) {
          const three = await backend.threeIds(setting);
          threeError = mirrorError(three.pixels, reference);
          image(`${backendName} three ${label} ids`, three.pixels);
        }
        const withThree = backendName === 'chromium';
        const result = await backend.time({
          setting,
          width: size,
          height: size,
          ...timing,
          renderers: withThree ? ['static', 'dynamic', 'three'] : ['static', 'dynamic'],
        });
        const summary = (r: MirrorRenderer) => summarize(result.samples[r]!);
        const run: MirrorRun = {
          backend: backendName,
          scene: setting.kind,
          setting: label,
          static: summary('static'),
          dynamic: summary('dynamic'),
          ...(withThree ? { three: summary('three') } : {}),
          draws: Object.fromEntries(Object.entries(result.figures).map(([r, f]) => [r, f!.drawCalls])),
          techniques: result.figures.static!.techniques,
          error,
          ...(threeError ? { threeError } : {}),
        };
        runs.push(run);
        const three = run.three
          ? `, three.js ${run.three.median.toFixed(1)} ms (static/three ${(run.static.median / run.three.median).toFixed(2)}×, dynamic/three ${(run.dynamic.median / run.three.median).toFixed(2)}×)`
          : '';
        log(
          `mirrors ${tag}: static ${run.static.median.toFixed(1)} ms, dynamic ${run.dynamic.median.toFixed(1)} ms${three}; error ${pct(error.fraction)}` +
            `${error.cubeModel === undefined ? '' : ` (cube model ${pct(error.cubeModel)})`}` +
            `${threeError ? `; three.js error ${pct(threeError.fraction)}${threeError.cubeModel === undefined ? '' : ` (cube model ${pct(threeError.cubeModel)})`}` : ''}; draws ${JSON.stringify(run.draws)}`,
        );
      }
    } finally {
      await backend.close();
    }
  }
  return {
    date: new Date().toISOString(),
    seconds: (performance.now() - started) / 1000,
    quick,
    machine: {
      cpus: availableParallelism(),
      cpuModel: cpus()[0]?.model ?? 'unknown',
      node: process.version,
      platform: `${process.platform} ${process.arch}`,
      load: [loadAtStart, loadavg()[0]!],
    },
    renderers,
    settings: { width: size, height: size, ...timing },
    scenes: [...references].map(([name, r]) => ({
      name,
      description: mirrorBenchScene(name).description,
      referenceSeconds: r.seconds,
      mirrorPixels: r.region,
      instancesSeen: r.seen,
    })),
    runs,
    unavailable,
  };
}

const ms = (n: number): string => n.toFixed(n < 10 ? 2 : 1);

function table(header: readonly string[], rows: readonly (readonly string[])[]): string {
  const line = (cells: readonly string[]) => `| ${cells.join(' | ')} |`;
  return [line(header), line(header.map(() => '---')), ...rows.map(line)].join('\n');
}

/** The results as Markdown: one table, a row per setting, both backends side by side. */
export function mirrorMarkdown(results: MirrorResults): string {
  const { settings: s } = results;
  const out: string[] = [
    `Measured ${results.date} in ${results.seconds.toFixed(0)} s${results.quick ? ' (--quick)' : ''}; ${results.machine.cpus} CPUs ` +
      `(${results.machine.cpuModel}), Node ${results.machine.node}, load average ${results.machine.load.map((l) => l.toFixed(1)).join(' → ')}. ` +
      'Absolute times are noisy (shared machine): read the ratios, measured side by side.',
    '',
    ...Object.entries(results.renderers).map(([b, r]) => `- **${b}**: ${r}`),
    ...results.scenes.map(
      (sc) =>
        `- scene **${sc.name}**: ${sc.description}; ${sc.mirrorPixels} mirror px showing ${sc.instancesSeen} instances (reference ray-traced in ${sc.referenceSeconds.toFixed(1)} s)`,
    ),
    '',
    `${s.width}×${s.height}; per setting ${s.warmup} warm-up frames, then ${s.rounds} rounds × ${s.framesPerRound} frames per renderer, interleaved ` +
      `(median of ${s.rounds * s.framesPerRound}; fewer where the warm-up frames say the setting would take over ${s.budgetMs / 1000} s: see "frames"); ` +
      'each frame ends with a 1-pixel readPixels. static: nothing changes, effectgraph reuses a cube map; dynamic: the centre ball moves every frame; ' +
      'three.js renders its reflection every frame (Reflector; CubeCamera.update), with the same ball moving. ' +
      "Error: share of the mirror's pixels whose instance id (flat-coloured id frame, brightness 1) differs from the ray-traced one-bounce reflection " +
      "outside a 1-px band; for the environment mirror also against the cube-map model (rays from the ball's centre). " +
      "three.js error: its twin's id frame (MeshBasicMaterial in the same colours, the reflection unblended) measured the same way.",
    '',
  ];
  const labels = [...new Set(results.runs.map((r) => r.setting))];
  const both = (a: string | undefined, b: string | undefined) => `${a ?? '—'} / ${b ?? '—'}`;
  out.push(
    table(
      [
        'setting',
        'node static / dynamic ms',
        'chromium static / dynamic ms',
        'three.js ms',
        'static / three',
        'dynamic / three',
        'error node / chromium',
        'cube-model error node / chromium',
        'three.js error (cube model)',
        'frames node / chromium',
        'draws static / dynamic / three',
      ],
      labels.map((label) => {
        const node = results.runs.find((r) => r.backend === 'node' && r.setting === label);
        const web = results.runs.find((r) => r.backend === 'chromium' && r.setting === label);
        const any = (web ?? node)!;
        return [
          label,
          node ? `${ms(node.static.median)} / ${ms(node.dynamic.median)}` : '—',
          web ? `${ms(web.static.median)} / ${ms(web.dynamic.median)}` : '—',
          web?.three ? `${ms(web.three.median)} (${any.scene === 'wall' ? 'Reflector' : 'CubeCamera'})` : '—',
          web?.three ? `${(web.static.median / web.three.median).toFixed(2)}×` : '—',
          web?.three ? `**${(web.dynamic.median / web.three.median).toFixed(2)}×**` : '—',
          both(node && pct(node.error.fraction), web && pct(web.error.fraction)),
          any.scene === 'sphere' ? both(node && pct(node.error.cubeModel), web && pct(web.error.cubeModel)) : '—',
          web?.threeError
            ? `${pct(web.threeError.fraction)}${web.threeError.cubeModel === undefined ? '' : ` (${pct(web.threeError.cubeModel)})`}`
            : '—',
          both(node && String(node.static.frames), web && String(web.static.frames)),
          [any.draws.static, any.draws.dynamic, web?.draws.three].map((d) => d ?? '—').join(' / '),
        ];
      }),
    ),
    '',
  );
  for (const u of results.unavailable) out.push(`- not available: ${u.setting} on ${u.backend} — ${u.reason}`);
  return out.join('\n');
}

/** Runs the mirror benchmark and writes mirrors.json and mirrors.md into `dir`; returns the files written. */
export async function writeMirrorBench(
  dir: string,
  options: { quick: boolean; backends: readonly Backend[]; log: (line: string) => void },
): Promise<string[]> {
  const results = await runMirrorBench(options);
  mkdirSync(dir, { recursive: true });
  const files: [string, string][] = [
    ['mirrors.json', `${JSON.stringify(results, null, 2)}\n`],
    ['mirrors.md', `${mirrorMarkdown(results)}\n`],
  ];
  for (const [file, text] of files) writeFileSync(join(dir, file), text);
  options.log(`mirrors: done in ${results.seconds.toFixed(0)} s`);
  return files.map(([file]) => join(dir, file));
}
