/**
 * CSG in the scene graph, in two forms:
 * - **nodes:** a CSG tree of `CSGUnion`, `CSGIntersection` and `CSGSubtraction`, each
 *   with exactly two operands, and `CSGPrimitive` leaves — a closed solid made of the
 *   shapes, transforms and attributes inside it. The renderer normalises the tree into a
 *   union of partial products itself;
 * - **attributes:** `CSGPartialProduct` before the shapes of one partial product, each
 *   shape one primitive, with `CSGComplement` saying which are subtracted (and how
 *   convex each is). Removing the attribute shows the plain primitives again.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import { SceneError } from './errors.js';
import { Group } from './group.js';
import type { NodeOptions } from './node.js';
import type { SceneNode } from './node.js';
import { integerInRange, invalid, knownOptions, oneOf } from './validation.js';

/** Options of a CSG leaf. */
export interface CSGPrimitiveOptions extends NodeOptions {
  /** The most front faces a ray can meet on the solid: 1 for convex solids (default), 2 for a torus, … (1–64). */
  convexity?: number;
}

/**
 * A leaf of a CSG tree: the shapes inside it (with their attributes) together form one
 * closed solid, e.g. a tube and its two caps. They must share one placement: the CSG
 * library draws a primitive with one matrix, so transforms go before the leaf's shapes
 * as a whole, not between them.
 */
export class CSGPrimitive extends Group {
  /** CSG solids are drawn by the CSG module. */
  override get requiredModule(): RequiredModule {
    return { module: 'csgEffects', what: 'a CSG solid' };
  }

  #convexity: number;

  constructor(children: readonly SceneNode[], options: CSGPrimitiveOptions = {}) {
    super(children, options);
    knownOptions(this, options, ['name', 'convexity'], {
      operation: 'the tree says how a leaf is combined: put it under a CSGSubtraction',
    });
    this.#convexity = integerInRange(this, 'convexity', options.convexity ?? 1, 1, 64);
  }

  /** @inheritdoc */
  override get kind(): string {
    return 'CSGPrimitive';
  }

  /** The most front faces a ray can meet on the solid. */
  get convexity(): number {
    return this.#convexity;
  }

  set convexity(value: number) {
    this.#convexity = integerInRange(this, 'convexity', value, 1, 64);
    this.touch();
  }
}

/** An operand of a CSG operation: another operation or a leaf. */
export type CSGOperand = CSGOperation | CSGPrimitive;

/** How a CSG operation combines its operands. */
export type CSGOperator = 'union' | 'intersection' | 'subtraction';

/**
 * An inner node of a CSG tree with exactly two operands. It is a Group of those two
 * for traversal, but its children are set through `left` and `right` only.
 */
export abstract class CSGOperation extends Group {
  /** CSG solids are drawn by the CSG module. */
  override get requiredModule(): RequiredModule {
    return { module: 'csgEffects', what: 'a CSG solid' };
  }

  /** How the operands combine. */
  abstract readonly operator: CSGOperator;

  constructor(left: CSGOperand, right: CSGOperand, options: NodeOptions = {}) {
    super([], options);
    knownOptions(this, options, ['name']);
    super.add(this.#operand('left', left), this.#operand('right', right));
  }

  /** The first operand (for a subtraction, what is carved). */
  get left(): CSGOperand {
    return this.children[0] as CSGOperand;
  }

  set left(value: CSGOperand) {
    this.#replace(0, this.#operand('left', value));
  }

  /** The second operand (for a subtraction, what is carved away). */
  get right(): CSGOperand {
    return this.children[1] as CSGOperand;
  }

  set right(value: CSGOperand) {
    this.#replace(1, this.#operand('right', value));
  }

  /** A CSG operation has exactly two operands: set `left` or `right` instead. */
  override add(..._nodes: SceneNode[]): this {
    throw new SceneError(`${this.label()} has exactly two operands; set .left or .right instead of add()`);
  }

  /** @inheritdoc */
  override insert(_index: number, _node: SceneNode): this {
    throw new SceneError(`${this.label()} has exactly two operands; set .left or .right instead of insert()`);
  }

  /** @inheritdoc */
  override remove(_node: SceneNode): boolean {
    throw new SceneError(`${this.label()} has exactly two operands; set .left or .right instead of remove()`);
  }

  /** @inheritdoc */
  override clear(): void {
    throw new SceneError(`${this.label()} has exactly two operands; set .left or .right instead of clear()`);
  }

  #replace(index: number, node: CSGOperand): void {
    const [left, right] = this.children as readonly CSGOperand[];
    const next = index === 0 ? [node, right!] : [left!, node];
    // Group's own mutators keep the cycle checks and change notification.
    Group.prototype.clear.call(this);
    Group.prototype.add.call(this, ...next);
  }

