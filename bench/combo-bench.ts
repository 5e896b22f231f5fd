/**
 * The combo benchmark (`npm run bench -- --combo`, issue 11): the combo scene
 * (bench/combo-scenes.ts: shadows + mirror + highlight + transparency) and its
 * three.js twin (bench/combo-three-scene.ts) in one Chromium session (WebGL2 on
 * SwiftShader), every effect subset and both renderers timed interleaved over a
 * camera swing with a moving caster, medians, IQR and the ratio effectgraph / three.js
 * per subset; plus frame 0 of each subset by both renderers, saved and compared
 * (RMSE: they draw the same scene, not the same pixels), with the mirror and outline
 * checks of bench/combo-check.ts. Chromium only: three.js runs there.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { measureDifference, writePng } from '../test/helpers/image-compare.js';
import { openBenchPage, type BenchPage } from './bench-page.js';
import { differingShare, mirrorPixels, outlinePixelCount } from './combo-check.js';
import type { ComboFigures, ComboImages, ComboTimedRun, ComboTimeRequest } from './combo-page.js';
import { comboSubsetsSvg } from './combo-plot.js';
import { comboBenchScene, comboSubsets, comboTriangles, type ComboRenderer } from './combo-scenes.js';
import { quartiles, summarize, type TimeSummary } from './frame-timer.js';

/** One subset × renderer. */
export interface ComboRun extends TimeSummary {
  readonly subset: string;
  readonly renderer: ComboRenderer;
  readonly q1: number;
  readonly q3: number;
  readonly drawCalls: number;
  readonly triangles: number;
  readonly techniques: readonly string[];
}

/** effectgraph / three.js of one subset, with the image check of its frame 0. */
export interface ComboComparison {
  readonly subset: string;
  /** Ratio of the medians. */
  readonly ratio: number;
  /** Ratio of the medians of each round: how much the ratio itself moved during the run. */
  readonly roundRatios: { readonly min: number; readonly max: number };
  /** effectgraph / the twin highlighting with OutlinePass, where the subset highlights. */
  readonly outlinePassRatio?: number;
  /** RMSE (0–255) between the two renderers' frame 0. */
  readonly rmse: number;
  /** Signal-coloured pixels in frame 0. */
  readonly outlinePixels: Record<'effectgraph' | 'three', number>;
  /** Share of the mirror's pixels that differ from the background. */
  readonly mirrorCovered: Record<'effectgraph' | 'three', number>;
}

/** Everything one combo run measured. */
export interface ComboResults {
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
  readonly renderer: string;
  readonly scene: {
    readonly description: string;
    readonly trianglesPerView: number;
    readonly mapSizes: readonly number[];
  };
  readonly settings: Omit<ComboTimeRequest, 'subsets'>;
  readonly runs: readonly ComboRun[];
  readonly comparisons: readonly ComboComparison[];
  /** The mirror technique effectgraph's `auto` chose. */
  readonly mirrorTechnique: string;
  /** effectgraph's `explain()` of the full scene. */
  readonly explanation: string;
}

const benchDir = dirname(fileURLToPath(import.meta.url));
const size = 512;

/** Frame 0 of a subset: effectgraph's and the three.js twin's, and the OutlinePass variant's where the subset highlights. */
export interface ComboFrames {
  readonly effectgraph: Uint8Array;
  readonly three: Uint8Array;
  readonly threeOutlinePass?: Uint8Array;
  readonly figures: Partial<Record<ComboRenderer, ComboFigures>>;
  readonly explanation: string;
}

/** The combo page in Chromium, typed. */
export interface ComboPage {
  readonly renderer: string;
  time(request: ComboTimeRequest): Promise<ComboTimedRun[]>;
  /** Frame 0 of `subset` by both renderers, RGBA8 in GL row order. */
  images(subset: string, width: number, height: number): Promise<ComboFrames>;
  close(): Promise<void>;
}

