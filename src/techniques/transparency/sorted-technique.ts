/**
 * Sorted transparency: shapes whose material alpha is below 1 are left out of
 * the main pass and drawn after everything opaque, back to front, blended over the
 * frame without writing depth. Blending happens in linear light (the frame target
 * is sRGB-encoded). Intersecting transparent shapes are not resolved per pixel; order-
 * independent depth peeling is its own technique.
 *
 * Transparency is reflected like the rest of the scene (photorealistic effects
 * combine): the technique joins every pass that renders a reflected view and, at its
 * end, draws the transparent shapes Mirrored there, sorted for that view.
 */
import type { Material } from '../../scene/material.js';
import type { Shape } from '../../scene/shape.js';
import type { DrawItem } from '../core/draw-item.js';
import type { Engine } from '../core/engine.js';
import type { FrameServices } from '../core/frame-services.js';
import { color, depth } from '../core/pass-declaration.js';
import { Technique, type ActivePass, type TechniqueFrame } from '../core/technique.js';

/** Draws the frame's transparent shapes sorted back to front. */
export class TransparencyTechnique extends Technique {
  private readonly items: DrawItem[] = [];
  /** Transparent shapes met in each reflected view's pass, drawn when that pass ends. */
  private readonly reflected = new Map<string, DrawItem[]>();

  constructor(
    private readonly services: FrameServices,
    private readonly transparentShapes: number,
  ) {
    super();
  }

  /** @inheritdoc */
  get label(): string {
    return 'TransparencyTechnique for Material alpha < 1';
  }

  /** @inheritdoc */
  override start(frame: TechniqueFrame): void {
    frame.joinPass('main');
    for (const name of this.services.reflectionPasses) {
      frame.joinPass(name);
      this.reflected.set(name, []);
    }
    frame.filterEveryPass();
    frame.requestPass({
      name: 'transparency',
      type: 'full-shading',
      reads: [depth()],
      writes: [color('over')],
      reason: `${this.transparentShapes} shape instance${this.transparentShapes === 1 ? ' has' : 's have'} material alpha < 1; drawn back to front`,
    });
  }

  /**
   * Keeps transparent shapes out of every other shading pass (no light passes: those add
   * onto opaque colour) and remembers them from the main pass and the reflected
   * views; their own pass applies the merged shadow maps. Non-shading and geometry-only passes keep them: they are highlighted and
   * cast shadows as if opaque.
   */
  override prepareEval(pass: ActivePass, shape: Shape, engine: Engine): boolean {
    if (pass.name === 'transparency' || (pass.type !== 'full-shading' && pass.type !== 'single-light')) return true;
    // Alternatives are drawn by their own technique (§3.3.3), whatever their material alpha.
    if (engine.mono('alternative')) return true;
    const material = engine.mono('material')?.attribute as Material | undefined;
    if (!material || material.alpha >= 1) return true;
    if (pass.name === 'main') this.items.push(this.services.items.collect(shape, engine));
    const reflected = this.reflected.get(pass.name);
    if (reflected && pass.declaration.view)
      reflected.push(this.services.itemsFor(pass.declaration.view).collect(shape, engine));
    return false;
  }

  /** The transparency pass draws the remembered shapes itself, so it needs no traversal. */
  override preparePass(pass: ActivePass): boolean {
    if (pass.name !== 'transparency') return false;
    drawSorted(this.services, this.items, pass);
    return false;
  }

  /**
   * At the end of a reflected view's pass — its target, stencil region and depth still
   * in place — its transparent shapes go over it. A pass that did not traverse (a cube
   * face reused from an earlier frame) met none and draws nothing.
   */
  override finishPass(pass: ActivePass): void {
    const reflected = this.reflected.get(pass.name);
    if (!reflected || reflected.length === 0) return;
    drawSorted(this.services, reflected, pass);
    reflected.length = 0;
  }
}

/**
 * Draws transparent `items` back to front over what `pass` has drawn, blended without
 * writing depth, each with the frame's shadow maps looked up in its shading (light
 * passes add onto opaque colour only). Depth peeling draws its reflected glass this way.
 */
export function drawSorted(services: FrameServices, items: readonly DrawItem[], pass: ActivePass): void {
  const { resources } = services;
  // Farthest first: view-space depth is negative in front of the camera.
  const sorted = [...items].sort((a, b) => a.viewDepth - b.viewDepth);
  resources.device.state.push({
    depth: { write: false },
    blend: {
      enabled: true,
      equation: ['add', 'add'],
      func: ['one', 'one-minus-src-alpha', 'one', 'one-minus-src-alpha'],
    },
  });
  try {
    for (const item of sorted) {
      const merged = services.mergedShadowsOf(item);
      const shading = { opaque: false, ...(merged ? { shadowedLights: merged } : {}) };
      // A double-sided shape's far side shows through its near side: back faces first.
      if (item.material.doubleSided) {
        services.shade(item, pass, { ...shading, faces: 'back' });
        services.shade(item, pass, { ...shading, faces: 'front' });
      } else {
        services.shade(item, pass, shading);
      }
    }
  } finally {
    resources.device.state.pop();
  }
  pass.noteDrawn(sorted.length);
}
