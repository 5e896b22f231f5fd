/**
 * OpenCSG timed in the same run as effectgraph's CSG (`node bench/run.mjs --csg-exact
 * --opencsg-peer PROGRAM`): after effectgraph's settings of each scene × camera (and
 * again after each repetition, `--peer-rounds N`), the bench starts an external
 * program that times OpenCSG natively on the same scene, camera and viewport, and
 * prints the two side by side, so that both see the same load of a shared machine.
 * The program links OpenCSG (GPL) and is therefore not part of this repository; it
 * speaks the JSON line protocol of docs/csg.md ("OpenCSG in the same run").
 */
import { spawnSync } from 'node:child_process';
import { accessSync, constants, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { compare, type ReferenceImage } from '../test/csg-reference.js';
import { summarize } from './frame-timer.js';

/** One scene × camera × setting timed by the peer program, with its depth checked against the ray tracer. */
export interface PeerRun {
  readonly round: number;
  readonly scene: string;
  readonly camera: string;
  readonly setting: string;
  readonly median: number;
  readonly frames: number;
  readonly samples: readonly number[];
  /** Pixels the peer's depth covers. */
  readonly covered: number;
  /** Coverage mismatch of the peer's depth against the ray tracer outside the 1-px band, fraction of all pixels. */
  readonly mismatch?: number;
  readonly maxDepthError?: number;
}

/** The part of an effectgraph run the side-by-side table needs. */
export interface OurRun {
  readonly scene: string;
  readonly camera: string;
  readonly setting: string;
  readonly median: number;
  readonly ran: string;
  /** Coverage mismatch of its image against the ray tracer, fraction of all pixels (unknown counts as matching). */
  readonly mismatch?: number;
}

/**
 * Each library's best setting of one scene × camera timed again by turns: the same two
 * settings every turn, so the ratio is free of the bias of picking, per library, the
 * luckiest of many settings' medians (not of the machine's noise, which each turn still has).
 */
export interface HeadToHead {
  readonly scene: string;
  readonly camera: string;
  /** effectgraph's best setting (the fastest explicit one whose coverage matched the ray tracer). */
  readonly ours: string;
  /** OpenCSG's best setting (the fastest explicit one whose coverage matched the ray tracer). */
  readonly theirs: string;
  /** Each turn: which library went first, effectgraph's median ms, and OpenCSG's run (median, samples, check). */
  readonly turns: readonly { readonly peerFirst: boolean; readonly ours: number; readonly theirs: PeerRun }[];
}

/** A peer run paired with effectgraph's runs of the same scene × camera just before it. */
interface Pair {
  readonly round: number;
  readonly scene: string;
  readonly camera: string;
  readonly ours: readonly OurRun[];
  readonly theirs: readonly PeerRun[];
}

/** Settings OpenCSG would need 35–74 s per frame for on the real Cuberack (its README); left to `--opencsg-peer-setting`. */
const cuberackPeerSettings = ['SCS+OQ', 'auto'];

/** Thrown when the peer program fails or breaks the line protocol. */
export class OpenCSGPeerError extends Error {
  override name = 'OpenCSGPeerError';
}

/** The external OpenCSG timer and everything it measured in this run. */
export class OpenCSGPeer {
  /** The peer's GL renderer, from its first line. */
  renderer = '';
  /** The peer's library name and version, from its first line. */
  library = '';
  readonly pairs: Pair[] = [];
  /** What {@link OpenCSGPeer.headToHead} timed, in order. */
  readonly headToHeads: HeadToHead[] = [];
  private depthDir = '';

  /**
   * @param program - path of the peer program.
   * @param scenesFile - the scenes.json the bench reads, passed on to the peer.
   * @param options.rounds - how often effectgraph and the peer alternate per scene × camera.
   * @param options.settings - the peer's settings to time (default: all that apply; on Cuberack SCS+OQ and auto).
   * @param options.headToHead - turns of {@link OpenCSGPeer.headToHead} per scene × camera (0: none).
   */
  constructor(
    readonly program: string,
    readonly scenesFile: string,
    readonly options: {
      readonly rounds: number;
      readonly frames: number;
      readonly settings?: readonly string[];
      readonly headToHead: number;
      readonly log: (line: string) => void;
    },
  ) {
    // Refused before effectgraph's first run, not after it.
    try {
      accessSync(program, constants.X_OK);
    } catch {
      throw new OpenCSGPeerError(`the OpenCSG peer "${program}" is not an executable file`);
    }
    this.depthDir = mkdtempSync(join(tmpdir(), 'opencsg-peer-'));
  }

  /**
   * `settings` `rounds` times over; after each round, the peer times the same scene
   * and camera, paired with the effectgraph runs appended to `runs` during that round.
   */
  *alternate<T>(
    settings: readonly T[],
    scene: string,
    camera: string,
    ref: ReferenceImage,
    runs: readonly OurRun[],
  ): Generator<T> {
    for (let round = 0; round < this.options.rounds; round++) {
      const start = runs.length;
      yield* settings;
      this.time(round, scene, camera, runs.slice(start), ref);
    }
  }

  /** Times `scene` at `camera` with the peer right after effectgraph's `ours`, and checks its depth against `ref`. */
  time(round: number, scene: string, camera: string, ours: readonly OurRun[], ref: ReferenceImage): void {
    const settings = this.options.settings ?? (scene === 'Cuberack' ? cuberackPeerSettings : []);
    const theirs = this.run(round, `round ${round + 1}`, scene, camera, settings, ref);
    this.pairs.push({ round, scene, camera, ours, theirs });
  }

  /** OpenCSG's fastest explicit setting on `scene` at `camera` over this run's rounds whose coverage matched, if any. */
  bestSetting(scene: string, camera: string): string | undefined {
    const runs = this.pairs.filter((p) => p.scene === scene && p.camera === camera).flatMap((p) => p.theirs);
    return bestExplicit(runs)?.setting;
  }

  /**
   * Times effectgraph's `ours` setting (by `timeOurs`, which returns its median ms and
   * throws where its image is wrong) and OpenCSG's `theirs` by turns, `options.headToHead`
   * turns, each going first every other turn; appends the result to {@link headToHeads}.
   * Throws an {@link OpenCSGPeerError} where OpenCSG's coverage stops matching.
   */
  headToHead(
    scene: string,
    camera: string,
    ours: string,
    theirs: string,
    ref: ReferenceImage,
    timeOurs: () => number,
  ): HeadToHead {
    const turns: HeadToHead['turns'][number][] = [];
    const peerRun = (turn: number) => {
      const run = this.run(turn, `turn ${turn + 1}`, scene, camera, [theirs], ref).find((r) => r.setting === theirs);
      if (!run) throw new OpenCSGPeerError(`the OpenCSG peer did not time ${theirs} on ${scene} ${camera}`);
      if (!matches(run))
        throw new OpenCSGPeerError(`OpenCSG's ${theirs} on ${scene} ${camera} no longer matched the ray tracer`);
      return run;
    };
    for (let turn = 0; turn < this.options.headToHead; turn++) {
      const peerFirst = turn % 2 === 1;
      const before = peerFirst ? peerRun(turn) : undefined;
      const mine = timeOurs();
      turns.push({ peerFirst, ours: mine, theirs: before ?? peerRun(turn) });
    }
    const result = { scene, camera, ours, theirs, turns };
    this.headToHeads.push(result);
    return result;
  }

  /**
   * One start of the peer program: `settings` (all that apply if empty) on `scene` at
   * `camera`, depth checked against `ref`; `what` names the start in the log.
   */
  private run(
    round: number,
    what: string,
    scene: string,
    camera: string,
    settings: readonly string[],
    ref: ReferenceImage,
  ): PeerRun[] {
    const args = [
      '--scenes',
      this.scenesFile,
      '--scene',
      scene,
      '--camera',
      camera,
      '--frames',
      String(this.options.frames),
      '--depth-out',
      `${this.depthDir}/`,
      ...settings.flatMap((s) => ['--setting', s]),
    ];
    // The peer is timed on the same software rasteriser as headless-gl (Mesa llvmpipe).
    const env = { ...process.env, LIBGL_ALWAYS_SOFTWARE: '1', GALLIUM_DRIVER: 'llvmpipe' };
    const [cmd, cmdArgs] = process.env.DISPLAY
      ? [this.program, args]
      : ['xvfb-run', ['-a', '-s', '-screen 0 1024x768x24', this.program, ...args]];
    const result = spawnSync(cmd, cmdArgs, { env, encoding: 'utf8', maxBuffer: 64 * 1024 * 1024 });
    if (result.error)
      throw new OpenCSGPeerError(`cannot start the OpenCSG peer "${this.program}": ${result.error.message}`);
    if (result.status !== 0)
      throw new OpenCSGPeerError(
        `the OpenCSG peer "${this.program}" failed on ${scene} ${camera} (exit ${result.status}): ${result.stderr.trim()}`,
      );
    const lines = result.stdout
      .split('\n')
      .filter((l) => l.trim() !== '')
      .map((l) => {
        try {
          return JSON.parse(l) as Record<string, unknown>;
        } catch {
          throw new OpenCSGPeerError(`the OpenCSG peer printed a line that is not JSON: ${l.slice(0, 200)}`);
        }
      });
    const head = lines[0];
    if (head?.type !== 'peer' || typeof head.renderer !== 'string')
      throw new OpenCSGPeerError('the OpenCSG peer must print {"type":"peer","renderer":…} first');
    // Timed on anything but llvmpipe, the ratio to headless-gl would compare rasterisers, not libraries.
    if (!head.renderer.includes('llvmpipe'))
      throw new OpenCSGPeerError(`the OpenCSG peer runs on "${head.renderer}", not Mesa llvmpipe as headless-gl does`);
    this.renderer = head.renderer;
    this.library = typeof head.library === 'string' ? head.library : 'OpenCSG';
    const theirs: PeerRun[] = [];
    for (const line of lines.slice(1)) {
      if (line.type !== 'run') continue;
      const { setting, median, frames, samples, covered, depthFile } = line;
      if (typeof setting !== 'string' || typeof median !== 'number' || typeof frames !== 'number')
        throw new OpenCSGPeerError(
          `a run line of the OpenCSG peer lacks setting, median or frames: ${JSON.stringify(line)}`,
        );
      let check: { mismatch: number; maxDepthError: number } | undefined;
      if (typeof depthFile === 'string') {
        const c = compare(encodeDepth(readFileSync(depthFile), ref.width * ref.height), ref);
        check = { mismatch: c.mismatch, maxDepthError: c.maxDepthError };
      }
      const run: PeerRun = {
        round,
        scene,
        camera,
        setting,
        median,
        frames,
        samples: Array.isArray(samples) ? (samples as number[]) : [],
        covered: typeof covered === 'number' ? covered : Number.NaN,
        ...check,
      };
      theirs.push(run);
      this.options.log(
        `opencsg-peer ${scene} ${camera} ${setting} (${what}): ${median.toFixed(1)} ms (${frames} frames), ${run.covered} px covered${check ? `, mismatch ${(check.mismatch * 100).toFixed(3)} %, depth error ${check.maxDepthError.toExponential(1)}` : ''}`,
      );
    }
    if (theirs.length === 0) throw new OpenCSGPeerError(`the OpenCSG peer timed nothing on ${scene} ${camera}`);
    return theirs;
  }

  /** Removes the peer's depth dumps. */
  dispose(): void {
    rmSync(this.depthDir, { recursive: true, force: true });
  }

  /**
   * The side-by-side table: per scene × camera and round, each library's best explicit
   * setting and its `auto`, their ratio, and the ratio to OpenCSG's figure from another run.
   */
  markdown(figures: Readonly<Record<string, { ms: number; setting: string }>>, load: readonly number[]): string {
    const lines = [
      `# effectgraph (headless-gl) and ${this.library} (native) in the same run on ${this.renderer}, 512² (load ${load.map((l) => l.toFixed(1)).join(' → ')})`,
      '',
      "Per scene × camera, effectgraph and OpenCSG alternate (effectgraph, OpenCSG, effectgraph, OpenCSG, …); best = the fastest explicit setting whose image matches the ray-traced CSG depth (≤ 0.1 % mismatch outside the 1-px band), `auto` = each library's automatic choice (effectgraph: the faster of `auto` and `auto+OQ`).",
      '',
      'effectgraph settings marked "in transfer" shade each product during its visibility transfer, with no EQUAL pass after it; "EQUAL pass" is the best of the others, which shade as OpenCSG\'s frame does.',
      '',
      '| scene | camera | round | effectgraph best ms | effectgraph auto ms | OpenCSG best ms | OpenCSG auto ms | best / OpenCSG best (same run) | EQUAL pass best / OpenCSG best | OpenCSG mismatch % | OpenCSG figure of another run | best / that figure |',
      '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |',
    ];
    for (const p of this.pairs) {
      const ourBest = bestExplicit(p.ours);
      const ourBestEqual = bestExplicit(p.ours.filter((r) => !r.setting.endsWith(' in transfer')));
      const ourAuto = fastest(p.ours.filter((r) => r.setting.startsWith('auto') && matches(r)));
      const theirBest = bestExplicit(p.theirs);
      const theirAuto = p.theirs.find((r) => r.setting === 'auto');
      const figure = figures[p.scene];
      const cell = (r: { median: number; setting: string } | undefined) =>
        r ? `${r.median.toFixed(1)} (${r.setting})` : '-';
      lines.push(
        `| ${p.scene} | ${p.camera} | ${p.round + 1} | ${cell(ourBest)} | ${cell(ourAuto)} | ${cell(theirBest)} | ${cell(theirAuto)} | ${ourBest && theirBest ? (ourBest.median / theirBest.median).toFixed(2) : '-'} | ${ourBestEqual && theirBest ? (ourBestEqual.median / theirBest.median).toFixed(2) : '-'} | ${theirBest?.mismatch !== undefined ? (theirBest.mismatch * 100).toFixed(3) : '-'} | ${figure ? `${figure.ms} (${figure.setting})` : '-'} | ${ourBest && figure ? (ourBest.median / figure.ms).toFixed(2) : '-'} |`,
      );
    }
    if (this.headToHeads.length > 0) {
      lines.push(
        '',
        "Head to head: each library's best setting of the rounds above, timed again by turns (each going first every other turn), so the ratio is free of picking each library's luckiest of many settings' medians; each turn still has the machine's noise.",
        '',
        '| scene | camera | effectgraph setting | OpenCSG setting | turns | effectgraph median ms | OpenCSG median ms | ratio per turn, median (min–max) |',
        '| --- | --- | --- | --- | ---: | ---: | ---: | --- |',
      );
      for (const h of this.headToHeads) {
        const ratios = h.turns.map((t) => t.ours / t.theirs.median).sort((a, b) => a - b);
        lines.push(
          `| ${h.scene} | ${h.camera} | ${h.ours} | ${h.theirs} | ${h.turns.length} | ${summarize(h.turns.map((t) => t.ours)).median.toFixed(1)} | ${summarize(h.turns.map((t) => t.theirs.median)).median.toFixed(1)} | ${summarize(ratios).median.toFixed(2)} (${ratios[0]!.toFixed(2)}–${ratios[ratios.length - 1]!.toFixed(2)}) |`,
        );
      }
    }
    lines.push(
      '',
      '| scene | camera | round | OpenCSG setting | median ms | frames | covered px | mismatch % | max depth error |',
    );
    lines.push('| --- | --- | --- | --- | --- | --- | --- | --- | --- |');
    for (const p of this.pairs)
      for (const r of p.theirs)
        lines.push(
          `| ${r.scene} | ${r.camera} | ${r.round + 1} | ${r.setting} | ${r.median.toFixed(1)} | ${r.frames} | ${r.covered} | ${r.mismatch !== undefined ? (r.mismatch * 100).toFixed(3) : '-'} | ${r.maxDepthError?.toExponential(1) ?? '-'} |`,
        );
    return lines.join('\n');
  }

  /** What the JSON result file holds. */
  toJSON(): object {
    return {
      program: this.program,
      library: this.library,
      renderer: this.renderer,
      pairs: this.pairs,
      headToHeads: this.headToHeads,
    };
  }
}

/** Whether a run's image matches the reference within the tests' tolerance (unknown counts as matching). */
function matches(run: { mismatch?: number }): boolean {
  return run.mismatch === undefined || run.mismatch <= 0.001;
}

/**
 * A library's best: the fastest explicit (not `auto`) setting whose image matches; a
 * setting whose image is wrong (SCS on concave primitives) is no one's best.
 */
export function bestExplicit<T extends { median: number; setting: string; mismatch?: number }>(
  runs: readonly T[],
): T | undefined {
  return fastest(runs.filter((r) => !r.setting.startsWith('auto') && matches(r)));
}

function fastest<T extends { median: number }>(runs: readonly T[]): T | undefined {
  return runs.reduce<T | undefined>((a, b) => (a === undefined || b.median < a.median ? b : a), undefined);
}

/** The peer's float32 window depths (bottom row first) in the bench's RGBA depth encoding, alpha 0 where nothing was drawn. */
function encodeDepth(bytes: Buffer, pixels: number): Uint8Array {
  if (bytes.length !== pixels * 4)
    throw new OpenCSGPeerError(`the OpenCSG peer's depth dump has ${bytes.length} bytes, not ${pixels * 4}`);
  // A copy: a Buffer's offset need not be a multiple of 4.
  const depth = new Float32Array(new Uint8Array(bytes).buffer);
  const out = new Uint8Array(pixels * 4);
  for (let i = 0; i < pixels; i++) {
    const z = depth[i]!;
    const d = Math.round(z * 16777215);
    out[i * 4] = (d >> 16) & 255;
    out[i * 4 + 1] = (d >> 8) & 255;
    out[i * 4 + 2] = d & 255;
    out[i * 4 + 3] = z < 1 ? 255 : 0;
  }
  return out;
}