/** Opens bench/combo-page.ts in Chromium. */
export async function openComboPage(): Promise<ComboPage> {
  const opened: BenchPage = await openBenchPage('combo-page', 'comboBench');
  const { page } = opened;
  const renderer = `${await page.evaluate(() => window.comboBench.info())}; ${opened.version}`;
  return {
    renderer,
    time: (request) => page.evaluate((r) => window.comboBench.time(r), request),
    images: async (subset, width, height) => {
      const w: ComboImages = await page.evaluate((r) => window.comboBench.images(r), { subset, width, height });
      const bytes = (s: string) => new Uint8Array(Buffer.from(s, 'base64'));
      return {
        effectgraph: bytes(w.pixels.effectgraph!),
        three: bytes(w.pixels.three!),
        ...(w.pixels['three-outlinepass'] ? { threeOutlinePass: bytes(w.pixels['three-outlinepass']) } : {}),
        figures: w.figures,
        explanation: w.explanation,
      };
    },
    close: opened.close,
  };
}

/** Medians of consecutive chunks of `framesPerRound` samples: one per round. */
function roundMedians(samples: readonly number[], framesPerRound: number): number[] {
  const out: number[] = [];
  for (let i = 0; i < samples.length; i += framesPerRound)
    out.push(quartiles(samples.slice(i, i + framesPerRound)).median);
  return out;
}

