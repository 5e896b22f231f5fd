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
  return products(tree)
    .map(simplify)
    .filter((p): p is CSGProduct => p !== null);
}

/**
 * The products of `tree`, evaluated bottom-up over an explicit stack, so a tree of
 * any depth works; a union appends its right operand's products to its left's, so a
 * chain of unions stays linear.
 */
function products(tree: CSGOperand): CSGLiteral[][] {
  const results: CSGLiteral[][][] = [];
  const pending: { node: CSGOperand; complemented: boolean; expanded: boolean }[] = [
    { node: tree, complemented: false, expanded: false },
  ];
  while (pending.length > 0) {
    const top = pending.pop()!;
    const { node, complemented } = top;
    if (!(node instanceof CSGOperation)) {
      results.push([[{ primitive: node, complemented }]]);
      continue;
    }
    // De Morgan: under a complement, union and intersection swap, and a subtraction's
    // subtrahend is no longer complemented.
    const rightComplemented = node.operator === 'subtraction' ? !complemented : complemented;
    if (!top.expanded) {
      pending.push({ ...top, expanded: true });
      pending.push({ node: node.right, complemented: rightComplemented, expanded: false });
      pending.push({ node: node.left, complemented, expanded: false });
      continue;
    }
    const right = results.pop()!;
    const left = results.pop()!;
    const intersects = (node.operator === 'union') === complemented;
    results.push(intersects ? cross(left, right, tree) : append(left, right, tree));
  }
  return results[0]!;
}

function append(a: CSGLiteral[][], b: readonly CSGLiteral[][], tree: CSGOperand): CSGLiteral[][] {
  for (const q of b) a.push(q);
  checkSize(a, tree);
  return a;
}

function cross(a: readonly CSGLiteral[][], b: readonly CSGLiteral[][], tree: CSGOperand): CSGLiteral[][] {
  let literals = 0;
  for (const p of a) literals += p.length * b.length;
  for (const q of b) literals += q.length * a.length;
  if (literals > MAX_NORMAL_FORM_LITERALS) tooLarge(tree, literals);
  const out: CSGLiteral[][] = [];
  for (const p of a) for (const q of b) out.push([...p, ...q]);
  return out;
}

function checkSize(list: readonly CSGLiteral[][], tree: CSGOperand): void {
  if (list.length <= MAX_NORMAL_FORM_LITERALS) return;
  tooLarge(tree, list.length);
}

function tooLarge(tree: CSGOperand, literals: number): never {
  throw new SceneError(
    `${tree.label()}: its normal form (a union of intersections of primitives) would hold more than ${MAX_NORMAL_FORM_LITERALS} literals (at least ${literals}); intersections of unions multiply the products: intersect fewer unions, or split the solid`,
  );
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
