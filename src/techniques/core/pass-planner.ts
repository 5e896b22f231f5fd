/**
 * Orders a frame's passes from their declarations and allocates stencil bits between
 * techniques. Rules, all derived from what the
 * passes declare:
 * - a texture or stencil name is written before it is read;
 * - a pass that reads depth without writing it follows the passes that write depth;
 * - colour is composed in mode order: replace < add < over < overlay;
 * - otherwise passes keep the order in which they were requested.
 * Stencil names get disjoint bits while their lifetimes (first to last use in the
 * planned order) overlap, and may share bits when they do not.
 */
import { colorModeOrder, describeResource, type PassDeclaration, type PassResource } from './pass-declaration.js';

/** Who requests passes (a technique), named for plans and errors. */
export interface PassOwner {
  /** Names the owner and the attribute it evaluates. */
  readonly label: string;
}

/** A pass request with who made it (a technique, named after the attribute it evaluates). */
export interface PassRequest<Owner extends PassOwner = PassOwner> {
  /** What the pass is, reads and writes. */
  readonly declaration: PassDeclaration;
  /** The technique that requested it. */
  readonly owner: Owner;
}

/** Where a stencil name's bits are: `mask` selects them, `shift` is the lowest bit. */
export interface StencilAllocation {
  /** The stencil name passes declared. */
  readonly name: string;
  /** How many bits it has. */
  readonly bits: number;
  /** Its lowest bit. */
  readonly shift: number;
  /** Its bits as a mask. */
  readonly mask: number;
}

/** The planner's result: passes in execution order and the stencil layout. */
export interface PassPlan<Owner extends PassOwner = PassOwner> {
  /** The passes in execution order. */
  readonly passes: readonly PassRequest<Owner>[];
  /** Where each stencil name's bits are. */
  readonly stencil: ReadonlyMap<string, StencilAllocation>;
  /**
   * Stencil names to clear before a pass (by pass name): bits that another name used
   * earlier in the frame, so the new user starts from zero as the first one did.
   */
  readonly stencilClears: ReadonlyMap<string, readonly string[]>;
}

/** Base of the errors that refuse a combination of effects. */
export class PassPlanningError extends Error {
  constructor(message: string) {
    super(message);
    this.name = new.target.name;
  }
}

/** The passes' declarations contradict each other. */
export class PassCycleError extends PassPlanningError {}

/** A pass reads a texture or stencil name that no pass writes. */
export class MissingResourceError extends PassPlanningError {}

/** The techniques of a frame need more stencil bits at once than the buffer has. */
export class StencilBudgetError extends PassPlanningError {}

function named(r: PassResource): string | undefined {
  return r.kind === 'texture' || r.kind === 'stencil' ? `${r.kind}:${r.name}` : undefined;
}

function passLabel(p: PassRequest): string {
  return `pass "${p.declaration.name}" of ${p.owner.label}`;
}

/** Orders `requests` and allocates `stencilBits` bits among their stencil names. */
export function planPasses<Owner extends PassOwner>(
  requests: readonly PassRequest<Owner>[],
  stencilBits: number,
): PassPlan<Owner> {
  const names = new Set<string>();
  for (const r of requests) {
    if (names.has(r.declaration.name))
      throw new PassPlanningError(`two passes are named "${r.declaration.name}" (${r.owner.label})`);
    names.add(r.declaration.name);
  }
  const edges = dependencyEdges(requests);
  const order = stableTopologicalOrder(requests, edges);
  const passes = order.map((i) => requests[i]!);
  return { passes, ...allocateStencil(passes, stencilBits) };
}

function dependencyEdges(requests: readonly PassRequest[]): Map<number, Set<number>> {
  const edges = new Map<number, Set<number>>();
  const addEdge = (from: number, to: number) => {
    if (from === to) return;
    let set = edges.get(from);
    if (!set) edges.set(from, (set = new Set()));
    set.add(to);
  };
  const writers = new Map<string, number[]>();
  requests.forEach((r, i) => {
    for (const w of r.declaration.writes ?? []) {
      const key = named(w);
      if (key) writers.set(key, [...(writers.get(key) ?? []), i]);
    }
  });
  requests.forEach((r, i) => {
    const writes = r.declaration.writes ?? [];
    for (const read of r.declaration.reads ?? []) {
      const key = named(read);
      if (key) {
        const from = writers.get(key);
        if (!from)
          throw new MissingResourceError(
            `${passLabel(r)} reads ${describeResource(read)}, which no pass of this frame writes`,
          );
        for (const w of from) if (!writes.some((x) => named(x) === key)) addEdge(w, i);
      }
      if (read.kind === 'depth' && !writes.some((x) => x.kind === 'depth')) {
        requests.forEach((other, j) => {
          if ((other.declaration.writes ?? []).some((x) => x.kind === 'depth')) addEdge(j, i);
        });
      }
    }
  });
  const colorMode = (r: PassRequest) => {
    const c = (r.declaration.writes ?? []).find((x) => x.kind === 'color');
    return c && c.kind === 'color' ? colorModeOrder[c.mode] : undefined;
  };
  requests.forEach((a, i) => {
    const ma = colorMode(a);
    if (ma === undefined) return;
    requests.forEach((b, j) => {
      const mb = colorMode(b);
      if (mb !== undefined && ma < mb) addEdge(i, j);
    });
  });
  return edges;
}