/** Runs the combo benchmark. */
export async function runComboBench(options: { quick: boolean; log: (line: string) => void }): Promise<ComboResults> {
  const started = performance.now();
  const loadAtStart = loadavg()[0]!;
  const { log, quick } = options;
  const spec = comboBenchScene();
  // 30 timed frames per subset and renderer (6 rounds × 5), 4 in --quick.
  const settings = { width: size, height: size, warmup: 2, rounds: quick ? 2 : 6, framesPerRound: quick ? 2 : 5 };
  const imageDir = join(benchDir, 'results', 'combo-images');
  mkdirSync(imageDir, { recursive: true });
  const page = await openComboPage();
  try {
    log(`combo: ${page.renderer}`);
    const mirror = mirrorPixels(spec, size, size);
    const background = spec.base.background;
    const checks = new Map<string, Omit<ComboComparison, 'ratio' | 'roundRatios' | 'outlinePassRatio'>>();
    let explanation = '';
    for (const subset of comboSubsets) {
      const frames = await page.images(subset.name, size, size);
      const file = subset.name.replace(/[^\w]+/g, '');
      for (const r of ['effectgraph', 'three'] as const)
        writePng(join(imageDir, `${file}-${r}.png`), { width: size, height: size, data: frames[r] });
      if (frames.threeOutlinePass)
        writePng(join(imageDir, `${file}-three-outlinepass.png`), {
          width: size,
          height: size,
          data: frames.threeOutlinePass,
        });
      const d = measureDifference(
        { width: size, height: size, data: frames.effectgraph },
        { width: size, height: size, data: frames.three },
      );
      const check = {
        subset: subset.name,
        rmse: d.rmse,
        outlinePixels: { effectgraph: outlinePixelCount(frames.effectgraph), three: outlinePixelCount(frames.three) },
        mirrorCovered: {
          effectgraph: differingShare(frames.effectgraph, mirror, background),
          three: differingShare(frames.three, mirror, background),
        },
      };
      checks.set(subset.name, check);
      // The combo scene's explanation: the subset with every effect on.
      if (
        subset.effects.transparency &&
        subset.effects.mirror &&
        subset.effects.highlight &&
        !subset.effects.shadowLights
      )
        explanation = frames.explanation;
      log(
        `combo ${subset.name}: frame 0 effectgraph vs three.js RMSE ${d.rmse.toFixed(1)}/255; outline pixels ${check.outlinePixels.effectgraph} / ${check.outlinePixels.three}; ` +
          `draws ${frames.figures.effectgraph!.drawCalls} / ${frames.figures.three!.drawCalls}, triangles ${frames.figures.effectgraph!.triangles} / ${frames.figures.three!.triangles}`,
      );
    }
    const timed = await page.time({ ...settings, subsets: comboSubsets.map((s) => s.name) });
    const runs: ComboRun[] = timed.map((t) => {
      const q = quartiles(t.samples);
      return { subset: t.subset, renderer: t.renderer, ...summarize(t.samples), q1: q.q1, q3: q.q3, ...t.figures };
    });
    const comparisons = comboSubsets.map((s): ComboComparison => {
      const [eg, three] = (['effectgraph', 'three'] as const).map(
        (r) => timed.find((t) => t.subset === s.name && t.renderer === r)!,
      );
      const a = roundMedians(eg!.samples, settings.framesPerRound),
        b = roundMedians(three!.samples, settings.framesPerRound);
      const perRound = a.map((m, i) => m / b[i]!);
      const median = (r: ComboRenderer) =>
        quartiles(timed.find((t) => t.subset === s.name && t.renderer === r)!.samples).median;
      const outlinePass = timed.some((t) => t.subset === s.name && t.renderer === 'three-outlinepass')
        ? { outlinePassRatio: median('effectgraph') / median('three-outlinepass') }
        : {};
      return {
        ...checks.get(s.name)!,
        ratio: median('effectgraph') / median('three'),
        roundRatios: { min: Math.min(...perRound), max: Math.max(...perRound) },
        ...outlinePass,
      };
    });
    for (const r of runs)
      log(
        `combo ${r.subset} ${r.renderer}: median ${r.median.toFixed(1)} ms (IQR ${r.q1.toFixed(1)}–${r.q3.toFixed(1)}), ${r.drawCalls} draws, ${r.triangles} triangles`,
      );
    for (const c of comparisons) {
      log(
        `combo ${c.subset}: effectgraph / three.js ${c.ratio.toFixed(2)}× (per round ${c.roundRatios.min.toFixed(2)}–${c.roundRatios.max.toFixed(2)}×)` +
          `${c.outlinePassRatio === undefined ? '' : `; effectgraph / three.js with OutlinePass ${c.outlinePassRatio.toFixed(2)}×`}`,
      );
    }
    // The combo scene is the subset with every effect on (the per-light subsets come after it).
    const complete = comboSubsets.find(
      (c) =>
        c.effects.shadows &&
        c.effects.mirror &&
        c.effects.highlight &&
        c.effects.transparency &&
        !c.effects.shadowLights,
    )!;
    const full = runs.find((r) => r.renderer === 'effectgraph' && r.subset === complete.name)!;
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
      renderer: page.renderer,
      scene: { description: spec.description, trianglesPerView: comboTriangles(spec), mapSizes: spec.mapSizes },
      settings,
      runs,
      comparisons,
      mirrorTechnique: full.techniques.find((t) => /MirrorTechnique/.test(t)) ?? 'none',
      explanation,
    };
  } finally {
    await page.close();
  }
}

const ms = (n: number): string => n.toFixed(n < 10 ? 2 : 1);

function table(header: readonly string[], rows: readonly (readonly string[])[]): string {
  const line = (cells: readonly string[]) => `| ${cells.join(' | ')} |`;
  return [line(header), line(header.map(() => '---')), ...rows.map(line)].join('\n');
}

