/**
 * The shadow benchmark (`npm run bench -- --shadows`): per shadow scene × technique ×
 * knob setting, on headless-gl and in Chromium, the median ms/frame of static frames
 * (nothing changes: a shadow map is reused) and dynamic frames (one caster moves
 * every frame: the map is rendered again), the error of the technique's shadow
 * against the ray-traced hard shadow (bench/shadow-error.ts), and in Chromium the
 * three.js PCF twin of the same scene with a map of the same size, timed
 * interleaved with effectgraph's frames, and its error by the same measure.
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
import { openNodeBackend } from './node-backend.js';
import type { Backend } from './records.js';
import {
  glShadowMask,
  shadowError,
  shadowErrorImage,
  shadowReference,
  type ShadowError,
  type ShadowReference,
} from './shadow-error.js';
import {
  effectgraphShadowFrame,
  effectgraphShadowMasks,
  shadowTechniques,
  timeWithinBudget,
  type ShadowFrameFigures,
  type ShadowFrameRequest,
  type ShadowKnobSetting,
  type ShadowMaskFrames,
  type ShadowTechniqueBench,
  type ShadowTiming,
} from './shadow-frame.js';
import type { ShadowMasksWire, ShadowRenderer, ShadowTimeRequest, ShadowTimeResult } from './shadow-page.js';
import { shadowBenchScene, shadowBenchScenes } from './shadow-scenes.js';

/** One scene × technique × setting × backend. */
export interface ShadowRun {
  readonly backend: Backend;
  readonly scene: string;
  readonly technique: string;
  readonly knob: string;
  readonly setting: string;
  /** effectgraph, shadow map reused. */
  readonly static: TimeSummary;
  /** effectgraph, one caster moving: map rendered every frame. */
  readonly dynamic: TimeSummary;
  /** three.js PCFShadowMap (Chromium only), map rendered every frame, of `threeMapSize`². */
  readonly three?: TimeSummary;
  readonly threeMapSize?: number;
  /** Draw calls of the last frame of each. */
  readonly draws: Partial<Record<ShadowRenderer, number>>;
  readonly techniques: readonly string[];
  readonly error: ShadowError;
  readonly threeError?: ShadowError;
}

/** A technique that could not be measured on a backend, and why. */
export interface ShadowUnavailable {
  readonly backend: Backend;
  readonly scene: string;
  readonly technique: string;
  readonly reason: string;
}

/** Everything one shadow run measured. */
export interface ShadowResults {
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
    readonly name: string;
    readonly description: string;
    readonly referenceSeconds: number;
  }[];
  readonly runs: readonly ShadowRun[];
  readonly unavailable: readonly ShadowUnavailable[];
}

/** What a backend does for the harness. */
interface ShadowBackend {
  readonly name: Backend;
  readonly renderer: string;
  /** Throws when the renderer cannot draw the technique. */
  masks(request: ShadowFrameRequest): Promise<ShadowMaskFrames>;
  threeMasks?(scene: string, mapSize: number): Promise<ShadowMaskFrames>;
  time(request: ShadowTimeRequest): Promise<ShadowTimeResult>;
  close(): Promise<void>;
}

const benchDir = dirname(fileURLToPath(import.meta.url));
const size = 512;

