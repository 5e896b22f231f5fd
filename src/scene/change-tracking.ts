/**
 * Automatic change tracking through node versions: no
 * manual call. Every mutation takes a stamp from one
 * global clock and propagates it to everything that contains the changed part, so a
 * container's deep stamp is the newest stamp in its subgraph and comparing it with a
 * remembered value is O(1). Internal to src/scene: not re-exported from the index.
 */

let clock = 0;

/** A fresh stamp, newer than every stamp handed out before. */
export function nextStamp(): number {
  return ++clock;
}

/** Key of the method through which a part tells its container that it changed. */
export const partChanged = Symbol('partChanged');

/** Key of the `Dependents` set every trackable part carries. */
export const dependents = Symbol('dependents');

/** Something that contains parts and must learn when one of them changes. */
export interface ChangeListener {
  /**
   * Called when a part changed, with the stamp of the change: adopts it and returns
   * its own containers to pass it on to, or undefined when it had the stamp already.
   */
  [partChanged](stamp: number): Dependents | undefined;
}

/**
 * The containers of one part, counted: the same node may sit twice in one group,
 * and must stay registered until both places are gone.
 */
export class Dependents {
  readonly #counts = new Map<ChangeListener, number>();

  /** Registers one more containment by `listener`. */
  add(listener: ChangeListener): void {
    this.#counts.set(listener, (this.#counts.get(listener) ?? 0) + 1);
  }

  /** Unregisters one containment by `listener`. */
  delete(listener: ChangeListener): void {
    const count = this.#counts.get(listener) ?? 0;
    if (count <= 1) this.#counts.delete(listener);
    else this.#counts.set(listener, count - 1);
  }

  /** Whether nothing contains or listens to the node. */
  get empty(): boolean {
    return this.#counts.size === 0;
  }

  /** Passes a change stamp up to every container, and theirs: a loop, so any depth of nesting works. */
  notify(stamp: number): void {
    const pending: Dependents[] = [this];
    while (pending.length > 0) {
      for (const listener of pending.pop()!.#counts.keys()) {
        const next = listener[partChanged](stamp);
        if (next) pending.push(next);
      }
    }
  }
}
