/**
 * Which CSG solid a shape belongs to, read from the traversal: below a CSG
 * tree the shape is part of the leaf (`CSGPrimitive`) around it; under a
 * `CSGPartialProduct` it is a primitive of that product on its own.
 */
import { type CSGComplement, CSGOperation, CSGPrimitive, type CSGOperand } from '../../scene/csg.js';
import { SceneError } from '../../scene/errors.js';
import { EnvironmentMirror } from '../../scene/mirror.js';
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
 * Effects a CSG shape cannot be under, refused naming the shape's solid and the effect
 * rather than drawing the plain primitives there: a CSG solid as a planar mirror; an
 * alternative seen in a reflection, where alternatives blend every face they draw, not
 * a front layer (a solid has no faces to draw there but its primitives').
 */
export function refuseWithCSG(shape: Shape, engine: Engine, membership: CSGMembership): void {
  const solid = csgSolidLabel(membership);
  const mirror = engine.mono('mirror');
  if (mirror && !(mirror.attribute instanceof EnvironmentMirror))
    throw new PassPlanningError(
      `${shape.label()} is part of the CSG solid ${solid} and under ${mirror.attribute.label()}: a planar mirror marks its region by drawing its facet, and a solid's visible surface exists only in its depth image; make the solid an EnvironmentMirror, or the mirror a plain Facet`,
    );
  const alternative = engine.mono('alternative');
  const mirrored = engine.poly('mirrored')[0];
  if (alternative && mirrored)
    throw new PassPlanningError(
      `${shape.label()} is part of the CSG solid ${solid}, under ${alternative.attribute.label()} and ${mirrored.attribute.label()}: a reflected view blends an Alternative's faces as it draws them, without finding its front layer, and a CSG solid has no faces of its own to draw there; leave the solid out of the reflection or give it a material alpha below 1 instead (transparent CSG is depth-peeled, in reflections too)`,
    );
}

/** The attribute kinds a CSG solid takes as a whole, from its image. */
const WHOLE_SOLID = ['silhouette', 'halo', 'texture-edges', 'alternative'] as const;

/**
 * Checks that every CSG solid is highlighted, and shown as an alternative, as a whole:
 * its outline, glow, strokes and front layer come from the solid's image, so all its
 * shapes must be under the same Silhouette, Halo, TextureEdges and Alternative (or none).
 */
export class WholeSolidHighlights {
  private readonly solids = new Map<unknown, { shape: Shape; attributes: readonly (ActiveAttribute | undefined)[] }>();

  /** Records `shape`'s highlights in its solid; throws naming both shapes when they differ from another shape's. */
  check(shape: Shape, engine: Engine, membership: CSGMembership): void {
    const key = membership.form === 'tree' ? membership.instance : membership.product;
    const attributes = WHOLE_SOLID.map((kind) => engine.mono(kind));
    const first = this.solids.get(key);
    if (!first) {
      this.solids.set(key, { shape, attributes });
      return;
    }
    const i = attributes.findIndex((a, k) => a?.attribute !== first.attributes[k]?.attribute);
    if (i < 0) return;
    const highlight = (attributes[i] ?? first.attributes[i])!.attribute;
    throw new PassPlanningError(
      `${first.shape.label()} and ${shape.label()} are parts of the CSG solid ${csgSolidLabel(membership)}, and only one is under ${highlight.label()}: a CSG solid takes it as a whole, from its image; put the ${highlight.kind} above the CSG tree or partial product`,
    );
  }
}
