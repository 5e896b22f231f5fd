/**
 * Shape: a node that draws a mesh. Its own attributes apply to it alone, as
 * if it were a group holding those attributes and then the geometry.
 */
import { dependents } from './change-tracking.js';
import { Attribute } from './attribute.js';
import { InvalidValueError } from './errors.js';
import { Material, type MaterialOptions } from './material.js';
import { type Bounds, Mesh } from './mesh.js';
import { deformedBounds } from './deformation.js';
import { morphWeightsOf } from './mesh-deformation.js';
import { Skeleton } from './skeleton.js';
import { SceneNode, type NodeOptions } from './node.js';
import { invalid, knownOptions } from './validation.js';

/** Options of a shape. */
export interface ShapeOptions extends NodeOptions {
  /** Attributes local to this shape, applied in order before it is drawn. */
  attributes?: readonly Attribute[];
  /** Shorthand that appends a material (given or made from options) to `attributes`. */
  material?: Material | MaterialOptions;
  /** The joints that pose a skinned mesh; without one a skinned mesh is drawn in its bind pose. */
  skeleton?: Skeleton;
  /** Weights of the mesh's morph targets; default the mesh's `defaultMorphWeights`. */
  morphWeights?: ArrayLike<number>;
}

/** A node that draws one mesh. */
export class Shape extends SceneNode {
  #geometry: Mesh;
  #attributes: Attribute[];
  #skeleton: Skeleton | undefined;
  #morphWeights: Float32Array;
  #bounds: { version: number; skeleton: number; value: Bounds } | undefined;

  constructor(geometry: Mesh, options: ShapeOptions = {}, ...extra: unknown[]) {
    super(options);
    knownOptions(this, options, ['name', 'attributes', 'material', 'skeleton', 'morphWeights']);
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
    this.#morphWeights =
      options.morphWeights === undefined
        ? geometry.defaultMorphWeights
        : morphWeightsOf(this.label(), options.morphWeights, geometry.morphTargets.length);
    this.#skeleton = this.#validateSkeleton(options.skeleton, geometry);
    this.#skeleton?.[dependents].add(this);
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
    this.#validateSkeleton(this.#skeleton, mesh);
    this.#geometry[dependents].delete(this);
    this.#geometry = mesh;
    if (this.#morphWeights.length !== mesh.morphTargets.length) this.#morphWeights = mesh.defaultMorphWeights;
    mesh[dependents].add(this);
    this.touch();
  }

  /** The skeleton posing the (skinned) mesh, if any. */
  get skeleton(): Skeleton | undefined {
    return this.#skeleton;
  }

  set skeleton(skeleton: Skeleton | undefined) {
    this.#validateSkeleton(skeleton, this.#geometry);
    this.#skeleton?.[dependents].delete(this);
    this.#skeleton = skeleton;
    skeleton?.[dependents].add(this);
    this.touch();
  }

  /** The weights of the mesh's morph targets (a copy; assign to change them, one per target). */
  get morphWeights(): Float32Array {
    return this.#morphWeights.slice();
  }

  set morphWeights(weights: ArrayLike<number>) {
    this.#morphWeights = morphWeightsOf(this.label(), weights, this.#geometry.morphTargets.length);
    this.touch();
  }

  /** @internal The current morph weights without a copy, for the renderer. */
  get currentMorphWeights(): Float32Array {
    return this.#morphWeights;
  }

  /** Whether the mesh is posed by a skeleton or has morph targets, so its geometry moves without a mesh change. */
  get deforms(): boolean {
    return this.#skeleton !== undefined || this.#geometry.morphTargets.length > 0;
  }

  /**
   * Object-space bounds of what is drawn: the mesh's, or for a deforming shape a box
   * that holds its current pose (morphed by the current weights, then each joint's
   * share of the vertices moved by that joint's matrix). Cached until the pose changes.
   */
  get bounds(): Bounds {
    if (!this.deforms) return this.#geometry.bounds;
    const version = this.deepVersion();
    const skeleton = this.#skeleton?.version ?? -1;
    if (this.#bounds?.version !== version || this.#bounds.skeleton !== skeleton)
      this.#bounds = {
        version,
        skeleton,
        value: deformedBounds(this.#geometry, this.#skeleton, this.#morphWeights),
      };
    return this.#bounds.value;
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

  #validateSkeleton(skeleton: unknown, mesh: Mesh): Skeleton | undefined {
    if (skeleton === undefined) return undefined;
    if (!(skeleton instanceof Skeleton)) invalid(this, 'skeleton', 'a Skeleton', skeleton);
    const skin = mesh.skin;
    if (!skin)
      throw new InvalidValueError(this.label(), 'skeleton', `${mesh.label()} has no skin (joints and weights) to pose`);
    if (skin.jointCount > skeleton.joints.length)
      throw new InvalidValueError(
        this.label(),
        'skeleton',
        `${skeleton.label()} has ${skeleton.joints.length} joints, but ${mesh.label()} uses joint ${skin.jointCount - 1}`,
      );
    return skeleton;
  }

  #validateAttributes(list: Attribute[]): Attribute[] {
    list.forEach((a, i) => {
      if (!(a instanceof Attribute)) invalid(this, `attributes[${i}]`, 'an Attribute', a);
    });
    return list;
  }
}