/** The results as Markdown: the machine, one table of subsets × renderers, the image checks. */
export function comboMarkdown(results: ComboResults): string {
  const s = results.settings;
  const run = (subset: string, renderer: ComboRenderer) =>
    results.runs.find((r) => r.subset === subset && r.renderer === renderer);
  const timeOf = (r: ComboRun | undefined) => (r ? `${ms(r.median)} (${ms(r.q1)}–${ms(r.q3)})` : '—');
  return [
    `Measured ${results.date} in ${results.seconds.toFixed(0)} s${results.quick ? ' (--quick)' : ''}; ${results.machine.cpus} CPUs ` +
      `(${results.machine.cpuModel}), Node ${results.machine.node}, load average ${results.machine.load.map((l) => l.toFixed(1)).join(' → ')}. ` +
      'Absolute times are noisy (shared machine): read the ratios, measured side by side.',
    '',
    `- **chromium**: ${results.renderer}`,
    `- scene: ${results.scene.description}; ${results.scene.trianglesPerView} triangles per view; shadow maps ${results.scene.mapSizes.map((m) => `${m}²`).join(' (directional) and ')} per cube face (point)`,
    `- effectgraph's planar mirror: technique \`auto\`, which chose ${results.mirrorTechnique}`,
    '',
    `${s.width}×${s.height}; ${s.warmup} warm-up frames per subset and renderer, then ${s.rounds} rounds in which every subset and renderer draws ` +
      `${s.framesPerRound} frames in turn, each round starting one later (median and IQR of ${s.rounds * s.framesPerRound}); each frame ends with a 1-pixel readPixels. ` +
      'Every frame the camera swings on and the centre ball moves, so both renderers render every shadow map and the reflection every frame. ' +
      'Draw calls and triangles count every pass of a frame (shadow maps and reflection included).',
    '',
    table(
      [
        'subset',
        'effectgraph median ms (IQR)',
        'three.js median ms (IQR)',
        'effectgraph / three.js',
        'per round',
        'draws (eg / three)',
        'triangles (eg / three)',
        'frame 0 RMSE',
        'three.js with OutlinePass, median ms (IQR)',
        'effectgraph / three.js with OutlinePass',
      ],
      results.comparisons.map((c) => {
        const eg = run(c.subset, 'effectgraph')!,
          three = run(c.subset, 'three')!;
        return [
          c.subset,
          timeOf(eg),
          timeOf(three),
          `**${c.ratio.toFixed(2)}×**`,
          `${c.roundRatios.min.toFixed(2)}–${c.roundRatios.max.toFixed(2)}×`,
          `${eg.drawCalls} / ${three.drawCalls}`,
          `${eg.triangles} / ${three.triangles}`,
          `${c.rmse.toFixed(1)}/255`,
          timeOf(run(c.subset, 'three-outlinepass')),
          c.outlinePassRatio === undefined ? '—' : `${c.outlinePassRatio.toFixed(2)}×`,
        ];
      }),
    ),
    '',
    'Image checks of frame 0 (bench/results/combo-images/): outline-coloured pixels (effectgraph / three.js) ' +
      results.comparisons
        .map((c) => `${c.subset} ${c.outlinePixels.effectgraph} / ${c.outlinePixels.three}`)
        .join(', ') +
      "; share of the mirror's pixels not background " +
      results.comparisons
        .map(
          (c) =>
            `${c.subset} ${(c.mirrorCovered.effectgraph * 100).toFixed(0)} % / ${(c.mirrorCovered.three * 100).toFixed(0)} %`,
        )
        .join(', ') +
      '.',
  ].join('\n');
}

/** Runs the combo benchmark and writes bench/results/combo.{json,md} and combo-subsets.svg; returns the paths. */
export async function writeComboBench(
  resultsDir: string,
  options: { quick: boolean; log: (line: string) => void },
): Promise<string[]> {
  const results = await runComboBench(options);
  mkdirSync(resultsDir, { recursive: true });
  const files = [
    ['combo.json', `${JSON.stringify(results, null, 2)}\n`],
    ['combo.md', `${comboMarkdown(results)}\n`],
    [
      'combo-subsets.svg',
      comboSubsetsSvg(
        results.runs,
        results.comparisons,
        `combo scene, ${size}×${size}, Chromium (SwiftShader): frame time per effect subset`,
      ),
    ],
  ] as const;
  for (const [file, text] of files) writeFileSync(join(resultsDir, file), text);
  return files.map(([file]) => join(resultsDir, file));
}
