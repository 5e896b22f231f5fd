/** What the renderer offers the techniques of one frame. */
import type { Light } from '../scene/light.js';
import type { DrawItemCollector } from './draw-item.js';
import type { PassView } from './pass-view.js';
import type { RenderResources } from './render-resources.js';
import type { StandardShader } from './standard-shader.js';

/** The frame's shared services: caches, the standard shader, the camera's view. */
export interface FrameServices {
  readonly resources: RenderResources;
  readonly shader: StandardShader;
  /** The camera's view of the frame target. */
  readonly view: PassView;
  /** Draw items for the camera's view. */
  readonly items: DrawItemCollector;
  /**
   * Lights that techniques add in single-light passes of their own (shadowed lights,
   * §6.3.1); the main pass leaves them out.
   */
  readonly claimedLights: Set<Light>;
}
