/**
 * `npm run bench` (issue 3): times every benchmark scene on headless-gl and in
 * Chromium, effectgraph side by side with three.js in Chromium, runs the quality
 * knobs against a reference image, and writes bench/results/latest.{json,md} and
 * error-vs-time.svg. Started by bench/run.mjs, which provides the X display.
 *
 * Flags: --quick (fewer frames), --scene NAME, --backend node|chromium, --skip-knobs (scenes only); --csg runs only
 * the CSG benchmark (bench/csg-bench.ts) and writes bench/results/csg.{json,md}, csg-scaling.svg;
 * --skinning runs only the skinning benchmark (bench/skinning-bench.ts: animated skinned bars with a
 * shadow against three.js in Chromium) and writes bench/results/skinning.{json,md};
 * --pbr runs only the PBR benchmark (bench/pbr-bench.ts: Blinn-Phong, PBRShading and three.js's
 * MeshStandardMaterial, with and without an environment light) and writes bench/results/pbr.{json,md};
 * --pbr --profile runs the PBR program's A/B profile instead (bench/pbr-profile-bench.ts, --variant NAME to pick
 * variants) and writes bench/results/pbr-profile.{json,md};
 * --shadows runs only the shadow benchmark (bench/shadow-bench.ts) and writes
 * bench/results/shadows.{json,md}; --mirrors runs only the mirror benchmark (bench/mirror-bench.ts) and
 * writes bench/results/mirrors.{json,md}; --transparency runs only the transparency benchmark
 * (bench/transparency-bench.ts) and writes bench/results/transparency.{json,md}; --global runs only
 * the global-effect benchmark (bench/global-bench.ts: depth of field and supersampling, error
 * against time) and writes bench/results/global.{json,md}; --combo runs only the combo benchmark (bench/combo-bench.ts:
 * shadows + mirror + highlight + transparency against three.js in Chromium) and writes bench/results/combo.{json,md}, combo-subsets.svg; --culling runs only the culling benchmark
 * (bench/culling-bench.ts: a 10 000-object walkthrough with culling off, on, and on with the bounds
 * hierarchy) and writes bench/results/culling.{json,md}; --csg-exact runs only OpenCSG's exact scenes on
 * headless-gl (bench/csg-exact-bench.ts; --opencsg-scenes FILE, default ../shared/benchmarks/opencsg-scenes/scenes.json,
 * --scene NAME to pick scenes, --backend chromium to time them in Chromium instead) and writes
 * bench/results/csg-exact.{json,md} (Chromium: csg-exact-chromium.{json,md}); with --backend node --backend chromium
 * it times grid-25 and each scene's candidate settings on both backends interleaved and prints the Chromium /
 * headless-gl ratio against grid-25's (bench/csg-backend-ratio.ts, bench/results/csg-backend-ratio.{json,md}); with
 * --csg-setting LABEL only those settings, --csg-shading equal|in-transfer only that shading (default both: the EQUAL
 * pass after renderCSG, and renderCSG's `shade` colouring each product during its visibility transfer);
 * with --opencsg-peer PROGRAM it also times OpenCSG natively with that external program after each scene × camera
 * (bench/opencsg-peer.ts; --peer-rounds N alternations, default 2; --opencsg-peer-setting LABEL to pick the peer's
 * settings; then --peer-head-to-head N turns, default 6, of each library's best setting timed against the other's) and writes bench/results/csg-opencsg-peer.{json,md}; --profile runs only the A/B profile (bench/profile-bench.ts, --variant NAME to pick variants besides the bare loop:
 * the raw loop with each suspect of effectgraph's frame switched on alone) and writes bench/results/profile.{json,md}.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { measureDifference, writePng } from '../test/helpers/image-compare.js';
import { colorError } from '../test/reference/metrics.js';
import type { BenchBackend } from './backend.js';
import { openChromiumBackend } from './chromium-backend.js';
import { writeComboBench } from './combo-bench.js';
import { writeCsgBench } from './csg-bench.js';
import { writeCsgBackendRatio } from './csg-backend-ratio.js';
import { openCSGBest, writeCsgExactBench } from './csg-exact-bench.js';
import { csgShadings, type CsgShading } from './csg-scenes.js';
import { writeMirrorBench } from './mirror-bench.js';
import { OpenCSGPeer } from './opencsg-peer.js';
import { writeGlobalBench } from './global-bench.js';
import { writeCullingBench } from './culling-bench.js';
import { summarize } from './frame-timer.js';
import { setupOf, standardRendererQuality, type FrameSetup, type TechniqueQuality } from './knobs.js';
import { openNodeBackend } from './node-backend.js';
import { errorVsTimeSvg } from './plot.js';
import { writePbrBench } from './pbr-bench.js';
import { writePbrProfileBench } from './pbr-profile-bench.js';
import { writeProfileBench } from './profile-bench.js';
import { writeCpuProfileBench } from './cpu-profile-bench.js';
import type { Backend, BackendInfo, KnobRun, SceneRun, SkippedKnobValue } from './records.js';
import { markdownReport, peerRatios, ratioText, type BenchResults, type RunSettings } from './report.js';
import { benchScene, benchScenes } from './scenes.js';
import { writeShadowBench } from './shadow-bench.js';
import { writeSkinningBench } from './skinning-bench.js';
import { writeTransparencyBench } from './transparency-bench.js';

const resultsDir = join(dirname(fileURLToPath(import.meta.url)), 'results');
const backendNames: readonly Backend[] = ['node', 'chromium'];

const { values: flags } = parseArgs({
  options: {
    quick: { type: 'boolean', default: false },
    scene: { type: 'string', multiple: true },
    variant: { type: 'string', multiple: true },
    backend: { type: 'string', multiple: true },
    csg: { type: 'boolean', default: false },
    'csg-exact': { type: 'boolean', default: false },
    'opencsg-scenes': { type: 'string' },
    'csg-setting': { type: 'string', multiple: true },
    'csg-shading': { type: 'string', multiple: true },
    'opencsg-peer': { type: 'string' },
    'opencsg-peer-setting': { type: 'string', multiple: true },
    'peer-rounds': { type: 'string' },
    'peer-head-to-head': { type: 'string' },
    shadows: { type: 'boolean', default: false },
    skinning: { type: 'boolean', default: false },
    pbr: { type: 'boolean', default: false },
    mirrors: { type: 'boolean', default: false },
    transparency: { type: 'boolean', default: false },
    global: { type: 'boolean', default: false },
    combo: { type: 'boolean', default: false },
    culling: { type: 'boolean', default: false },
    profile: { type: 'boolean', default: false },
    'cpu-profile': { type: 'boolean', default: false },
    'skip-knobs': { type: 'boolean', default: false },
  },
  strict: true,
});

const log = (line: string) => console.log(`[bench] ${line}`);

// OpenCSG's exact scenes on headless-gl, or in Chromium with --backend chromium (bench/csg-exact-bench.ts); its scenes are named as in their data.
if (flags['csg-exact']) {
  const file =
    flags['opencsg-scenes'] ??
    join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'shared', 'benchmarks', 'opencsg-scenes', 'scenes.json');
  const backends = (flags.backend ?? ['node']) as Backend[];
  const peerProgram = flags['opencsg-peer'];
  if (peerProgram && backends.some((b) => b !== 'node'))
    throw new Error(
      '--opencsg-peer times OpenCSG against headless-gl only (both on Mesa llvmpipe); leave out --backend chromium',
    );
  const rounds = Number(flags['peer-rounds'] ?? 2);
  if (!Number.isInteger(rounds) || rounds < 1)
    throw new Error(`--peer-rounds "${flags['peer-rounds']}" is not a positive integer`);
  // Even by default, so each library goes first equally often.
  const headToHeadFlag = flags['peer-head-to-head'] ?? '6';
  if (!/^\d+$/.test(headToHeadFlag)) throw new Error(`--peer-head-to-head "${headToHeadFlag}" is not a whole number`);
  const headToHead = Number(headToHeadFlag);
  const peer = peerProgram
    ? new OpenCSGPeer(peerProgram, file, {
        rounds,
        headToHead,
        frames: flags.quick ? 3 : 7,
        ...(flags['opencsg-peer-setting'] ? { settings: flags['opencsg-peer-setting'] } : {}),
        log,
      })
    : undefined;
  for (const backend of backends) {
    if (!backendNames.includes(backend)) throw new Error(`unknown --backend "${backend}"; use node or chromium`);
  }
  const shadings = flags['csg-shading'] as CsgShading[] | undefined;
  for (const shading of shadings ?? []) {
    if (!csgShadings.includes(shading))
      throw new Error(`unknown --csg-shading "${shading}"; use ${csgShadings.join(' or ')}`);
  }
  // Both backends: the interleaved Chromium / headless-gl ratio against grid-25's (bench/csg-backend-ratio.ts).
  if (backends.includes('node') && backends.includes('chromium')) {
    if (peerProgram) throw new Error('--opencsg-peer times headless-gl only; give one --backend node');
    const files = await writeCsgBackendRatio(resultsDir, {
      file,
      quick: flags.quick,
      ...(flags.scene ? { scenes: flags.scene } : {}),
      ...(flags['csg-setting'] ? { settings: flags['csg-setting'] } : {}),
      ...(shadings ? { shadings } : {}),
      log,
    });
    log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
    process.exit(0);
  }
  try {
    for (const backend of backends) {
      const load = [loadavg()[0]!];
      const files = await writeCsgExactBench(resultsDir, {
        file,
        quick: flags.quick,
        ...(flags.scene ? { scenes: flags.scene } : {}),
        ...(flags['csg-setting'] ? { settings: flags['csg-setting'] } : {}),
        ...(shadings ? { shadings } : {}),
        backend,
        ...(peer ? { peer } : {}),
        log,
      });
      if (peer) {
        load.push(loadavg()[0]!);
        const markdown = peer.markdown(openCSGBest, load);
        log(`\n${markdown}`);
        const base = join(resultsDir, 'csg-opencsg-peer');
        writeFileSync(`${base}.json`, `${JSON.stringify({ load, ...peer.toJSON() }, null, 2)}\n`);
        writeFileSync(`${base}.md`, `${markdown}\n`);
        files.push(`${base}.json`, `${base}.md`);
      }
      log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
    }
  } finally {
    peer?.dispose();
  }
  process.exit(0);
}
const scenes = flags.scene ?? [...benchScenes.keys()];
for (const s of scenes) {
  if (!benchScenes.has(s)) throw new Error(`unknown --scene "${s}"; known: ${[...benchScenes.keys()].join(', ')}`);
}
const backends = (flags.backend ?? backendNames) as Backend[];
for (const b of backends) {
  if (!backendNames.includes(b)) throw new Error(`unknown --backend "${b}"; use node or chromium`);
}

// The CSG benchmark alone (bench/csg-bench.ts): 430-730 s on both backends, too long to join the default run.
if (flags.csg) {
  const files = await writeCsgBench(resultsDir, { quick: flags.quick, backends, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The shadow benchmark alone (bench/shadow-bench.ts): 5–10 min with soft shadow maps, too long to join the default run.
if (flags.shadows) {
  const files = await writeShadowBench(resultsDir, { quick: flags.quick, backends, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The skinning benchmark alone (bench/skinning-bench.ts): Chromium only, 1–3 min.
if (flags.skinning) {
  const files = await writeSkinningBench(resultsDir, { quick: flags.quick, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The PBR program's A/B profile (bench/pbr-profile-bench.ts): Chromium, then headless-gl, 5–12 min (--backend picks one).
if (flags.pbr && flags.profile) {
  const files = await writePbrProfileBench(resultsDir, {
    quick: flags.quick,
    backends,
    ...(flags.variant ? { variants: flags.variant } : {}),
    log,
  });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The PBR benchmark alone (bench/pbr-bench.ts): Chromium, then headless-gl, 2–4 min (--backend picks one).
if (flags.pbr) {
  const files = await writePbrBench(resultsDir, { quick: flags.quick, backends, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The mirror benchmark alone (bench/mirror-bench.ts): 1–2 min, kept out of the default run like --shadows.
if (flags.mirrors) {
  const files = await writeMirrorBench(resultsDir, { quick: flags.quick, backends, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The transparency benchmark alone (bench/transparency-bench.ts): 1–2 min on both backends.
if (flags.transparency) {
  const files = await writeTransparencyBench(resultsDir, { quick: flags.quick, backends, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The global-effect benchmark alone (bench/global-bench.ts): about a minute, headless-gl only.
if (flags.global) {
  const files = await writeGlobalBench(resultsDir, { quick: flags.quick, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The combo benchmark alone (bench/combo-bench.ts): 2–4 min, Chromium only (three.js runs there).
if (flags.combo) {
  const files = await writeComboBench(resultsDir, { quick: flags.quick, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The A/B profile alone (bench/profile-bench.ts): the raw loop with each suspect of effectgraph's frame, 2–4 min.
if (flags.profile) {
  const files = await writeProfileBench(resultsDir, {
    quick: flags.quick,
    backends,
    scenes: flags.scene ?? ['grid-25', 'many-small'],
    ...(flags.variant ? { variants: flags.variant } : {}),
    log,
  });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// Where render() spends its CPU time in Chromium (bench/cpu-profile-bench.ts), against three.js's render().
if (flags['cpu-profile']) {
  const files = await writeCpuProfileBench(resultsDir, {
    quick: flags.quick,
    scenes: flags.scene ?? ['grid-25', 'many-small'],
    log,
  });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// The culling benchmark alone (bench/culling-bench.ts): about a minute, headless-gl only.
if (flags.culling) {
  const files = await writeCullingBench(resultsDir, { quick: flags.quick, log });
  log(`wrote ${files.map((f) => relative(process.cwd(), f)).join(', ')}`);
  process.exit(0);
}

// Full: 30 timed frames per renderer and scene, 10 per knob value; the whole run stays
// under ~3 minutes on 2 cores. Quick is a smoke run.
const settings: RunSettings = {
  quick: flags.quick,
  width: 512,
  height: 512,
  warmup: flags.quick ? 2 : 5,
  rounds: flags.quick ? 2 : 6,
  framesPerRound: flags.quick ? 3 : 5,
  knobScene: scenes.includes('grid-25') ? 'grid-25' : scenes[0]!,
  knobWarmup: flags.quick ? 1 : 2,
  knobFrames: flags.quick ? 3 : 10,
  errorReference:
    'the highest-quality setting on the same backend (4× supersampling, box-filtered), with the ' +
    'colour metrics of test/reference/metrics.ts; the ray-traced reference image is not wired in yet',
};

const sameSetup = (a: FrameSetup, b: FrameSetup) => a.antialias === b.antialias && a.supersample === b.supersample;

/**
 * Fraction of pixels that differ from the background by more than 4/255: a renderer
 * that fails silently draws nothing very fast, and its time must not be reported.
 */
