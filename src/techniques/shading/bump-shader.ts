/**
 * The BumpShader: the local technique of `Bumpmap`. Bump mapping is
 * photorealistic shading, so it takes part wherever the standard shading does: the
 * full-shading pass with every light (merged shadow lookups included) and each
 * single-light pass that adds a shadowed light — so shadows fall on the bumps — and,
 * through the mirror techniques, reflections along the bumped normal.
 *
 * A Bumpmap that names its lights bumps only for them:
 * directly nested Bumpmaps then combine, each light seeing the bumps of the innermost
 * one that takes it, the lights none takes the smooth surface. Reflections follow the
 * innermost Bumpmap.
 */
import type { Attribute } from '../../scene/attribute.js';
import type { Light } from '../../scene/light.js';
import { Bumpmap } from '../../scene/surface-shading.js';
import type { DrawItem } from '../core/draw-item.js';
import type { PassView } from '../core/pass-view.js';
import type { RenderResources } from '../resources/render-resources.js';
import type { ShadingOptions } from './options.js';
import { StandardShader } from './standard-shader.js';

/** Most Bumpmaps one shape combines: one program samples that many normal maps. */
export const MAX_COMBINED_BUMPMAPS = 2;

/**
 * The Bumpmaps that shade a shape under the surface shadings `chain` (outermost first),
 * innermost first: the innermost, and those directly around it until one that takes
 * every light. Empty when the innermost shading is no Bumpmap.
 */
export function combinedBumpmaps(chain: readonly Attribute[]): Bumpmap[] {
  const result: Bumpmap[] = [];
  for (let i = chain.length - 1; i >= 0; i--) {
    const a = chain[i];
    if (!(a instanceof Bumpmap)) break;
    result.push(a);
    if (a.lights === undefined) break;
  }
  return result;
}

/** Evaluates `Bumpmap`, with the Bumpmaps around it that it combines with. */
export class BumpShader extends StandardShader {
  constructor(
    resources: RenderResources,
    private readonly attribute: Bumpmap,
  ) {
    super(resources);
  }

  /** @inheritdoc */
  override get label(): string {
    return `BumpShader for ${this.attribute.label()}`;
  }

  /** @inheritdoc */
  override eval(item: DrawItem, view: PassView, options: ShadingOptions): void {
    const inner = this.attribute;
    if (inner.lights === undefined) {
      this.draw(item, view, options, {}, { texture: inner.normalMap, strength: inner.strength });
      return;
    }
    // The inspection refused more than MAX_COMBINED_BUMPMAPS.
    const maps = combinedBumpmaps(item.shading);
    const second = maps[1];
    const lightNormal = (light: Light): 0 | 1 | 2 => {
      const k = maps.findIndex((b) => b.bumps(light));
      return k < 0 ? 0 : k === 0 ? 1 : 2;
    };
    this.draw(
      item,
      view,
      options,
      {},
      {
        texture: inner.normalMap,
        strength: inner.strength,
        lightNormal,
        ...(second ? { second: { texture: second.normalMap, strength: second.strength } } : {}),
      },
    );
  }
}
