/**
 * Shape: a node that draws a mesh. Its own attributes apply to it alone, as
 * if it were a group holding those attributes and then the geometry.
 */
import { dependents } from './change-tracking.js';
import { Attribute } from './attribute.js';
import { InvalidValueError } from './errors.js';
import { Material, type MaterialOptions } from './material.js';
import { Mesh } from './mesh.js';
import { SceneNode, type NodeOptions } from './node.js';
import { invalid, knownOptions } from './validation.js';

/** Options of a shape. */
export interface ShapeOptions extends NodeOptions {
  /** Attributes local to this shape, applied in order before it is drawn. */
  attributes?: readonly Attribute[];
  /** Shorthand that appends a material (given or made from options) to `attributes`. */
  material?: Material | MaterialOptions;
}

/** A node that draws one mesh. */
export class Shape extends SceneNode {
  #geometry: Mesh;
  #attributes: Attribute[];

  constructor(geometry: Mesh, options: ShapeOptions = {}, ...extra: unknown[]) {
    super(options);
    knownOptions(this, options, ['name', 'attributes', 'material']);
    if (extra.length > 0) {
      throw new InvalidValueError(
        this.label(),
        'arguments',
        'takes (geometry, options); give a material as { material: {...} } or as an attribute before the shape',
      );
    }
    this.#geometry = this.#validateGeometry(geometry);
    const attributes = [...(options.attributes ?? [])];
    if (options.material !== undefined) {
      attributes.push(options.material instanceof Material ? options.material : new Material(options.material));
    }
    this.#attributes = this.#validateAttributes(attributes);
    geometry[dependents].add(this);
    for (const attribute of this.#attributes) attribute[dependents].add(this);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'Shape';
  }

  /** The mesh drawn. */
  get geometry(): Mesh {
    return this.#geometry;
  }

  set geometry(mesh: Mesh) {
    this.#validateGeometry(mesh);
    this.#geometry[dependents].delete(this);
    this.#geometry = mesh;
    mesh[dependents].add(this);
    this.touch();
  }

  /** The local attributes in application order. */
  get attributes(): readonly Attribute[] {
    return this.#attributes;
  }

  set attributes(list: readonly Attribute[]) {
    const next = this.#validateAttributes([...list]);
    for (const attribute of this.#attributes) attribute[dependents].delete(this);
    this.#attributes = next;
    for (const attribute of next) attribute[dependents].add(this);
    this.touch();
  }

  /** The last local material, if any (the one in effect for this shape among its own attributes). */
  get material(): Material | undefined {
    for (let i = this.#attributes.length - 1; i >= 0; i--) {
      const attribute = this.#attributes[i];
      if (attribute instanceof Material) return attribute;
    }
    return undefined;
  }

  /** Appends a local attribute. */
  addAttribute(attribute: Attribute): this {
    this.attributes = [...this.#attributes, attribute];
    return this;
  }

  /** Removes a local attribute; returns whether it was there. */
  removeAttribute(attribute: Attribute): boolean {
    const index = this.#attributes.indexOf(attribute);
    if (index < 0) return false;
    this.attributes = this.#attributes.filter((_, i) => i !== index);
    return true;
  }

  #validateGeometry(mesh: unknown): Mesh {
    if (!(mesh instanceof Mesh)) invalid(this, 'geometry', 'a Mesh', mesh);
    return mesh;
  }

  #validateAttributes(list: Attribute[]): Attribute[] {
    list.forEach((a, i) => {
      if (!(a instanceof Attribute)) invalid(this, `attributes[${i}]`, 'an Attribute', a);
    });
    return list;
  }
}