// Kahn's algorithm, always taking the earliest-requested ready pass, so passes
// without a declared relation keep their request order.
function stableTopologicalOrder(requests: readonly PassRequest[], edges: Map<number, Set<number>>): number[] {
  const indegree = requests.map(() => 0);
  for (const targets of edges.values()) for (const t of targets) indegree[t]!++;
  const ready = indegree.flatMap((d, i) => (d === 0 ? [i] : []));
  const order: number[] = [];
  while (ready.length > 0) {
    ready.sort((a, b) => a - b);
    const next = ready.shift()!;
    order.push(next);
    for (const t of edges.get(next) ?? []) if (--indegree[t]! === 0) ready.push(t);
  }
  if (order.length < requests.length) {
    const stuck = requests.filter((_, i) => !order.includes(i));
    throw new PassCycleError(
      `these passes cannot be ordered, their reads and writes depend on each other in a circle: ${stuck.map(passLabel).join('; ')}`,
    );
  }
  return order;
}

function allocateStencil(
  passes: readonly PassRequest[],
  stencilBits: number,
): Pick<PassPlan, 'stencil' | 'stencilClears'> {
  interface Lifetime {
    name: string;
    bits: number;
    counter: boolean;
    first: number;
    last: number;
    owners: Set<string>;
  }
  const lifetimes = new Map<string, Lifetime>();
  passes.forEach((p, index) => {
    for (const r of [...(p.declaration.reads ?? []), ...(p.declaration.writes ?? [])]) {
      if (r.kind !== 'stencil') continue;
      if (!(Number.isInteger(r.bits) && r.bits >= 1))
        throw new PassPlanningError(
          `${passLabel(p)} asks for ${r.bits} stencil bits for "${r.name}"; ask for a positive whole number`,
        );
      const life = lifetimes.get(r.name);
      if (!life)
        lifetimes.set(r.name, {
          name: r.name,
          bits: r.bits,
          counter: r.counter ?? false,
          first: index,
          last: index,
          owners: new Set([p.owner.label]),
        });
      else {
        if (life.bits !== r.bits)
          throw new PassPlanningError(
            `stencil "${r.name}" is declared with ${life.bits} and with ${r.bits} bits (${passLabel(p)})`,
          );
        life.last = index;
        life.counter ||= r.counter ?? false;
        life.owners.add(p.owner.label);
      }
    }
  });
  const result = new Map<string, StencilAllocation>();
  const placed: Array<Lifetime & { shift: number }> = [];
  const label = (p: Lifetime) => `"${p.name}" (${p.bits} bit${p.bits === 1 ? '' : 's'}, ${[...p.owners].join(', ')})`;
  // Counters first: increments carry upwards from bit 0, so a counter must own the lowest bits.
  const order = [...lifetimes.values()].sort((a, b) => Number(b.counter) - Number(a.counter) || a.first - b.first);
  for (const life of order) {
    const overlapping = placed.filter((p) => p.first <= life.last && life.first <= p.last);
    let used = 0;
    for (const p of overlapping) used |= ((1 << p.bits) - 1) << p.shift;
    let shift = -1;
    for (let s = 0; s + life.bits <= stencilBits && (s === 0 || !life.counter); s++) {
      if ((used & (((1 << life.bits) - 1) << s)) === 0) {
        shift = s;
        break;
      }
    }
    if (shift < 0) {
      const needs = `${[...life.owners].join(', ')} needs ${life.bits} stencil bit${life.bits === 1 ? '' : 's'} for "${life.name}"`;
      throw new StencilBudgetError(
        life.counter && life.bits <= stencilBits
          ? `${needs} as a counter (the lowest bits) while ${overlapping
              .filter((p) => p.shift === 0)
              .map(label)
              .join(' and ')} counts in them too; remove one of these effects`
          : `${needs} while ${overlapping.map(label).join(' and ')} hold${overlapping.length === 1 ? 's' : ''} bits of the ${stencilBits}-bit stencil buffer; ` +
              'remove one of these effects or give one of them fewer bits',
      );
    }
    placed.push({ ...life, shift });
    result.set(life.name, { name: life.name, bits: life.bits, shift, mask: ((1 << life.bits) - 1) << shift });
  }
  // A name starts from zero bits: clear them where another name used them earlier in the frame.
  const clears = new Map<string, string[]>();
  for (const life of [...placed].sort((a, b) => a.first - b.first)) {
    const mask = result.get(life.name)!.mask;
    if (placed.some((p) => p !== life && p.last < life.first && (result.get(p.name)!.mask & mask) !== 0)) {
      const first = passes[life.first]!.declaration.name;
      clears.set(first, [...(clears.get(first) ?? []), life.name]);
    }
  }
  return { stencil: result, stencilClears: clears };
}
