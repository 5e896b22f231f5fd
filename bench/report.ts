/** The benchmark's results as data (latest.json) and as Markdown tables (latest.md). */
import type { Backend, BackendInfo, KnobRun, RendererName, SceneRun, SkippedKnobValue } from './records.js';

/** Facts about the machine a run measured, printed with its numbers. */
export interface MachineFacts {
  readonly cpus: number;
  readonly cpuModel: string;
  readonly node: string;
  readonly platform: string;
  readonly backends: readonly BackendInfo[];
}

/** How a run was configured. */
export interface RunSettings {
  readonly quick: boolean;
  readonly width: number;
  readonly height: number;
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
  readonly knobScene: string;
  readonly knobWarmup: number;
  readonly knobFrames: number;
  /** What the knob errors are measured against. */
  readonly errorReference: string;
}

/**
 * Ratios of medians on one scene and backend, all measured interleaved in one run:
 * effectgraph and three.js against the raw WebGL2 loop (the practical limit), and
 * effectgraph against three.js. A ratio is absent where its renderer did not run
 * (three.js runs in Chromium only).
 */
export interface PeerRatio {
  readonly scene: string;
  readonly backend: Backend;
  readonly effectgraphMedian: number;
  readonly rawMedian: number | null;
  readonly threeMedian: number | null;
  /** effectgraph / raw. */
  readonly effectgraphRaw: number | null;
  /** effectgraph / raw by the medians of the process's CPU time per frame (headless-gl). */
  readonly effectgraphRawCpu: number | null;
  /** three.js / raw. */
  readonly threeRaw: number | null;
  /** effectgraph / three.js. */
  readonly effectgraphThree: number | null;
}

/** Everything one `npm run bench` measured. */
export interface BenchResults {
  readonly date: string;
  readonly durationSeconds: number;
  readonly machine: MachineFacts;
  readonly settings: RunSettings;
  readonly runs: readonly SceneRun[];
  readonly ratios: readonly PeerRatio[];
  readonly knobs: readonly KnobRun[];
  readonly skipped: readonly SkippedKnobValue[];
}

/** Ratios per scene and backend, from runs of the same run. */
export function peerRatios(runs: readonly SceneRun[]): PeerRatio[] {
  const ratios: PeerRatio[] = [];
  for (const eg of runs.filter((r) => r.renderer === 'effectgraph')) {
    const peerRun = (name: RendererName) =>
      runs.find((r) => r.backend === eg.backend && r.renderer === name && r.scene === eg.scene);
    const peer = (name: RendererName) => peerRun(name)?.median ?? null;
    const raw = peer('raw'),
      three = peer('three');
    const rawCpu = peerRun('raw')?.cpuMedian;
    ratios.push({
      scene: eg.scene,
      backend: eg.backend,
      effectgraphMedian: eg.median,
      rawMedian: raw,
      threeMedian: three,
      effectgraphRaw: raw === null ? null : eg.median / raw,
      effectgraphRawCpu: rawCpu === undefined || eg.cpuMedian === undefined ? null : eg.cpuMedian / rawCpu,
      threeRaw: raw === null || three === null ? null : three / raw,
      effectgraphThree: three === null ? null : eg.median / three,
    });
  }
  return ratios;
}

/** A ratio as the reports print it. */
export const ratioText = (r: number | null): string => (r === null ? '—' : `${r.toFixed(2)}×`);

const ms = (n: number): string => n.toFixed(n < 10 ? 2 : 1);
const kib = (bytes: number): string => `${(bytes / 1024).toFixed(0)} KiB`;

function table(header: readonly string[], rows: readonly (readonly string[])[]): string {
  const line = (cells: readonly string[]) => `| ${cells.join(' | ')} |`;
  return [line(header), line(header.map(() => '---')), ...rows.map(line)].join('\n');
}

/** The Markdown report: machine, frame times per scene, peer ratios, quality knobs. */
export function markdownReport(results: BenchResults): string {
  const { machine, settings } = results;
  const out: string[] = [
    `Measured ${results.date} in ${results.durationSeconds.toFixed(0)} s${settings.quick ? ' (--quick)' : ''}; ` +
      `${machine.cpus} CPUs (${machine.cpuModel}), Node ${machine.node}, ${machine.platform}.`,
    '',
    ...machine.backends.map((b) => `- **${b.backend}**: ${b.renderer} (${b.version})`),
    '',
    `${settings.width}×${settings.height}; ${settings.warmup} warm-up frames, then ${settings.rounds} rounds × ${settings.framesPerRound} frames ` +
      'per renderer, interleaved; each frame ends with a 1-pixel readPixels.',
    '',
    '### Frame time per scene',
    '',
    table(
      [
        'scene',
        'backend',
        'renderer',
        'median ms',
        'p90 ms',
        'passes',
        'draw calls',
        'programs',
        'GPU memory',
        'triangles',
      ],
      results.runs.map((r) => [
        r.scene,
        r.backend,
        r.renderer,
        ms(r.median),
        ms(r.p90),
        String(r.passes),
        String(r.drawCalls),
        String(r.programs),
        `${kib(r.gpuBytes)}${r.renderer === 'three' ? ' ¹' : ''}`,
        String(r.triangles),
      ]),
    ),
    '',
    '¹ three.js reports no byte counts; this is the vertex and index data of its geometries (`renderer.info.memory.geometries` counts them).',
    '',
  ];
  if (results.ratios.length > 0) {
    out.push(
      '### Ratios against the raw WebGL2 loop, measured interleaved in the same run',
      '',
      table(
        [
          'scene',
          'backend',
          'effectgraph median ms',
          'raw median ms',
          'three.js median ms',
          'effectgraph / raw',
          'effectgraph / raw, process CPU ³',
          'three.js / raw',
          'effectgraph / three.js',
        ],
        results.ratios.map((r) => [
          r.scene,
          r.backend,
          ms(r.effectgraphMedian),
          r.rawMedian === null ? '—' : ms(r.rawMedian),
          r.threeMedian === null ? '—' : ms(r.threeMedian),
          ratioText(r.effectgraphRaw),
          ratioText(r.effectgraphRawCpu),
          ratioText(r.threeRaw),
          ratioText(r.effectgraphThree),
        ]),
      ),
      '',
      "³ headless-gl: medians of the process's CPU time per frame (llvmpipe rasterises on threads of the process), which other jobs of a shared machine do not stretch as they do the wall time.",
      '',
    );
  }
  if (results.knobs.length > 0) {
    out.push(
      `### Quality knobs (scene ${settings.knobScene}, ${settings.knobWarmup} warm-up + ${settings.knobFrames} frames each)`,
      '',
      `Error against ${settings.errorReference}.`,
      '',
      table(
        [
          'technique',
          'knob',
          'value',
          'backend',
          'median ms',
          'p90 ms',
          'RMSE (0–255)',
          'mean ΔE',
          'pixels differing ²',
        ],
        results.knobs.map((k) => [
          k.technique,
          k.knob,
          k.value,
          k.backend,
          ms(k.median),
          ms(k.p90),
          k.rmse.toFixed(2),
          k.meanDeltaE.toFixed(3),
          `${(k.mismatchFraction * 100).toFixed(2)} %`,
        ]),
      ),
      '',
      '² pixelmatch t = 0.1, which excuses pixels it classifies as anti-aliasing: most edge error hides there, so RMSE and ΔE are the figures to read.',
      '',
      ...results.skipped.map((s) => `Not run: ${s.technique} ${s.knob}=${s.value} on ${s.backend} (${s.reason}).`),
      '',
    );
  }
  return out.join('\n');
}
