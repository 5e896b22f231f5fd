/** Scene: the root group, with what the renderer needs that no node describes. */
import { dependents } from './change-tracking.js';
import { color4, type Color4 } from './color.js';
import { GlobalEffect } from './global-effects.js';
import { Group } from './group.js';
import type { NodeOptions, SceneNode } from './node.js';
import { invalid, knownOptions } from './validation.js';

/** Options of a scene. */
export interface SceneOptions extends NodeOptions {
  /** sRGB clear colour with alpha; default opaque black. */
  background?: Color4;
  /** Global effects in evaluation order (post-processing filters, …), §5.6. */
  effects?: readonly GlobalEffect[];
}

/** The root of a scene graph. */
export class Scene extends Group {
  #background: Color4;
  #effects: readonly GlobalEffect[] = [];

  constructor(children: readonly SceneNode[] = [], options: SceneOptions = {}) {
    super(children, options);
    knownOptions(this, options, ['name', 'background', 'effects']);
    this.#background = color4(this, 'background', options.background ?? [0, 0, 0, 1]);
    this.#setEffects(options.effects ?? []);
  }

  /** Global effects in order: the first works on the rendered scene, each later one on the result before it. */
  get effects(): readonly GlobalEffect[] {
    return this.#effects;
  }

  set effects(list: readonly GlobalEffect[]) {
    this.#setEffects(list);
    this.touch();
  }

  #setEffects(list: readonly GlobalEffect[]): void {
    if (!Array.isArray(list)) invalid(this, 'effects', 'an array of global effects', list);
    list.forEach((e, i) => { if (!(e instanceof GlobalEffect)) invalid(this, `effects[${i}]`, 'a global effect (e.g. GreyscaleFilter)', e); });
    for (const e of this.#effects) e[dependents].delete(this);
    this.#effects = [...list];
    for (const e of this.#effects) e[dependents].add(this);
  }

  /** @inheritdoc */
  override get kind(): string {
    return 'Scene';
  }

  /** sRGB clear colour with alpha. */
  get background(): Color4 {
    return this.#background;
  }

  set background(value: Color4) {
    this.#background = color4(this, 'background', value);
    this.touch();
  }
}