function coverage(data: Uint8Array, background: readonly number[]): number {
  const bg = background.map((c) => Math.round(c * 255));
  let covered = 0;
  for (let i = 0; i < data.length; i += 4) {
    if ([0, 1, 2].some((c) => Math.abs(data[i + c]! - bg[c]!) > 4)) covered++;
  }
  return covered / (data.length / 4);
}

async function timeScenes(backend: BenchBackend): Promise<SceneRun[]> {
  const runs: SceneRun[] = [];
  for (const scene of scenes) {
    const timings = await backend.timeScene({
      scene,
      width: settings.width,
      height: settings.height,
      warmup: settings.warmup,
      rounds: settings.rounds,
      framesPerRound: settings.framesPerRound,
      renderers: backend.renderers,
    });
    const images = new Map(timings.map((t) => [t.renderer, new Uint8Array(Buffer.from(t.image, 'base64'))]));
    for (const [renderer, data] of images) {
      writePng(join(resultsDir, 'images', `${backend.info.backend}-${scene}-${renderer}.png`), {
        width: settings.width,
        height: settings.height,
        data,
      });
      const covered = coverage(data, benchScene(scene).background);
      if (covered < 0.05)
        throw new Error(
          `${renderer} drew almost nothing of ${scene} on ${backend.info.backend} (${(covered * 100).toFixed(1)} % of the pixels); its times would be meaningless`,
        );
    }
    const eg = images.get('effectgraph'),
      three = images.get('three'),
      raw = images.get('raw');
    const rmse = (a: Uint8Array, b: Uint8Array) =>
      measureDifference(
        { width: settings.width, height: settings.height, data: a },
        { width: settings.width, height: settings.height, data: b },
      ).rmse;
    if (eg && three)
      log(
        `${backend.info.backend} ${scene}: effectgraph vs three.js image RMSE ${rmse(eg, three).toFixed(1)}/255 (same geometry and lights; specular terms differ)`,
      );
    if (eg && raw) {
      // The raw loop does the same work only if it draws the same image.
      const d = rmse(eg, raw);
      log(`${backend.info.backend} ${scene}: effectgraph vs raw loop image RMSE ${d.toFixed(2)}/255`);
      if (d > 4)
        throw new Error(
          `the raw loop's image of ${scene} on ${backend.info.backend} differs from effectgraph's (RMSE ${d.toFixed(2)}/255): it does not do the same work`,
        );
    }
    for (const t of timings) {
      const run: SceneRun = {
        scene,
        backend: backend.info.backend,
        renderer: t.renderer,
        width: settings.width,
        height: settings.height,
        ...summarize(t.samples),
        ...(t.cpuSamples ? { cpuMedian: summarize(t.cpuSamples).median } : {}),
        ...t.figures,
      };
      log(
        `${backend.info.backend} ${scene} ${t.renderer}: median ${run.median.toFixed(1)} ms, p90 ${run.p90.toFixed(1)} ms${run.cpuMedian === undefined ? '' : `, process CPU ${run.cpuMedian.toFixed(1)} ms`}, ${run.drawCalls} draws, ${run.triangles} triangles`,
      );
      runs.push(run);
    }
  }
  return runs;
}

