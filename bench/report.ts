/** The benchmark's results as data (latest.json) and as Markdown tables (latest.md). */
import type { BackendInfo, KnobRun, SceneRun, SkippedKnobValue } from './records.js';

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

/** effectgraph / three.js on one scene in one Chromium session. */
export interface PeerRatio {
  readonly scene: string;
  readonly effectgraphMedian: number;
  readonly threeMedian: number;
  readonly medianRatio: number;
  readonly p90Ratio: number;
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

/** Ratios of effectgraph to three.js per scene, from the Chromium runs. */
export function peerRatios(runs: readonly SceneRun[]): PeerRatio[] {
  const ratios: PeerRatio[] = [];
  for (const eg of runs.filter((r) => r.backend === 'chromium' && r.renderer === 'effectgraph')) {
    const three = runs.find((r) => r.backend === 'chromium' && r.renderer === 'three' && r.scene === eg.scene);
    if (!three) continue;
    ratios.push({
      scene: eg.scene,
      effectgraphMedian: eg.median,
      threeMedian: three.median,
      medianRatio: eg.median / three.median,
      p90Ratio: eg.p90 / three.p90,
    });
  }
  return ratios;
}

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
      '### effectgraph / three.js in the same Chromium session',
      '',
      table(
        ['scene', 'effectgraph median ms', 'three.js median ms', 'ratio (median)', 'ratio (p90)'],
        results.ratios.map((r) => [
          r.scene,
          ms(r.effectgraphMedian),
          ms(r.threeMedian),
          `${r.medianRatio.toFixed(2)}×`,
          `${r.p90Ratio.toFixed(2)}×`,
        ]),
      ),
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
