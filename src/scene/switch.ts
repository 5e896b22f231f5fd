/** Switch: a group of which exactly one child, or none, is evaluated. */
import { Group } from './group.js';
import type { SceneNode, NodeOptions } from './node.js';
import { integerInRange, knownOptions } from './validation.js';

/** Options of a `Switch`. */
export interface SwitchOptions extends NodeOptions {
  /** Index of the child to evaluate; -1 for none. Default 0 if there are children, else -1. */
  active?: number;
}

/**
 * A group that evaluates only `children[active]`. If children are removed so that
 * `active` no longer names a child, nothing is evaluated until `active` is set again.
 */
export class Switch extends Group {
  #active: number;

  constructor(children: readonly SceneNode[] = [], options: SwitchOptions = {}) {
    super(children, options);
    knownOptions(this, options, ['name', 'active']);
    this.#active = this.#validate(options.active ?? (children.length > 0 ? 0 : -1));
  }

  /** @inheritdoc */
  override get kind(): string {
    return 'Switch';
  }

  /** Index of the evaluated child; -1 = none. Setting an index outside the children throws. */
  get active(): number {
    return this.#active;
  }

  set active(index: number) {
    this.#active = this.#validate(index);
    this.touch();
  }

  /** The child evaluated now, if any. */
  get activeChild(): SceneNode | undefined {
    return this.#active >= 0 ? this.children[this.#active] : undefined;
  }

  #validate(index: number): number {
    return integerInRange(this, 'active', index, -1, this.children.length - 1);
  }
}