const skipped: SkippedKnobValue[] = [];

/** Why `backend` cannot render `setup`, or null when it can. */
function unsupported(backend: BenchBackend, setup: FrameSetup): string | null {
  if (setup.antialias && !backend.info.multisample)
    return 'a context asked for antialias gets no multisampled drawing buffer here';
  return null;
}

async function runKnobs(backend: BenchBackend, quality: TechniqueQuality): Promise<KnobRun[]> {
  const request = (setup: FrameSetup) => ({
    scene: settings.knobScene,
    width: settings.width,
    height: settings.height,
    setup,
    warmup: settings.knobWarmup,
    frames: settings.knobFrames,
  });
  const measured = [];
  for (const knob of quality.knobs) {
    for (const value of knob.values) {
      const setup = setupOf(quality, value);
      const reason = unsupported(backend, setup);
      if (reason) {
        skipped.push({
          technique: quality.technique,
          knob: knob.name,
          value: value.label,
          backend: backend.info.backend,
          reason,
        });
        log(`${backend.info.backend} ${quality.technique} ${knob.name}=${value.label}: skipped, ${reason}`);
        continue;
      }
      measured.push({ knob: knob.name, value: value.label, setup, timing: await backend.timeKnob(request(setup)) });
    }
  }
  const reference =
    measured.find((m) => sameSetup(m.setup, quality.reference))?.timing.pixels ??
    (await backend.timeKnob({ ...request(quality.reference), warmup: 0, frames: 1 })).pixels;
  const referenceImage = { width: settings.width, height: settings.height, data: reference };
  return measured.map((m) => {
    const image = { width: settings.width, height: settings.height, data: m.timing.pixels };
    // Kept for looking at: the error figures alone do not show what kind of error it is.
    writePng(
      join(
        resultsDir,
        'images',
        `${backend.info.backend}-${quality.technique}-${m.knob}-${m.value.replace('×', 'x')}.png`,
      ),
      image,
    );
    const d = colorError(image, referenceImage, 0.1);
    const run: KnobRun = {
      technique: quality.technique,
      knob: m.knob,
      value: m.value,
      setup: m.setup,
      backend: backend.info.backend,
      scene: settings.knobScene,
      width: settings.width,
      height: settings.height,
      ...summarize(m.timing.samples),
      rmse: d.rmse,
      meanDeltaE: d.meanDeltaE,
      mismatchFraction: d.fraction,
    };
    log(
      `${backend.info.backend} ${quality.technique} ${m.knob}=${m.value}: median ${run.median.toFixed(1)} ms, RMSE ${run.rmse.toFixed(2)}, mean ΔE ${run.meanDeltaE.toFixed(3)}`,
    );
    return run;
  });
}