async function openNode(): Promise<ShadowBackend> {
  // The same description as the main run's (ANGLE on Mesa, headless-gl version).
  const { info, close } = await openNodeBackend();
  await close();
  const renderer = `${info.renderer}, ${info.version}`;
  return {
    name: 'node',
    renderer,
    masks: async (request) => {
      const device = createHeadlessDevice(size, size);
      try {
        return effectgraphShadowMasks(device, shadowBenchScene(request.scene), request);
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
            effectgraphShadowFrame(device, shadowBenchScene(request.scene), request, motion),
          ] as const;
        });
      try {
        const samples = timeWithinBudget(Object.fromEntries(runs.map(([m, , run]) => [m, run.frame])), request);
        return {
          samples,
          figures: Object.fromEntries(runs.map(([m, , run]) => [m, run.figures()])) as Record<
            string,
            ShadowFrameFigures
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

const fromWire = (w: ShadowMasksWire): ShadowMaskFrames => ({
  shadowed: new Uint8Array(Buffer.from(w.shadowed, 'base64')),
  unshadowed: new Uint8Array(Buffer.from(w.unshadowed, 'base64')),
  techniques: w.techniques,
});

async function openChromium(): Promise<ShadowBackend> {
  const { page, version, close } = await openBenchPage('shadow-page', 'shadowBench');
  try {
    const renderer = `${await page.evaluate(() => window.shadowBench.info())}; ${version}`;
    return {
      name: 'chromium',
      renderer,
      masks: async (request) =>
        fromWire(await page.evaluate((r) => window.shadowBench.masks(r), { ...request, width: size, height: size })),
      threeMasks: async (scene, mapSize) =>
        fromWire(
          await page.evaluate((r) => window.shadowBench.threeMasks(r), { scene, mapSize, width: size, height: size }),
        ),
      time: (request) => page.evaluate((r) => window.shadowBench.time(r), request),
      close,
    };
  } catch (error) {
    await close();
    throw error;
  }
}

const pct = (f: number | undefined): string =>
  f === undefined || Number.isNaN(f) ? '—' : `${(f * 100).toFixed(f < 0.001 ? 3 : 2)} %`;

/** The settings a scene runs: all on the directional scene; the spot scene takes 1024² and 2048², --quick its technique's quick list (one on the spot scene). */
function settingsFor(scene: string, entry: ShadowTechniqueBench, quick: boolean): readonly ShadowKnobSetting[] {
  const all = quick && entry.quick.length > 0 ? entry.quick : entry.settings;
  if (scene === 'directional' || all.length === 1) return all;
  if (quick) return all.slice(0, 1);
  return all.filter((s) => s.knob === 'mapSize' && (s.settings.mapSize === 1024 || s.settings.mapSize === 2048));
}

/** Runs the shadow benchmark on the given backends. */
export async function runShadowBench(options: {
  quick: boolean;
  backends: readonly Backend[];
  log: (line: string) => void;
}): Promise<ShadowResults> {
  const started = performance.now();
  const loadAtStart = loadavg()[0]!;
  const { log, quick } = options;
  // 12 timed frames per renderer and setting (4 in --quick), fewer where that would exceed the budget.
  const timing = { warmup: 2, rounds: quick ? 2 : 4, framesPerRound: quick ? 2 : 3, budgetMs: quick ? 4000 : 15000 };
  const sceneNames = [...shadowBenchScenes.keys()];
  const references = new Map<string, ShadowReference>();
  for (const name of sceneNames) {
    const ref = shadowReference(shadowBenchScene(name), size, size);
    references.set(name, ref);
    log(`shadows ${name}: ray-traced reference in ${ref.seconds.toFixed(1)} s`);
  }
  const imageDir = join(benchDir, 'results', 'shadow-images');
  mkdirSync(imageDir, { recursive: true });
  const image = (file: string, data: Uint8Array) =>
    writePng(join(imageDir, `${file.replace(/[^\w.-]+/g, '-')}.png`), { width: size, height: size, data });

  const runs: ShadowRun[] = [];
  const unavailable: ShadowUnavailable[] = [];
  const renderers: ShadowResults['renderers'] = {};
  for (const backendName of options.backends) {
    const backend = backendName === 'node' ? await openNode() : await openChromium();
    renderers[backendName] = backend.renderer;
    try {
      for (const scene of sceneNames) {
        const reference = references.get(scene)!;
        const threeErrors = new Map<number, ShadowError>();
        for (const entry of shadowTechniques) {
          for (const setting of settingsFor(scene, entry, quick)) {
            const request: ShadowFrameRequest = {
              scene,
              technique: entry.technique,
              settings: setting.settings,
              ...(setting.renderer ? { renderer: setting.renderer } : {}),
            };
            const tag = `${backendName} ${scene} ${entry.technique} ${setting.label}`;
            // Probe: the mask frames show whether the renderer draws this technique at all.
            let masks: ShadowMaskFrames | undefined;
            let reason = '';
            try {
              masks = await backend.masks(request);
              if (!masks.techniques.some((t) => entry.drawnBy.test(t)))
                reason = `the renderer drew it with ${masks.techniques.filter((t) => t !== 'MainTechnique').join(', ') || 'no shadow technique'}`;
            } catch (error) {
              // The first line: a shader compile error goes on with the whole listing.
              reason = `rendering throws ${(error instanceof Error ? `${error.name}: ${error.message}` : String(error)).split('\n')[0]}`;
            }
            if (reason) {
              unavailable.push({ backend: backendName, scene, technique: entry.technique, reason });
              log(`shadows ${tag}: not available (${reason})`);
              break;
            }
            const glMask = glShadowMask(masks!.shadowed, masks!.unshadowed);
            const error = shadowError(glMask, reference);
            image(`${tag} error`, shadowErrorImage(glMask, reference));
            image(`${tag} mask-frame`, masks!.shadowed);
            let threeError: ShadowError | undefined;
            if (backend.threeMasks) {
              threeError = threeErrors.get(setting.threeMapSize);
              if (!threeError) {
                const m = await backend.threeMasks(scene, setting.threeMapSize);
                const threeMask = glShadowMask(m.shadowed, m.unshadowed);
                threeError = shadowError(threeMask, reference);
                threeErrors.set(setting.threeMapSize, threeError);
                image(
                  `${backendName} ${scene} three ${setting.threeMapSize} error`,
                  shadowErrorImage(threeMask, reference),
                );
                image(`${backendName} ${scene} three ${setting.threeMapSize} mask-frame`, m.shadowed);
              }
            }
            const withThree = backendName === 'chromium';
            const result = await backend.time({
              ...request,
              width: size,
              height: size,
              threeMapSize: setting.threeMapSize,
              ...timing,
              renderers: withThree ? ['static', 'dynamic', 'three'] : ['static', 'dynamic'],
            });
            const summary = (r: ShadowRenderer) => summarize(result.samples[r]!);
            const run: ShadowRun = {
              backend: backendName,
              scene,
              technique: entry.technique,
              knob: setting.knob,
              setting: setting.label,
              static: summary('static'),
              dynamic: summary('dynamic'),
              ...(withThree ? { three: summary('three'), threeMapSize: setting.threeMapSize } : {}),
              draws: Object.fromEntries(Object.entries(result.figures).map(([r, f]) => [r, f!.drawCalls])),
              techniques: result.figures.static!.techniques,
              error,
              ...(threeError ? { threeError } : {}),
            };
            runs.push(run);
            const three = run.three
              ? `, three.js ${run.three.median.toFixed(1)} ms (dynamic/three ${(run.dynamic.median / run.three.median).toFixed(2)}×), three error ${pct(threeError?.fraction)}`
              : '';
            log(
              `shadows ${tag}: static ${run.static.median.toFixed(1)} ms, dynamic ${run.dynamic.median.toFixed(1)} ms${three}; error ${pct(error.fraction)} ` +
                `(band ${pct(error.band.fraction)}); draws ${JSON.stringify(run.draws)}`,
            );
          }
        }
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
    scenes: sceneNames.map((name) => ({
      name,
      description: shadowBenchScene(name).description,
      referenceSeconds: references.get(name)!.seconds,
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

/** The results as Markdown: one table per scene, rows per backend × technique × setting. */
export function shadowMarkdown(results: ShadowResults): string {
  const { settings: s } = results;
  const out: string[] = [
    `Measured ${results.date} in ${results.seconds.toFixed(0)} s${results.quick ? ' (--quick)' : ''}; ${results.machine.cpus} CPUs ` +
      `(${results.machine.cpuModel}), Node ${results.machine.node}, load average ${results.machine.load.map((l) => l.toFixed(1)).join(' → ')}. ` +
      'Absolute times are noisy (shared machine): read the ratios, measured side by side.',
    '',
    ...Object.entries(results.renderers).map(([b, r]) => `- **${b}**: ${r}`),
    '',
    `${s.width}×${s.height}; per setting ${s.warmup} warm-up frames, then ${s.rounds} rounds × ${s.framesPerRound} frames per renderer, interleaved ` +
      `(median of ${s.rounds * s.framesPerRound}; fewer where the warm-up frames say the setting would take over ${s.budgetMs / 1000} s, down to the first frame alone: see "frames"); ` +
      'each frame ends with a 1-pixel readPixels. static: nothing changes, effectgraph reuses its shadow map; ' +
      'dynamic: one caster moves every frame, the map is rendered again; three.js renders its map every frame in both cases (its default), ' +
      'with the same caster moving. Error: share of receiver pixels facing the light (N·L ≥ 0.1), outside a 2-px band at the edges of the ' +
      'ray-traced shadow, classified shadowed/lit differently from it; "band" is the same count inside the band.',
    '',
  ];
  const both = (a: string | undefined, b: string | undefined) => `${a ?? '—'} / ${b ?? '—'}`;
  for (const scene of results.scenes) {
    const rows = results.runs.filter((r) => r.scene === scene.name);
    const keys = [...new Map(rows.map((r) => [`${r.technique}\n${r.setting}`, r])).values()];
    out.push(`### ${scene.name}: ${scene.description}`, '');
    out.push(
      table(
        [
          'technique',
          'setting',
          'node static / dynamic ms',
          'chromium static / dynamic ms',
          'three.js ms (map)',
          'dynamic / three',
          'static / three',
          'error node / chromium',
          'band node / chromium',
          'three.js error (band)',
          'frames node / chromium',
          'draws static / dynamic / three',
        ],
        keys.map(({ technique, setting }) => {
          const node = rows.find((r) => r.backend === 'node' && r.technique === technique && r.setting === setting);
          const web = rows.find((r) => r.backend === 'chromium' && r.technique === technique && r.setting === setting);
          const any = (web ?? node)!;
          return [
            technique,
            setting,
            node ? `${ms(node.static.median)} / ${ms(node.dynamic.median)}` : '—',
            web ? `${ms(web.static.median)} / ${ms(web.dynamic.median)}` : '—',
            web?.three ? `${ms(web.three.median)} (${web.threeMapSize}²)` : '—',
            web?.three ? `**${(web.dynamic.median / web.three.median).toFixed(2)}×**` : '—',
            web?.three ? `${(web.static.median / web.three.median).toFixed(2)}×` : '—',
            both(node && pct(node.error.fraction), web && pct(web.error.fraction)),
            both(node && pct(node.error.band.fraction), web && pct(web.error.band.fraction)),
            web?.threeError ? `${pct(web.threeError.fraction)} (${pct(web.threeError.band.fraction)})` : '—',
            both(node && String(node.static.frames), web && String(web.static.frames)),
            [any.draws.static, any.draws.dynamic, web?.draws.three].map((d) => d ?? '—').join(' / '),
          ];
        }),
      ),
      '',
    );
    const missing = results.unavailable.filter((u) => u.scene === scene.name);
    for (const u of missing) out.push(`- not available: ${u.technique} on ${u.backend} — ${u.reason}`);
    if (missing.length > 0) out.push('');
  }
  return out.join('\n');
}

/** Runs the shadow benchmark and writes shadows.json and shadows.md into `dir`; returns the files written. */
export async function writeShadowBench(
  dir: string,
  options: { quick: boolean; backends: readonly Backend[]; log: (line: string) => void },
): Promise<string[]> {
  const results = await runShadowBench(options);
  mkdirSync(dir, { recursive: true });
  const files: [string, string][] = [
    ['shadows.json', `${JSON.stringify(results, null, 2)}\n`],
    ['shadows.md', `${shadowMarkdown(results)}\n`],
  ];
  for (const [file, text] of files) writeFileSync(join(dir, file), text);
  options.log(`shadows: done in ${results.seconds.toFixed(0)} s`);
  return files.map(([file]) => join(dir, file));
}
