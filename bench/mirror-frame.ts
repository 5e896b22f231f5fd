/**
 * effectgraph's side of the mirror benchmark, shared by Node and the browser page: a
 * timed frame of a mirror setting (static: nothing moves, a cube map is reused;
 * dynamic: the centre ball moves every frame) and the id frame the error is measured
 * in (every shape flat-coloured by its instance id, the mirror at brightness 1, as
 * test/mirrors.test.ts does).
 */
import { Renderer } from '../src/index.js';
import type { GLDevice } from '../src/extend.js';
import type { TimedFrame } from './frame-timer.js';
import { effectgraphMirrorScene, mirrorBenchScene, moverMatrix, type MirrorSetting } from './mirror-scenes.js';
import { techniquesOf } from './shadow-frame.js';

/** Distinct sRGB byte colours per instance id (27 of them), far apart so that 8-bit rounding cannot confuse them; as in test/mirrors.test.ts. */
export function paletteColor(id: number): [number, number, number] {
  return [40 + 70 * (id % 3), 40 + 70 * (Math.floor(id / 3) % 3), 40 + 70 * (Math.floor(id / 9) % 3)];
}

/** The id frame's background, sRGB 0..1. */
export const idBackground = [0.02, 0.02, 0.02] as const;

/** Figures of the last frame. */
export interface MirrorFrameFigures {
  readonly passes: number;
  readonly drawCalls: number;
  readonly triangles: number;
  /** Technique classes that drew passes (from `explain()`). */
  readonly techniques: readonly string[];
}

/** An effectgraph renderer bound to one setting. */
export interface EffectgraphMirrorFrame {
  readonly frame: TimedFrame;
  figures(): MirrorFrameFigures;
  dispose(): void;
}

/** Prepares the setting's shaded scene for static or dynamic timing on `device`. */
export function effectgraphMirrorFrame(
  device: GLDevice,
  setting: MirrorSetting,
  motion: 'static' | 'dynamic',
): EffectgraphMirrorFrame {
  const spec = mirrorBenchScene(setting.kind);
  const renderer = new Renderer(device);
  const { scene, camera, mover } = effectgraphMirrorScene(spec, { setting, ids: false });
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

/** The id frame (RGBA8, GL row order) and the techniques that drew it. */
export interface MirrorIdFrame {
  readonly pixels: Uint8Array;
  readonly techniques: readonly string[];
}

/**
 * Renders the setting's scene with every shape emissive in paletteColor(its index):
 * the objects in order, then the mirror — the instance order of the reference ray
 * tracer, which bench/mirror-error.ts checks.
 */
export function effectgraphMirrorIds(device: GLDevice, setting: MirrorSetting): MirrorIdFrame {
  const { scene, camera, materials } = effectgraphMirrorScene(mirrorBenchScene(setting.kind), { setting, ids: true });
  materials.forEach((m, i) => {
    m.emissive = paletteColor(i).map((v) => v / 255) as [number, number, number];
  });
  const renderer = new Renderer(device);
  try {
    renderer.render(scene, camera);
    return { pixels: device.readPixels(), techniques: techniquesOf(renderer.explain()) };
  } finally {
    renderer.dispose();
  }
}