const opener: Record<Backend, () => Promise<BenchBackend>> = { node: openNodeBackend, chromium: openChromiumBackend };

const started = performance.now();
const runs: SceneRun[] = [];
const knobs: KnobRun[] = [];
const infos: BackendInfo[] = [];
for (const name of backends) {
  const backend = await opener[name]();
  try {
    log(`${name}: ${backend.info.renderer}`);
    infos.push(backend.info);
    runs.push(...(await timeScenes(backend)));
    if (!flags['skip-knobs']) knobs.push(...(await runKnobs(backend, standardRendererQuality)));
  } finally {
    await backend.close();
  }
}

const results: BenchResults = {
  date: new Date().toISOString(),
  durationSeconds: (performance.now() - started) / 1000,
  machine: {
    cpus: availableParallelism(),
    cpuModel: cpus()[0]?.model ?? 'unknown',
    node: process.version,
    platform: `${process.platform} ${process.arch}`,
    backends: infos,
  },
  settings,
  runs,
  ratios: peerRatios(runs),
  knobs,
  skipped,
};
mkdirSync(resultsDir, { recursive: true });
const written = [
  ['latest.json', `${JSON.stringify(results, null, 2)}\n`],
  ['latest.md', `${markdownReport(results)}\n`],
  ...(knobs.length === 0
    ? []
    : ([
        [
          'error-vs-time.svg',
          errorVsTimeSvg(
            knobs,
            `standard renderer, ${settings.knobScene} at ${settings.width}×${settings.height}: error vs frame time`,
          ),
        ],
      ] as const)),
] as const;
for (const [file, text] of written) writeFileSync(join(resultsDir, file), text);
for (const r of results.ratios)
  log(
    `${r.backend} ${r.scene}: effectgraph/raw ${ratioText(r.effectgraphRaw)}${r.effectgraphRawCpu === null ? '' : ` (process CPU ${ratioText(r.effectgraphRawCpu)})`}, three.js/raw ${ratioText(r.threeRaw)}, effectgraph/three.js ${ratioText(r.effectgraphThree)} (medians)`,
  );
log(
  `done in ${results.durationSeconds.toFixed(0)} s; wrote ${written.map(([f]) => relative(process.cwd(), join(resultsDir, f))).join(', ')}`,
);
