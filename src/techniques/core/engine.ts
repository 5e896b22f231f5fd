/**
 * The evaluation context: a depth-first traversal with enter/leave that keeps
 * a stack per mono attribute type, a set per poly attribute type, the transform
 * stack and the render-state stack. What a node changes inside a group is undone
 * when the traversal leaves the group, so nothing leaks to the group's siblings.
 */
import { mat3, mat4, vec3, type ReadonlyMat4 } from 'gl-matrix';
import { RenderStateStackError, type RenderStateChange, type RenderStateStack } from '../../gl/render-state.js';
import { Attribute } from '../../scene/attribute.js';
import { SceneCycleError } from '../../scene/errors.js';
import { Group } from '../../scene/group.js';
import { Highlight, HighlightStyles } from '../../scene/highlight.js';
import { Material } from '../../scene/material.js';
import type { SceneNode } from '../../scene/node.js';
import { Scene } from '../../scene/scene.js';
import { Shape } from '../../scene/shape.js';
import { Switch } from '../../scene/switch.js';
import { Texture } from '../../scene/texture.js';
import { Transform, matrix64 } from '../../scene/transform.js';

/** An attribute in effect, with the transform that was current where the traversal met it. */
export interface ActiveAttribute {
  /** The attribute. */
  readonly attribute: Attribute;
  /** Object → world where the traversal met it, float64. */
  readonly worldMatrix: ReadonlyMat4;
}

/** Callbacks of a traversal; each receives the engine to query the current state. */
export interface TraversalVisitor {
  /**
   * Called before a node takes effect; returning `false` skips it: a group's subtree
   * is not visited, an attribute or transform is not applied, a shape is not drawn,
   * and `leave` is not called for it.
   */
  enter?(node: SceneNode, engine: Engine): undefined | false;
  /** Called after a node took effect (for a group: after its changes were undone). */
  leave?(node: SceneNode, engine: Engine): void;
  /** Called for each shape, with its local attributes in effect. */
  shape?(shape: Shape, engine: Engine): void;
}

/** Options of an engine. */
export interface EngineOptions {
  /** Where `pushState`/`popState` go; without one they throw. */
  stateStack?: RenderStateStack;
  /**
   * The style sheet logical `Highlight`s resolve against; default the
   * traversed Scene's, or `HighlightStyles.defaults()` below a root that is no Scene.
   */
  highlightStyles?: HighlightStyles;
}

/** How to undo one change when a scope closes. */
type Undo =
  | { readonly kind: 'attribute'; readonly list: ActiveAttribute[] }
  | { readonly kind: 'transform'; readonly previous: ReadonlyMat4 };

const IDENTITY: ReadonlyMat4 = mat4.identity(matrix64());

/** Evaluation context for traversals of a scene graph. */
export class Engine {
  readonly #stateStack: RenderStateStack | undefined;
  readonly #givenStyles: HighlightStyles | undefined;
  /** Where the current traversal's sheet comes from; asked only when a Highlight is met. */
  #styles: (() => HighlightStyles) | undefined;
  #defaultStyles: HighlightStyles | undefined;
  readonly #mono = new Map<string, ActiveAttribute[]>();
  readonly #poly = new Map<string, ActiveAttribute[]>();
  readonly #undo: Undo[] = [];
  readonly #path: SceneNode[] = [];
  /** Groups whose children are being visited: meeting one again means a cycle. */
  readonly #expanding = new Set<SceneNode>();
  #world: ReadonlyMat4 = IDENTITY;
  #normal: { world: ReadonlyMat4; value: mat3 } | undefined;
  #pushedStates = 0;
  /** Undo-stack positions of attributes pushed by techniques, innermost last. */
  readonly #pushedAttributes: number[] = [];

  constructor(options: EngineOptions = {}) {
    this.#stateStack = options.stateStack;
    this.#givenStyles = options.highlightStyles;
  }

