/**
 * Which CSG solid a shape belongs to, read from the traversal: below a CSG
 * tree the shape is part of the leaf (`CSGPrimitive`) around it; under a
 * `CSGPartialProduct` it is a primitive of that product on its own.
 */
import { type CSGComplement, CSGOperation, CSGPrimitive, type CSGOperand } from '../../scene/csg.js';
import { SceneError } from '../../scene/errors.js';
import type { Shape } from '../../scene/shape.js';
import type { ActiveAttribute, Engine } from '../core/engine.js';
import { PassPlanningError } from '../core/pass-planner.js';

/** A shape's place in the frame's CSG, or undefined for ordinary shapes. */
export type CSGMembership =
  | {
      readonly form: 'tree';
      /** The outermost CSG node above the shape. */
      readonly root: CSGOperand;
      /** Tells instances of a shared CSG tree apart: the ids on the path to its root. */
      readonly instance: string;
      readonly leaf: CSGPrimitive;
    }
  | {
      readonly form: 'attributes';
      /** The product's attribute as the traversal met it (one per instance). */
      readonly product: ActiveAttribute;
      readonly operation: 'intersection' | 'subtraction';
      readonly convexity: number;
    };

/** How messages name the solid of a membership: its tree's root, or its product attribute. */
export function csgSolidLabel(membership: CSGMembership): string {
  return membership.form === 'tree' ? membership.root.label() : membership.product.attribute.label();
}

/** The CSG membership of `shape` at the engine's current place; throws for trees nested inside a leaf. */
export function csgMembership(shape: Shape, engine: Engine): CSGMembership | undefined {
  const path = engine.path;
  const rootIndex = path.findIndex((n) => n instanceof CSGOperation || n instanceof CSGPrimitive);
  if (rootIndex >= 0) {
    const leafIndex = path.findIndex((n, i) => i >= rootIndex && n instanceof CSGPrimitive);
    const nested = path.find((n, i) => i > leafIndex && (n instanceof CSGOperation || n instanceof CSGPrimitive));
    if (nested) {
      throw new SceneError(
        `${nested.label()} is inside the CSG leaf ${path[leafIndex]!.label()}: a leaf holds the shapes of one solid; put the tree into the CSG operation above instead`,
      );
    }
    if (engine.mono('csg-product')) {
      throw new SceneError(
        `${shape.label()} is in the CSG tree ${path[rootIndex]!.label()} and under ${engine.mono('csg-product')!.attribute.label()}: use one form of CSG declaration for a shape`,
      );
    }
    return {
      form: 'tree',
      root: path[rootIndex] as CSGOperand,
      instance: path
        .slice(0, rootIndex + 1)
        .map((n) => n.id)
        .join('/'),
      leaf: path[leafIndex] as CSGPrimitive,
    };
  }
  const product = engine.mono('csg-product');
  if (!product) return undefined;
  const complement = engine.mono('csg-complement')?.attribute as CSGComplement | undefined;
  return {
    form: 'attributes',
    product,
    operation: complement?.operation ?? 'intersection',
    convexity: complement?.convexity ?? 1,
  };
}

/**
 * Effects that do not yet reach CSG shapes — their techniques draw shapes in passes
 * the CSG pass does not evaluate (highlighting, alternatives), and CSG shapes
 * that would be mirrors themselves — are refused, naming the shape's CSG solid and the effect, rather
 * than drawing the plain primitives there.
 */
export function refuseWithCSG(shape: Shape, engine: Engine, membership: CSGMembership): void {
  const solid = csgSolidLabel(membership);
  const conflict =
    engine.mono('mirror') ??
    engine.mono('silhouette') ??
    engine.mono('halo') ??
    engine.mono('texture-edges') ??
    engine.mono('alternative');
  if (conflict) {
    throw new PassPlanningError(
      `${shape.label()} is part of the CSG solid ${solid} and under ${conflict.attribute.label()}: CSG is evaluated in the camera's view, shadow maps, reflections and depth-peeled transparency so far; CSG mirrors, highlighting and alternatives are not built yet`,
    );
  }
}
