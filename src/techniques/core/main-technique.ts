/**
 * The main technique: implicit in every frame, it draws the scene once with
 * the standard shading and every light no other technique claims.
 */
import { color, depth, type PassResource } from './pass-declaration.js';
import { Technique, type TechniqueFrame } from './technique.js';

/** Requests the frame's main pass. */
export class MainTechnique extends Technique {
  /**
   * `reads`: textures the main pass samples (shadow maps merged into its shading);
   * `writes`: what techniques joining it write besides colour and depth (mirror stencil marks).
   */
  constructor(
    private readonly reads: readonly PassResource[] = [],
    private readonly writes: readonly PassResource[] = [],
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'MainTechnique';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.requestPass({
      name: 'main',
      type: 'full-shading',
      reads: this.reads,
      writes: [color('replace'), depth(), ...this.writes],
      reason:
        this.reads.length === 0
          ? 'draws the scene with the standard shading'
          : `draws the scene with the standard shading, applying ${this.reads.filter((r) => r.kind === 'texture' && r.name.startsWith('shadow-map:')).length} merged shadow map(s) itself`,
    });
  }
}
