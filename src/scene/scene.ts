/** Scene: the root group, with what the renderer needs that no node describes. */
import { color4, type Color4 } from './color.js';
import { Group } from './group.js';
import type { NodeOptions, SceneNode } from './node.js';

/** Options of a scene. */
export interface SceneOptions extends NodeOptions {
  /** sRGB clear colour with alpha; default opaque black. */
  background?: Color4;
}

/** The root of a scene graph. */
export class Scene extends Group {
  #background: Color4;

  constructor(children: readonly SceneNode[] = [], options: SceneOptions = {}) {
    super(children, options);
    this.#background = color4(this, 'background', options.background ?? [0, 0, 0, 1]);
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
