/**
 * Attributes: properties for the geometry that follows them in their group.
 * Multiplicity decides how attributes of one type combine, category how they are
 * evaluated.
 */
import { SceneNode } from './node.js';

/** `mono`: one of a type is in effect, a later one replaces it; `poly`: they accumulate as a set. */
export type AttributeMultiplicity = 'mono' | 'poly';

/**
 * `concrete`: one render state; `aggregating`: several states at once (a material);
 * `abstract`: an effect with no direct GL state, evaluated by techniques.
 */
export type AttributeCategory = 'concrete' | 'aggregating' | 'abstract';

/** A property node for the siblings that follow it. */
export abstract class Attribute extends SceneNode {
  /** How attributes of the same `attributeType` combine. */
  abstract readonly multiplicity: AttributeMultiplicity;
  /** How the attribute is evaluated. */
  abstract readonly category: AttributeCategory;
  /** The key of its mono stack or poly set, e.g. `material`, `texture`, `light`. */
  abstract readonly attributeType: string;
}