  #operand(property: string, value: unknown): CSGOperand {
    if (!(value instanceof CSGOperation) && !(value instanceof CSGPrimitive)) {
      return invalid(
        this,
        property,
        'a CSGPrimitive or another CSG operation (CSGUnion, CSGIntersection, CSGSubtraction)',
        value,
      );
    }
    return value;
  }
}

/** Everything in either operand. */
export class CSGUnion extends CSGOperation {
  /** @inheritdoc */
  readonly operator = 'union';

  /** @inheritdoc */
  override get kind(): string {
    return 'CSGUnion';
  }
}

/** What both operands share. */
export class CSGIntersection extends CSGOperation {
  /** @inheritdoc */
  readonly operator = 'intersection';

  /** @inheritdoc */
  override get kind(): string {
    return 'CSGIntersection';
  }
}

/** The left operand with the right one carved away. */
export class CSGSubtraction extends CSGOperation {
  /** @inheritdoc */
  readonly operator = 'subtraction';

  /** @inheritdoc */
  override get kind(): string {
    return 'CSGSubtraction';
  }
}

/**
 * Starts a partial product (mono, abstract, type `csg-product`): every shape after it
 * is one primitive of the product — a closed solid, intersected unless a
 * `CSGComplement` says it is subtracted.
 */
export class CSGPartialProduct extends Attribute {
  /** CSG solids are drawn by the CSG module. */
  override get requiredModule(): RequiredModule {
    return { module: 'csgEffects', what: 'a CSG solid' };
  }

  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'csg-product';

  constructor(options: NodeOptions = {}) {
    super(options);
    knownOptions(this, options, ['name']);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'CSGPartialProduct';
  }
}

/** Options of a complement. */
export interface CSGComplementOptions extends NodeOptions {
  /** Whether the shapes after it are intersected with the product or subtracted from it; default `subtraction`. */
  operation?: 'intersection' | 'subtraction';
  /** The most front faces a ray can meet on each of those shapes (1–64); default 1. */
  convexity?: number;
}

/**
 * How the primitives after it join their partial product (mono, abstract, type
 * `csg-complement`): subtracted (`x − y = x ∩ complement(y)`, hence the name) or
 * intersected, and their convexity.
 */
export class CSGComplement extends Attribute {
  /** @inheritdoc */
  readonly multiplicity = 'mono';
  /** @inheritdoc */
  readonly category = 'abstract';
  /** @inheritdoc */
  readonly attributeType = 'csg-complement';
  #operation: 'intersection' | 'subtraction';
  #convexity: number;

  constructor(options: CSGComplementOptions = {}) {
    super(options);
    knownOptions(this, options, ['name', 'operation', 'convexity'], { complement: 'use operation: "subtraction"' });
    this.#operation = oneOf(this, 'operation', options.operation ?? 'subtraction', [
      'intersection',
      'subtraction',
    ] as const);
    this.#convexity = integerInRange(this, 'convexity', options.convexity ?? 1, 1, 64);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'CSGComplement';
  }

  /** Intersected or subtracted. */
  get operation(): 'intersection' | 'subtraction' {
    return this.#operation;
  }

  set operation(value: 'intersection' | 'subtraction') {
    this.#operation = oneOf(this, 'operation', value, ['intersection', 'subtraction'] as const);
    this.touch();
  }

  /** The most front faces a ray can meet on each shape. */
  get convexity(): number {
    return this.#convexity;
  }

  set convexity(value: number) {
    this.#convexity = integerInRange(this, 'convexity', value, 1, 64);
    this.touch();
  }
}
