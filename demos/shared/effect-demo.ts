/**
 * The frame of the effect demos: a full-window canvas, an orbit camera, a status line,
 * and the renderer's `explain()` on the page, so one sees how the declared effects
 * were evaluated — which passes ran, what they read and wrote, what was left out.
 */
import { OrbitControls, startRenderLoop } from '../../src/browser.js';
import { PerspectiveCamera, Renderer, type Scene } from '../../src/index.js';
import { createDeviceOrExplain } from './demo-device.js';
import { FrameMeter } from './frame-meter.js';

/** What an effect demo page provides. */
export interface EffectDemo {
  readonly scene: Scene;
  /** Orbit target and start distance. */
  readonly target?: [number, number, number];
  readonly distance?: number;
  /** Called every frame before rendering, with seconds since start. */
  readonly animate?: (seconds: number) => void;
}

/** Starts an effect demo on the page's `#view` canvas. */
export function runEffectDemo(demo: EffectDemo): void {
  const canvas = document.getElementById('view') as HTMLCanvasElement;
  const info = document.getElementById('info') as HTMLElement;
  const explain = document.getElementById('explain') as HTMLElement;
  const device = createDeviceOrExplain(canvas);
  const renderer = new Renderer(device);
  const target = demo.target ?? [0, 0.5, 0];
  const camera = new PerspectiveCamera({
    fovY: (45 * Math.PI) / 180,
    near: 0.1,
    far: 100,
    position: [0, 4, 8],
    target,
  });
  const orbit = new OrbitControls(camera, canvas, {
    target,
    distance: demo.distance ?? 8,
    azimuth: 0.5,
    elevation: 0.45,
    minDistance: 2,
    maxDistance: 40,
  });
  const started = performance.now();
  let shownPlan = '';
  let shownError = '';
  const meter = new FrameMeter((fps, ms) => {
    const s = renderer.stats;
    info.textContent = device.lost
      ? 'context lost — waiting for restore'
      : `${fps.toFixed(0)} fps · ${ms.toFixed(1)} ms · ${s.passes} passes + ${s.globalPasses} global · ${s.drawCalls} draws${s.accumulatedSamples > 0 ? ` · ${s.accumulatedSamples} samples` : ''}`;
  });
  startRenderLoop(
    canvas,
    device,
    ({ time }) => {
      orbit.update();
      demo.animate?.((performance.now() - started) / 1000);
      renderer.render(demo.scene, camera);
      shownError = '';
      const plan = renderer.explain();
      if (plan !== shownPlan) explain.textContent = shownPlan = plan;
      meter.tick(time);
    },
    {
      // A refused combination of effects is shown where the user looks; the loop goes on,
      // so changing a control can recover.
      onError: (error) => {
        const message = `${(error as Error).name}: ${(error as Error).message}`;
        if (message !== shownError) console.warn(error);
        explain.textContent = shownError = message;
        shownPlan = '';
      },
    },
  );
  window.effectgraphDemo = {
    device,
    renderer,
    scene: demo.scene,
    camera,
    orbit,
    get frames() {
      return meter.frames;
    },
  };
}

/** Wires a checkbox to a callback, calling it once with the initial state. */
export function onToggle(id: string, apply: (checked: boolean) => void): void {
  const input = document.getElementById(id) as HTMLInputElement;
  input.addEventListener('change', () => apply(input.checked));
  apply(input.checked);
}

/** Wires a range input to a callback, calling it once with the initial value. */
export function onSlider(id: string, apply: (value: number) => void): void {
  const input = document.getElementById(id) as HTMLInputElement;
  input.addEventListener('input', () => apply(Number(input.value)));
  apply(Number(input.value));
}
