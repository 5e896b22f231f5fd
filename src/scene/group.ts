/**
 * Group: an ordered list of nodes. An attribute or
 * transform among the children affects only the siblings that follow it, and only
 * inside this group.
 */
import { dependents } from './change-tracking.js';
import { SceneCycleError } from './errors.js';
import { SceneNode, type NodeOptions } from './node.js';
import { integerInRange, invalid, knownOptions } from './validation.js';

/** A hierarchical node whose children are evaluated in order. */
export class Group extends SceneNode {
  readonly #children: SceneNode[] = [];

  constructor(children: readonly SceneNode[] = [], options: NodeOptions = {}) {
    super(options);
    if (new.target === Group) knownOptions(this, options, ['name']);
    // A group being made is inside nothing yet, so no child can contain it: no cycle
    // search, which would make building a deep chain quadratic.
    for (const node of children) if (!(node instanceof SceneNode)) invalid(this, 'children', 'a SceneNode', node);
    this.#push(children);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Group';
  }

  /** The children in evaluation order (a read-only view; mutate with the methods). */
  get children(): readonly SceneNode[] {
    return this.#children;
  }

  /** Appends nodes; throws `SceneCycleError` (leaving the group unchanged) if one contains this group. */
  add(...nodes: SceneNode[]): this {
    this.#attach(nodes);
    this.touch();
    return this;
  }

  /** Inserts a node before position `index` (0 … children.length). */
  insert(index: number, node: SceneNode): this {
    integerInRange(this, 'insert(index)', index, 0, this.#children.length);
    this.#check(node);
    this.#children.splice(index, 0, node);
    node[dependents].add(this);
    this.touch();
    return this;
  }

  /** Removes the first occurrence of `node`; returns whether it was a child. */
  remove(node: SceneNode): boolean {
    const index = this.#children.indexOf(node);
    if (index < 0) return false;
    this.#children.splice(index, 1);
    node[dependents].delete(this);
    this.touch();
    return true;
  }

  /** Removes all children. */
  clear(): void {
    for (const child of this.#children) child[dependents].delete(this);
    this.#children.length = 0;
    this.touch();
  }

  /** Validates all nodes first, so a bad one leaves the group unchanged. */
  #attach(nodes: readonly SceneNode[]): void {
    for (const node of nodes) this.#check(node);
    this.#push(nodes);
  }

  #push(nodes: readonly SceneNode[]): void {
    for (const node of nodes) {
      this.#children.push(node);
      node[dependents].add(this);
    }
  }

  #check(node: SceneNode): void {
    if (!(node instanceof SceneNode)) invalid(this, 'children', 'a SceneNode', node);
    if (node === this) {
      throw new SceneCycleError(`adding ${node.label()} under itself would create a cycle`);
    }
    // A group inside nothing cannot be inside `node`: no search (building a CSG chain stays linear).
    if (node instanceof Group && !this[dependents].empty && node.#contains(this)) {
      throw new SceneCycleError(
        `adding ${node.label()} under ${this.label()} would create a cycle: ${this.label()} is inside ${node.label()}`,
      );
    }
  }

  /** Whether `target` is reachable below this group (shared subgraphs visited once). */
  #contains(target: Group): boolean {
    const seen = new Set<Group>();
    const pending: Group[] = [this];
    while (pending.length > 0) {
      const group = pending.pop()!;
      for (const child of group.#children) {
        if (child === target) return true;
        if (child instanceof Group && !seen.has(child)) {
          seen.add(child);
          pending.push(child);
        }
      }
    }
    return false;
  }
}