  /**
   * Visits `root` depth-first. May be called from inside a visitor (a local technique
   * evaluating a subgraph several times): the nested traversal starts from the
   * current state and leaves it as it found it. Re-traversing the node currently
   * entered does not add it to `path` twice. Throws `RenderStateStackError` if the
   * visitor's pushes and pops do not balance (after restoring the state).
   */
  traverse(root: SceneNode, visitor: TraversalVisitor): void {
    const mark = this.#undo.length;
    const pathLength = this.#path.length;
    const states = this.#pushedStates;
    const reentered = pathLength > 0 && this.#path[pathLength - 1] === root;
    const styles = this.#styles;
    // The outermost traversal picks the sheet; nested ones (local techniques, §6.4) keep it.
    if (pathLength === 0) {
      const given = this.#givenStyles;
      this.#styles = given ? () => given : root instanceof Scene ? () => root.highlightStyles : undefined;
    }
    let completed = false;
    try {
      this.#visit(root, visitor, !reentered);
      completed = true;
    } finally {
      this.#unwind(mark);
      this.#styles = styles;
      this.#path.length = pathLength;
      const leaked = this.#pushedStates - states;
      while (this.#pushedStates > states) this.popState();
      // A completed traversal's leak is the caller's error; a failed one keeps its own exception.
      if (completed && leaked !== 0) {
        // biome-ignore lint/correctness/noUnsafeFinally: thrown only when the try block completed
        throw new RenderStateStackError(
          leaked > 0
            ? `traversal of ${root.label()} ended with ${leaked} render state(s) still pushed; pair every pushState with a popState (try/finally)`
            : `traversal of ${root.label()} popped ${-leaked} render state(s) it had not pushed`,
        );
      }
    }
  }

  /** The attribute of this type in effect (top of its mono stack), if any. */
  mono(attributeType: string): ActiveAttribute | undefined {
    const stack = this.#mono.get(attributeType);
    return stack?.[stack.length - 1];
  }

  /** Every attribute of this mono type on its stack, outermost first; the last one is in effect. */
  monoStack(attributeType: string): readonly ActiveAttribute[] {
    return this.#mono.get(attributeType)?.slice() ?? [];
  }

  /** The attributes of this poly type in effect, each instance once, in the order met. */
  poly(attributeType: string): readonly ActiveAttribute[] {
    return this.#poly.get(attributeType)?.slice() ?? [];
  }

  /** Every attribute in effect: the top of each mono stack, then every poly set. */
  activeAttributes(): ActiveAttribute[] {
    const result: ActiveAttribute[] = [];
    for (const stack of this.#mono.values()) if (stack.length > 0) result.push(stack[stack.length - 1]!);
    for (const set of this.#poly.values()) result.push(...set);
    return result;
  }

  /** The material in effect, if any. */
  get material(): Material | undefined {
    const attribute = this.mono('material')?.attribute;
    return attribute instanceof Material ? attribute : undefined;
  }

  /** The texture in effect, if any. */
  get texture(): Texture | undefined {
    const attribute = this.mono('texture')?.attribute;
    return attribute instanceof Texture ? attribute : undefined;
  }

  /** The lights in effect, each with the transform where it was met (its beacon aside). */
  get lights(): readonly ActiveAttribute[] {
    return this.poly('light');
  }

  /** The current object-to-world transform. */
  get worldMatrix(): ReadonlyMat4 {
    return this.#world;
  }

  /** Inverse transpose of the current transform's upper 3×3, for normals; cofactors if it is singular. */
  normalMatrix(): mat3 {
    if (this.#normal?.world !== this.#world) {
      const value = mat3.normalFromMat4(mat3.create(), this.#world) ?? cofactors(this.#world);
      this.#normal = { world: this.#world, value };
    }
    return mat3.clone(this.#normal.value);
  }

  /** Nodes from the traversal root to the current node; tells instances of a shared subgraph apart. */
  get path(): readonly SceneNode[] {
    return this.#path.slice();
  }

  /**
   * Puts an attribute in effect as if the traversal had met it here (a technique's
   * extra attribute for a pass or a shape), until the matching
   * `popAttribute` or the end of the current scope, whichever comes first.
   */
  pushAttribute(attribute: Attribute): void {
    this.#pushedAttributes.push(this.#undo.length);
    this.#applyAttribute(attribute);
  }

  /** Takes back the attribute of the matching `pushAttribute`. */
  popAttribute(): void {
    const mark = this.#pushedAttributes.pop();
    if (mark === undefined) throw new RenderStateStackError('Engine.popAttribute without a matching pushAttribute');
    this.#unwind(mark);
  }

  /** Applies a render-state change until the matching `popState`. */
  pushState(change: RenderStateChange): void {
    if (!this.#stateStack) {
      throw new RenderStateStackError(
        'Engine.pushState: this engine has no render-state stack; pass { stateStack } to new Engine()',
      );
    }
    this.#stateStack.push(change);
    this.#pushedStates++;
  }

  /** Restores the render state before the matching `pushState`. */
  popState(): void {
    if (this.#pushedStates === 0 || !this.#stateStack) {
      throw new RenderStateStackError('Engine.popState without a matching pushState');
    }
    this.#stateStack.pop();
    this.#pushedStates--;
  }

  /**
   * Depth-first by a loop over an explicit stack, not by recursion, so any depth of
   * nesting renders. A group or shape stays on the stack while its children (or
   * attributes) are visited; leaving it closes its scope.
   */
  #visit(root: SceneNode, visitor: TraversalVisitor, onPath = true): void {
    const stack: ScopeFrame[] = [];
    const enter = (node: SceneNode, onPath: boolean): void => {
      if (onPath) this.#path.push(node);
      if (visitor.enter?.(node, this) === false) {
        if (onPath) this.#path.pop();
        return;
      }
      if (node instanceof Group) {
        if (this.#expanding.has(node)) {
          const names = this.#path.map((n) => n.label()).join(' > ');
          throw new SceneCycleError(`${node.label()} contains itself (path: ${names}); remove it from its own subtree`);
        }
        this.#expanding.add(node);
        // A snapshot: a visitor editing the group must not derail this traversal.
        const active = node instanceof Switch ? node.activeChild : undefined;
        const children = node instanceof Switch ? (active ? [active] : []) : node.children.slice();
        stack.push({ node, onPath, mark: this.#undo.length, children, next: 0 });
        return;
      }
      if (node instanceof Shape) {
        stack.push({ node, onPath, mark: this.#undo.length, children: node.attributes, next: 0 });
        return;
      }
      if (node instanceof Transform) this.#applyTransform(node);
      else if (node instanceof Attribute) this.#applyAttribute(node);
      visitor.leave?.(node, this);
      if (onPath) this.#path.pop();
    };
    try {
      enter(root, onPath);
      while (stack.length > 0) {
        const top = stack[stack.length - 1]!;
        if (top.next < top.children.length) {
          enter(top.children[top.next++]!, true);
          continue;
        }
        stack.pop();
        if (top.node instanceof Shape) visitor.shape?.(top.node, this);
        this.#unwind(top.mark);
        if (top.node instanceof Group) this.#expanding.delete(top.node);
        visitor.leave?.(top.node, this);
        if (top.onPath) this.#path.pop();
      }
    } finally {
      // After an exception: close the scopes still open (traverse restores the path).
      for (let i = stack.length - 1; i >= 0; i--) {
        const frame = stack[i]!;
        this.#unwind(frame.mark);
        if (frame.node instanceof Group) this.#expanding.delete(frame.node);
      }
    }
  }

  #applyTransform(transform: Transform): void {
    this.#undo.push({ kind: 'transform', previous: this.#world });
    this.#world = composedWorld(transform, this.#world);
  }

  #applyAttribute(attribute: Attribute): void {
    const lists = attribute.multiplicity === 'mono' ? this.#mono : this.#poly;
    let list = lists.get(attribute.attributeType);
    if (!list) lists.set(attribute.attributeType, (list = []));
    // Poly attributes form a set: meeting the same instance again adds nothing.
    if (attribute.multiplicity === 'poly' && list.some((a) => a.attribute === attribute)) return;
    list.push({ attribute, worldMatrix: this.#world });
    this.#undo.push({ kind: 'attribute', list });
    // A logical highlight puts its style's physical attributes in effect right here (§5.3).
    if (attribute instanceof Highlight) {
      const sheet = this.#styles?.() ?? (this.#defaultStyles ??= HighlightStyles.defaults());
      for (const physical of sheet.resolve(attribute)) this.#applyAttribute(physical);
    }
  }

  #unwind(mark: number): void {
    while (this.#undo.length > mark) {
      const undo = this.#undo.pop()!;
      if (undo.kind === 'attribute') undo.list.pop();
      else this.#world = undo.previous;
    }
  }
}

/** A group or shape whose scope is open while its children or attributes are visited. */
interface ScopeFrame {
  readonly node: Group | Shape;
  readonly onPath: boolean;
  /** Length of the undo list when the scope opened. */
  readonly mark: number;
  readonly children: readonly SceneNode[];
  next: number;
}

/** Each transform's last world matrix, with the parent's matrix and its own it was made of. */
const lastComposed = new WeakMap<Transform, { parent: ReadonlyMat4; local: ReadonlyMat4; world: ReadonlyMat4 }>();

/**
 * `parent × transform.matrix`, float64, so world matrices far from the origin keep their
 * small offsets. World matrices are never written after they are made
 * (ActiveAttribute and callers keep references), so a scene standing still gets the
 * same objects every traversal: no allocation per transform and frame, and a parent's
 * unchanged object vouches for its whole chain.
 */
function composedWorld(transform: Transform, parent: ReadonlyMat4): ReadonlyMat4 {
  const local = transform.matrix;
  const last = lastComposed.get(transform);
  if (last && last.parent === parent && last.local === local) return last.world;
  const world = mat4.multiply(matrix64(), parent, local);
  lastComposed.set(transform, { parent, local, world });
  return world;
}

/** Cofactor matrix of the upper 3×3: transforms normals like the inverse transpose, up to scale, even when singular. */
function cofactors(m: ReadonlyMat4): mat3 {
  const c0 = vec3.fromValues(m[0], m[1], m[2]);
  const c1 = vec3.fromValues(m[4], m[5], m[6]);
  const c2 = vec3.fromValues(m[8], m[9], m[10]);
  const a = vec3.cross(vec3.create(), c1, c2);
  const b = vec3.cross(vec3.create(), c2, c0);
  const c = vec3.cross(vec3.create(), c0, c1);
  return mat3.fromValues(a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]);
}
