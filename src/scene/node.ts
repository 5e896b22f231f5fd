/**
 * The common base of everything that can stand in a group: groups, switches,
 * transforms, shapes and attributes.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Dependents, dependents, nextStamp, partChanged, type ChangeListener } from './change-tracking.js';
import { stringValue } from './validation.js';

let nextId = 1;

/** Options every node accepts. */
export interface NodeOptions {
  /** A name for messages, inspectors and the scene file. */
  name?: string;
}

/** A node of the scene graph. */
export abstract class SceneNode implements ChangeListener {
  /** Unique, auto-incremented identity (names need not be unique). */
  readonly id: number = nextId++;
  /** @internal Containers to notify on change (groups, shapes, lights using this as beacon). */
  readonly [dependents] = new Dependents();
  #name = '';
  #version = 0;
  #deepStamp = nextStamp();

  constructor(options: NodeOptions = {}) {
    if (options.name !== undefined) this.#name = stringValue(this, 'name', options.name);
  }

  /** The node's class in the domain's words, e.g. `Group`, `Material`; used by `label()`. */
  abstract get kind(): string;

  /** The node's name; `''` when unnamed. */
  get name(): string {
    return this.#name;
  }

  set name(value: string) {
    this.#name = stringValue(this, 'name', value);
    this.touch();
  }

  /** Number of mutations of this node's own state so far. */
  get version(): number {
    return this.#version;
  }

  /**
   * A number that changes whenever this node or anything it contains changes
   * (children, shape attributes and geometry, a light's beacon). It is a stamp from
   * a global clock, so compare it for equality only.
   */
  deepVersion(): number {
    return this.#deepStamp;
  }

  /**
   * The effect module that evaluates this node's effect, or undefined when the core
   * renderer does (groups, transforms, lights, cameras, opaque materials).
   */
  get requiredModule(): RequiredModule | undefined {
    return undefined;
  }

  /** `Kind "name"`, or `Kind #id` when unnamed: how messages refer to this node. */
  label(): string {
    return this.#name ? `${this.kind} "${this.#name}"` : `${this.kind} #${this.id}`;
  }

  /** Records a mutation of this node's own state; every setter calls it. */
  protected touch(): void {
    this.#version++;
    const stamp = nextStamp();
    this[partChanged](stamp)?.notify(stamp);
  }

  /** @internal A contained part changed: adopt its stamp; the containers to pass it on to. */
  [partChanged](stamp: number): Dependents | undefined {
    if (this.#deepStamp === stamp) return undefined;
    this.#deepStamp = stamp;
    return this[dependents];
  }
}
