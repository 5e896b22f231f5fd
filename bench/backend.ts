/** What the harness needs from a backend, so Node and Chromium runs go through one loop. */
import type { BackendInfo, KnobRequest, KnobTiming, RendererName, RendererTiming, SceneRequest } from './records.js';

/** An open backend. */
export interface BenchBackend {
  readonly info: BackendInfo;
  /** The renderers this backend can time. */
  readonly renderers: readonly RendererName[];
  timeScene(request: SceneRequest): Promise<RendererTiming[]>;
  timeKnob(request: KnobRequest): Promise<KnobTiming>;
  close(): Promise<void>;
}
