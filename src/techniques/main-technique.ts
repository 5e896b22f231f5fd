/**
 * The main technique (§6.3.2): implicit in every frame, it draws the scene once with
 * the standard shading and every light no other technique claims.
 */
import { color, depth } from './pass-declaration.js';
import { Technique, type TechniqueFrame } from './technique.js';

/** Requests the frame's main pass. */
export class MainTechnique extends Technique {
  /** @inheritdoc */
  get label(): string {
    return 'MainTechnique';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.requestPass({
      name: 'main', type: 'full-shading', writes: [color('replace'), depth()],
      reason: 'draws the scene with the standard shading',
    });
  }
}
