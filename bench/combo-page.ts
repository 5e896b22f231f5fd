/**
 * Browser side of the combo benchmark: for every effect subset, effectgraph and its
 * three.js twin each on a canvas of its own, all timed interleaved in one Chromium
 * session (bench/frame-timer.ts), and the first frame of each for the image check.
 * Driven by bench/combo-bench.ts through `window.comboBench`.
 */
import type * as THREE from 'three';
import { createBrowserDevice } from '../src/gl/browser-context.js';
import { Renderer } from '../src/index.js';
import { timeInterleaved, type TimedFrame } from './frame-timer.js';
import {
  castingLights,
  comboBenchScene,
  comboRenderers,
  comboSubset,
  effectgraphComboScene,
  type ComboRenderer,
} from './combo-scenes.js';
import { threeComboRenderer, threeComboScene, type ThreeHighlight } from './combo-three-scene.js';
import { canvas, toBase64, webglRenderer } from './page-helpers.js';
import { techniquesOf } from './shadow-frame.js';

/** Figures of one renderer's last frame: every pass, shadow maps and reflection included. */
export interface ComboFigures {
  readonly drawCalls: number;
  readonly triangles: number;
  /** effectgraph's technique classes that drew passes (`explain()`), or what three.js used. */
  readonly techniques: readonly string[];
}

/** How the page times the subsets. */
export interface ComboTimeRequest {
  readonly width: number;
  readonly height: number;
  readonly subsets: readonly string[];
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
}

/** One subset × renderer. */
export interface ComboTimedRun {
  readonly subset: string;
  readonly renderer: ComboRenderer;
  readonly samples: readonly number[];
  readonly figures: ComboFigures;
  /** effectgraph's `explain()` of its last frame. */
  readonly explanation?: string;
}

/** Frame 0 of one subset by each of its renderers (comboRenderers), base64 RGBA8 in GL row order. */
export interface ComboImages {
  readonly pixels: Partial<Record<ComboRenderer, string>>;
  readonly figures: Partial<Record<ComboRenderer, ComboFigures>>;
  /** effectgraph's `explain()`. */
  readonly explanation: string;
}

declare global {
  interface Window {
    comboBench: {
      info(): string;
      time(request: ComboTimeRequest): ComboTimedRun[];
      images(request: { subset: string; width: number; height: number }): ComboImages;
    };
  }
}

interface Prepared {
  /** Draws frame `n` and waits for it with a readback of `pixels` (1 pixel when timing). */
  draw(n: number, pixels: Uint8Array, width: number, height: number): void;
  figures(): ComboFigures;
  explanation?(): string;
  dispose(): void;
}

function prepareEffectgraph(subset: string, width: number, height: number): Prepared {
  const device = createBrowserDevice(canvas(width, height), { antialias: false });
  const renderer = new Renderer(device);
  const { scene, camera, setFrame } = effectgraphComboScene(comboBenchScene(), comboSubset(subset).effects);
  return {
    draw: (n, pixels, w, h) => {
      setFrame(n);
      renderer.render(scene, camera);
      pixels.set(device.readPixels(0, 0, w, h));
    },
    figures: () => ({
      drawCalls: renderer.stats.drawCalls,
      triangles: renderer.stats.triangles,
      techniques: techniquesOf(renderer.explain()),
    }),
    explanation: () => renderer.explain(),
    dispose: () => {
      renderer.dispose();
      device.dispose();
    },
  };
}

function prepareThree(subset: string, width: number, height: number, highlight: ThreeHighlight): Prepared {
  const effects = comboSubset(subset).effects;
  const spec = comboBenchScene();
  const renderer: THREE.WebGLRenderer = threeComboRenderer(canvas(width, height), effects);
  // Shadow maps and the reflection render inside render(): count every draw of the frame.
  renderer.info.autoReset = false;
  const twin = threeComboScene(spec, effects, width, height, highlight);
  const gl = renderer.getContext();
  let calls = 0,
    triangles = 0;
  const used = [
    ...(effects.shadows
      ? [
          `PCFShadowMap (${castingLights(spec, effects)
            .map((i) => spec.base.lights[i]!.type)
            .join(', ')})`,
        ]
      : []),
    ...(effects.mirror ? ['Reflector'] : []),
    ...(effects.highlight ? [highlight === 'stencil' ? 'stencil outline' : 'OutlinePass'] : []),
    ...(effects.transparency ? ['sorted transparent materials'] : []),
  ];
  return {
    draw: (n, pixels, w, h) => {
      renderer.info.reset();
      twin.render(renderer, n);
      calls = renderer.info.render.calls;
      triangles = renderer.info.render.triangles;
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    },
    figures: () => ({ drawCalls: calls, triangles, techniques: used }),
    dispose: () => {
      twin.dispose();
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

const prepare = (renderer: ComboRenderer, subset: string, width: number, height: number): Prepared =>
  renderer === 'effectgraph'
    ? prepareEffectgraph(subset, width, height)
    : prepareThree(subset, width, height, renderer === 'three' ? 'stencil' : 'outline-pass');

window.comboBench = {
  info: webglRenderer,

  time(request) {
    const runs = request.subsets.flatMap((subset) =>
      comboRenderers(subset).map((renderer) => {
        const prepared = prepare(renderer, subset, request.width, request.height);
        const pixel = new Uint8Array(4);
        let n = 0;
        const frame: TimedFrame = () => prepared.draw(++n, pixel, 1, 1);
        return { subset, renderer, prepared, frame };
      }),
    );
    try {
      // Every subset and renderer in one interleaved loop: a slow phase of the shared machine hits all of them alike;
      // rotated, so that no renderer always runs at the same place in a round.
      const samples = timeInterleaved(Object.fromEntries(runs.map((r, i) => [String(i), r.frame])), {
        ...request,
        rotate: true,
      });
      return runs.map((r, i) => ({
        subset: r.subset,
        renderer: r.renderer,
        samples: samples[String(i)]!,
        figures: r.prepared.figures(),
        ...(r.prepared.explanation ? { explanation: r.prepared.explanation() } : {}),
      }));
    } finally {
      for (const r of runs) r.prepared.dispose();
    }
  },

  images(request) {
    const { subset, width, height } = request;
    const prepared = comboRenderers(subset).map((r) => [r, prepare(r, subset, width, height)] as const);
    try {
      const drawn = prepared.map(([r, p]) => {
        const pixels = new Uint8Array(width * height * 4);
        p.draw(0, pixels, width, height);
        return [r, toBase64(pixels), p.figures()] as const;
      });
      return {
        pixels: Object.fromEntries(drawn.map(([r, pixels]) => [r, pixels])),
        figures: Object.fromEntries(drawn.map(([r, , f]) => [r, f])),
        explanation: prepared[0]![1].explanation!(),
      };
    } finally {
      for (const [, p] of prepared) p.dispose();
    }
  },
};
