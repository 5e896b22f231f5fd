/**
 * The shadow benchmark's settings and its effectgraph frames, on either backend (the
 * caller brings the device). A setting is a technique and its knob values; the
 * technique list is one array, so a technique is added by one line. Frames are
 * "static" (nothing changes, so a shadow map is reused) or "dynamic" (one caster
 * moves every frame, so the map is rendered again every frame).
 */
import { defaultShadowSettings, type GLDevice } from '../src/extend.js';
import { Renderer, type ShadowSettings, type ShadowTechniqueName } from '../src/index.js';
import { timeFrames, timeInterleaved, type TimedFrame } from './frame-timer.js';
import { effectgraphShadowScene, moverMatrix, type ShadowBenchScene } from './shadow-scenes.js';

/** One knob setting of a technique, as the report prints it. */
export interface ShadowKnobSetting {
  /** e.g. `2048² · 9 taps`. */
  readonly label: string;
  /** Which knob this row varies (`mapSize`, `filterTaps`), or `-` for a technique without knobs. */
  readonly knob: string;
  readonly settings: Partial<ShadowSettings>;
  /** Map size three.js is given for the side-by-side frame. */
  readonly threeMapSize: number;
  /** Renderer options of this row (`mergeShadowLookups: false`: a light pass instead of the merged lookup, §6.5). */
  readonly renderer?: { readonly mergeShadowLookups?: boolean };
}

/** A shadow technique the bench runs, and how to tell that the renderer really used it. */
export interface ShadowTechniqueBench {
  readonly technique: Exclude<ShadowTechniqueName, 'auto'>;
  /** Matches the name of the technique class that draws it in `explain()` ("… by ShadowMapTechnique for …"). */
  readonly drawnBy: RegExp;
  readonly settings: readonly ShadowKnobSetting[];
  /** The settings of --quick; empty: all of `settings`. */
  readonly quick: readonly ShadowKnobSetting[];
}

const taps = (n: number) => `${n} tap${n === 1 ? '' : 's'}`;

const pcfSetting = (mapSize: number, filterTaps: ShadowSettings['filterTaps'], knob: string): ShadowKnobSetting => ({
  label: `${mapSize}² · ${taps(filterTaps)}`,
  knob,
  settings: { mapSize, filterTaps },
  threeMapSize: mapSize,
});

/** PCF shadow maps: map sizes 512–4096 at 9 taps, then 1 and 25 taps at 2048 (2048² · 9 taps is in the first list). */
export const pcfKnobs: readonly ShadowKnobSetting[] = [
  ...[512, 1024, 2048, 4096].map((s) => pcfSetting(s, 9, 'mapSize')),
  ...([1, 25] as const).map((t) => pcfSetting(2048, t, 'filterTaps')),
  // The gain of merging the lookup into the main pass (§6.5): the same map, added in a light pass of its own.
  {
    ...pcfSetting(2048, 9, 'merge'),
    label: '2048² · 9 taps · separate light pass',
    renderer: { mergeShadowLookups: false },
  },
];

const softSetting = (mapSize: number, lightSize: number, knob: string): ShadowKnobSetting => ({
  label: `${mapSize}² · light size ${lightSize}`,
  knob,
  settings: { mapSize, lightSize },
  threeMapSize: mapSize,
});

/**
 * Soft shadow maps take one sample (filterTaps does not apply): map sizes at the
 * default light size, then a sun-like and a large light at 2048 (a directional
 * light's size is its angular diameter in radians).
 */
export const softKnobs: readonly ShadowKnobSetting[] = [
  ...[512, 1024, 2048, 4096].map((s) => softSetting(s, defaultShadowSettings.lightSize, 'mapSize')),
  ...[0.02, 0.3].map((l) => softSetting(2048, l, 'lightSize')),
];

/** Every technique the bench runs, with its settings and its --quick ones; one the renderer does not offer is reported as not available. */
export const shadowTechniques: readonly ShadowTechniqueBench[] = [
  {
    technique: 'shadow-map',
    drawnBy: /^ShadowMapTechnique\b/,
    settings: pcfKnobs,
    quick: [pcfSetting(1024, 9, 'mapSize'), pcfSetting(2048, 25, 'filterTaps')],
  },
  {
    technique: 'soft-shadow-map',
    drawnBy: /Soft/i,
    settings: softKnobs,
    quick: [softSetting(1024, defaultShadowSettings.lightSize, 'mapSize')],
  },
  {
    technique: 'shadow-volume',
    drawnBy: /Volume/i,
    settings: [{ label: 'exact (stencil)', knob: '-', settings: {}, threeMapSize: 2048 }],
    quick: [],
  },
];

/** The techniques `explain()` names as drawing passes of the last frame. */
export function techniquesOf(explanation: string): string[] {
  return [...new Set([...explanation.matchAll(/^\d+\. .+? \[[^\]]+\] by (\w+)/gm)].map((m) => m[1]!))];
}

