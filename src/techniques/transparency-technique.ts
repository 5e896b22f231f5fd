/**
 * Sorted transparency (§3.3.1): shapes whose material alpha is below 1 are left out of
 * the main pass and drawn after everything opaque, back to front, blended over the
 * frame without writing depth. Blending happens in linear light (the frame target
 * is sRGB-encoded). Intersecting transparent shapes are not resolved per pixel; order-
 * independent depth peeling is its own technique.
 */
import type { Material } from '../scene/material.js';
import type { Shape } from '../scene/shape.js';
import type { DrawItem } from './draw-item.js';
import type { Engine } from './engine.js';
import type { FrameServices } from './frame-services.js';
import { color, depth } from './pass-declaration.js';
import { Technique, type ActivePass, type TechniqueFrame } from './technique.js';

/** Draws the frame's transparent shapes sorted back to front. */
export class TransparencyTechnique extends Technique {
  private readonly items: DrawItem[] = [];

  constructor(private readonly services: FrameServices, private readonly transparentShapes: number) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'TransparencyTechnique for Material alpha < 1';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.joinPass('main');
    frame.filterEveryPass();
    frame.requestPass({
      name: 'transparency', type: 'full-shading', reads: [depth()], writes: [color('over')],
      reason: `${this.transparentShapes} shape instance${this.transparentShapes === 1 ? ' has' : 's have'} material alpha < 1; drawn back to front`,
    });
  }

  /**
   * Keeps transparent shapes out of every other shading pass (they take no shadows or
   * extra light passes, §6.3.5) and remembers them from the main pass. Non-shading and
   * geometry-only passes keep them: they are highlighted and cast shadows as if opaque.
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name === 'transparency' || (pass.type !== 'full-shading' && pass.type !== 'single-light')) return true;
    // Alternatives are drawn by their own technique (§3.3.3), whatever their material alpha.
    if (engine.mono('alternative')) return true;
    const material = engine.mono('material')?.attribute as Material | undefined;
    if (!material || material.alpha >= 1) return true;
    if (pass.name === 'main') this.items.push(this.services.items.collect(shape, engine));
    return false;
  }

  /** The transparency pass draws the remembered shapes itself, so it needs no traversal. */
  override preparePass(pass: ActivePass): boolean {
    if (pass.name !== 'transparency') return false;
    const { resources } = this.services;
    // Farthest first: view-space depth is negative in front of the camera.
    const sorted = [...this.items].sort((a, b) => a.viewDepth - b.viewDepth);
    resources.device.state.push({
      depth: { write: false },
      blend: { enabled: true, equation: ['add', 'add'], func: ['one', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha'] },
    });
    try {
      for (const item of sorted) {
        // A double-sided shape's far side shows through its near side: back faces first.
        if (item.material.doubleSided) {
          this.services.shade(item, pass, { opaque: false, faces: 'back' });
          this.services.shade(item, pass, { opaque: false, faces: 'front' });
        } else {
          this.services.shade(item, pass, { opaque: false });
        }
      }
    } finally {
      resources.device.state.pop();
    }
    pass.noteDrawn(sorted.length);
    return false;
  }
}
