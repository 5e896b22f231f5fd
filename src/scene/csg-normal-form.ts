/**
 * Normal form of a CSG tree: a union of partial products, each an intersection
 * of primitives and complements of primitives — the input every image-based CSG
 * algorithm needs. Goldfeather's rules a–i rewrite a tree into this form; applying
 * them exhaustively is the same as distributing intersection over union and pushing
 * complements to the leaves by De Morgan's laws, which is what this does in one
 * recursion (complement(x ∪ y) = cx ∩ cy, complement(x ∩ y) = cx ∪ cy,
 * complement(x − y) = cx ∪ y).
 */
import { CSGOperation, type CSGOperand, type CSGPrimitive } from './csg.js';

/** One primitive of a partial product, and whether it is complemented (subtracted). */
export interface CSGLiteral {
  /** The CSG leaf. */
  readonly primitive: CSGPrimitive;
  /** Whether the product subtracts it. */
  readonly complemented: boolean;
}

/** A partial product: the intersection of its literals. */
export type CSGProduct = readonly CSGLiteral[];

/**
 * The partial products whose union is `tree`. Products that are empty by their
 * literals alone (a primitive and its own complement) are dropped, repeated literals
 * merged; every product keeps at least one uncomplemented primitive, since a tree's
 * subtrahends are always intersected with something.
 */
export function csgNormalForm(tree: CSGOperand): CSGProduct[] {
  return products(tree, false)
    .map(simplify)
    .filter((p): p is CSGProduct => p !== null);
}

function products(node: CSGOperand, complemented: boolean): CSGLiteral[][] {
  if (!(node instanceof CSGOperation)) return [[{ primitive: node, complemented }]];
  const { left, right } = node;
  switch (node.operator) {
    case 'union':
      return complemented
        ? cross(products(left, true), products(right, true))
        : [...products(left, false), ...products(right, false)];
    case 'intersection':
      return complemented
        ? [...products(left, true), ...products(right, true)]
        : cross(products(left, false), products(right, false));
    case 'subtraction':
      return complemented
        ? [...products(left, true), ...products(right, false)]
        : cross(products(left, false), products(right, true));
  }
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