/** What the harness asks of one setting: which scene, technique and knob values. */
export interface ShadowFrameRequest {
  readonly scene: string;
  readonly technique: ShadowTechniqueBench['technique'];
  readonly settings: Partial<ShadowSettings>;
  readonly renderer?: ShadowKnobSetting['renderer'];
}

/** Figures of the last frame. */
export interface ShadowFrameFigures {
  readonly passes: number;
  readonly drawCalls: number;
  readonly triangles: number;
  /** Technique classes that drew passes (from `explain()`). */
  readonly techniques: readonly string[];
}

/** An effectgraph renderer bound to one scene and setting. */
export interface EffectgraphShadowFrame {
  readonly frame: TimedFrame;
  figures(): ShadowFrameFigures;
  dispose(): void;
}

/** Prepares `spec` with `request`'s shadow settings for static or dynamic timing on `device`. */
export function effectgraphShadowFrame(
  device: GLDevice,
  spec: ShadowBenchScene,
  request: ShadowFrameRequest,
  motion: 'static' | 'dynamic',
): EffectgraphShadowFrame {
  const renderer = new Renderer(device, request.renderer ?? {});
  const { scene, camera, mover } = effectgraphShadowScene(spec, {
    shadow: { ...request.settings, technique: request.technique },
    shadowed: true,
    mask: false,
  });
  let n = 0;
  return {
    frame: () => {
      if (motion === 'dynamic') mover.matrix = moverMatrix(spec, ++n);
      renderer.render(scene, camera);
      device.readPixels(0, 0, 1, 1);
    },
    figures: () => ({
      passes: renderer.stats.passes,
      drawCalls: renderer.stats.drawCalls,
      triangles: renderer.stats.triangles,
      techniques: techniquesOf(renderer.explain()),
    }),
    dispose: () => renderer.dispose(),
  };
}

/** The two mask frames of a setting (RGBA8, GL row order), and the techniques that drew the shadowed one. */
export interface ShadowMaskFrames {
  readonly shadowed: Uint8Array;
  readonly unshadowed: Uint8Array;
  readonly techniques: readonly string[];
}

/**
 * Renders the mask scene (white light only, white diffuse) with and without
 * `Shadowed`, at the movers' resting place: their ratio is the light's visibility.
 */
export function effectgraphShadowMasks(
  device: GLDevice,
  spec: ShadowBenchScene,
  request: ShadowFrameRequest,
): ShadowMaskFrames {
  const shadow = { ...request.settings, technique: request.technique };
  const render = (shadowed: boolean) => {
    const renderer = new Renderer(device);
    try {
      const { scene, camera } = effectgraphShadowScene(spec, { shadow, shadowed, mask: true });
      renderer.render(scene, camera);
      return { pixels: device.readPixels(), techniques: techniquesOf(renderer.explain()) };
    } finally {
      renderer.dispose();
    }
  };
  const lit = render(false);
  const shadowed = render(true);
  return { shadowed: shadowed.pixels, unshadowed: lit.pixels, techniques: shadowed.techniques };
}

/** How one setting is timed: as bench/frame-timer.ts's interleaved rounds, within a time budget. */
export interface ShadowTiming {
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
  /** Fewer frames when the warm-up frames say the full count would take longer than this, ms (see timeWithinBudget). */
  readonly budgetMs: number;
}

/**
 * Times several renderers side by side (timeInterleaved) after `warmup` (≥ 2) frames
 * each, with fewer frames where a slow technique would make one setting take
 * minutes: as many rounds as the budget affords by the second frames (at least one
 * frame each). The first frame compiles programs and renders a static scene's map;
 * the second is a frame like the timed ones, and when one round of second frames
 * already exceeds the budget, they are the samples.
 */
export function timeWithinBudget<K extends string>(
  frames: Readonly<Record<K, TimedFrame>>,
  timing: ShadowTiming,
): Record<K, number[]> {
  const keys = Object.keys(frames) as K[];
  for (const k of keys) timeFrames(frames[k], 1);
  const second = Object.fromEntries(keys.map((k) => [k, timeFrames(frames[k], 1)])) as Record<K, number[]>;
  const round = keys.reduce((sum, k) => sum + second[k][0]!, 0);
  if (round > timing.budgetMs) return second;
  for (const k of keys) timeFrames(frames[k], timing.warmup - 2);
  const affordable = Math.floor(timing.budgetMs / Math.max(round, 1e-3));
  const rounds = Math.max(1, Math.min(timing.rounds, Math.floor(affordable / timing.framesPerRound)));
  const framesPerRound = rounds > 1 ? timing.framesPerRound : Math.max(1, Math.min(timing.framesPerRound, affordable));
  return timeInterleaved(frames, { warmup: 0, rounds, framesPerRound });
}
