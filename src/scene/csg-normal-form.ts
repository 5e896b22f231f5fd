/**
 * Normal form of a CSG tree: a union of partial products, each an intersection
 * of primitives and complements of primitives — the input every image-based CSG
 * algorithm needs. Goldfeather's rules a–i rewrite a tree into this form; applying
 * them exhaustively is the same as distributing intersection over union and pushing
 * complements to the leaves by De Morgan's laws, which is what this does in one
 * bottom-up pass (complement(x ∪ y) = cx ∩ cy, complement(x ∩ y) = cx ∪ cy,
 * complement(x − y) = cx ∪ y).
 */
import { CSGOperation, type CSGOperand, type CSGPrimitive } from './csg.js';
import { SceneError } from './errors.js';

/** One primitive of a partial product, and whether it is complemented (subtracted). */
export interface CSGLiteral {
  /** The CSG leaf. */
  readonly primitive: CSGPrimitive;
  /** Whether the product subtracts it. */
  readonly complemented: boolean;
}

/** A partial product: the intersection of its literals. */
export type CSGProduct = readonly CSGLiteral[];

/** Literals (products × their primitives) a normal form may hold; an intersection of unions multiplies them. */
export const MAX_NORMAL_FORM_LITERALS = 1 << 20;

/**
 * The partial products whose union is `tree`. Products that are empty by their
 * literals alone (a primitive and its own complement) are dropped, repeated literals
 * merged; every product keeps at least one uncomplemented primitive, since a tree's
 * subtrahends are always intersected with something. Throws `SceneError` naming the
 * tree when the form would exceed `MAX_NORMAL_FORM_LITERALS`.
 */
export function csgNormalForm(tree: CSGOperand): CSGProduct[] {
  // Counted first, by numbers, each shared subtree once: a tree that would explode is
  // refused before any product is built.
  const [, literals] = bottomUp<readonly [number, number]>(
    tree,
    () => [1, 1],
    ([pa, la], [pb, lb], intersects) => (intersects ? [pa * pb, la * pb + lb * pa] : [pa + pb, la + lb]),
    new Map(),
  );
  if (literals > MAX_NORMAL_FORM_LITERALS)
    throw new SceneError(
      `${tree.label()}: its normal form (a union of intersections of primitives) would hold ${literals.toExponential(2)} literals, more than ${MAX_NORMAL_FORM_LITERALS}; intersections of unions multiply the products: intersect fewer unions, or split the solid`,
    );
  return bottomUp<CSGLiteral[][]>(
    tree,
    (primitive, complemented) => [[{ primitive, complemented }]],
    // A union appends its right operand's products to its left's, so a chain of unions stays linear.
    (a, b, intersects) => {
      if (intersects) return cross(a, b);
      for (const q of b) a.push(q);
      return a;
    },
  )
    .map(simplify)
    .filter((p): p is CSGProduct => p !== null);
}

/**
 * Evaluates `tree` bottom-up over an explicit stack, so a tree of any depth works:
 * `leaf` gives a primitive's value, `combine` an operation's from its operands' and
 * whether it intersects them (De Morgan: under a complement, union and intersection
 * swap, and a subtraction's subtrahend is no longer complemented). With `memo`, a
 * subtree shared by several operations is evaluated once.
 */
function bottomUp<T>(
  tree: CSGOperand,
  leaf: (primitive: CSGPrimitive, complemented: boolean) => T,
  combine: (left: T, right: T, intersects: boolean) => T,
  memo?: Map<CSGOperand, [T | undefined, T | undefined]>,
): T {
  const results: T[] = [];
  const pending: { node: CSGOperand; complemented: boolean; expanded: boolean }[] = [
    { node: tree, complemented: false, expanded: false },
  ];
  while (pending.length > 0) {
    const top = pending.pop()!;
    const { node, complemented } = top;
    const known = memo?.get(node)?.[+complemented];
    if (known !== undefined) {
      results.push(known);
      continue;
    }
    if (!(node instanceof CSGOperation)) {
      results.push(remember(memo, node, complemented, leaf(node, complemented)));
      continue;
    }
    if (!top.expanded) {
      pending.push({ ...top, expanded: true });
      const rightComplemented = node.operator === 'subtraction' ? !complemented : complemented;
      pending.push({ node: node.right, complemented: rightComplemented, expanded: false });
      pending.push({ node: node.left, complemented, expanded: false });
      continue;
    }
    const right = results.pop()!;
    const left = results.pop()!;
    const intersects = (node.operator === 'union') === complemented;
    results.push(remember(memo, node, complemented, combine(left, right, intersects)));
  }
  return results[0]!;
}

function remember<T>(
  memo: Map<CSGOperand, [T | undefined, T | undefined]> | undefined,
  node: CSGOperand,
  complemented: boolean,
  value: T,
): T {
  if (memo) {
    const entry = memo.get(node) ?? [undefined, undefined];
    entry[+complemented] = value;
    memo.set(node, entry);
  }
  return value;
}

function cross(a: readonly CSGLiteral[][], b: readonly CSGLiteral[][]): CSGLiteral[][] {
  const out: CSGLiteral[][] = [];
  for (const p of a) for (const q of b) out.push([...p, ...q]);
  return out;
}

function simplify(product: readonly CSGLiteral[]): CSGProduct | null {
  const seen = new Map<CSGPrimitive, boolean>();
  const out: CSGLiteral[] = [];
  for (const literal of product) {
    const before = seen.get(literal.primitive);
    if (before === undefined) {
      seen.set(literal.primitive, literal.complemented);
      out.push(literal);
    } else if (before !== literal.complemented) {
      return null;
    }
  }
  return out;
}
