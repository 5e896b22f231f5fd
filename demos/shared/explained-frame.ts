/**
 * One gallery frame with its explanation: renders, and keeps the page's explain panel
 * showing the pass plan, or the refusal where a control chose a combination the
 * renderer refuses (the loop goes on, so another choice recovers). The status line
 * shows the frame rate and the renderer's counts.
 */
import type { GLDevice } from '../../src/gl/device.js';
import type { Renderer } from '../../src/renderer.js';
import type { Camera } from '../../src/scene/camera.js';
import type { Scene } from '../../src/scene/scene.js';
import { FrameMeter } from './frame-meter.js';

export class ExplainedFrame {
  /** The last frame's refusal (`Name: message`), or null when it rendered. */
  error: string | null = null;
  /** Frames drawn so far (the tests wait on it). */
  readonly meter: FrameMeter;
  #shown = '';

  constructor(
    private readonly renderer: Renderer,
    device: GLDevice,
    private readonly explain: HTMLElement,
    info: HTMLElement,
  ) {
    this.meter = new FrameMeter((fps, ms) => {
      const s = renderer.stats;
      info.textContent = device.lost
        ? 'context lost — waiting for restore'
        : `${fps.toFixed(0)} fps · ${ms.toFixed(1)} ms · ${s.passes} passes + ${s.globalPasses} global · ${s.drawCalls} draws · ${s.triangles} triangles`;
    });
  }

  /** Renders `scene` at animation-frame `time` and updates the panel when its text changes. */
  render(scene: Scene, camera: Camera, time: number): void {
    try {
      this.renderer.render(scene, camera);
      this.error = null;
    } catch (error) {
      const message = `${(error as Error).name}: ${(error as Error).message}`;
      if (message !== this.error) console.warn(error);
      this.error = message;
    }
    const text = this.error === null ? this.renderer.explain() : `rendering failed — ${this.error}`;
    if (text !== this.#shown) {
      this.explain.textContent = this.#shown = text;
      this.explain.classList.toggle('failed', this.error !== null);
    }
    this.meter.tick(time);
  }
}
