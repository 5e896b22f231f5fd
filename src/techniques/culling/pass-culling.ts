/**
 * View-frustum culling per pass: every pass of the TechniqueProcessor
 * leaves out the shape instances whose world bounds lie outside the volume it draws
 * in — its own view (the camera's, a mirror's reflected camera with its oblique near
 * plane, a cube face) or the clip volume it declares (a shadow map's light frustum) —
 * unless it declares that it draws beyond the shapes' bounds (shadow volumes,
 * screen-space outlines) and so culls nothing. Culling sits in the processor's
 * traversal, so no technique can forget it; a group none of whose instances is
 * visible is not entered at all.
 *
 * Culling leaves out only what the GPU would clip away: a pass draws with exactly the
 * clip matrix it is culled by, so an image with culling is the image without it.
 * What is never culled: CSG primitives (a product is decided per pixel: an intersected
 * primitive wholly off-screen still bounds the product, which culling it would draw as
 * the other primitives), and the
 * shapes a technique keeps (`Technique.cullingExemption`).
 *
 * The instances' bounds come from the pre-inspection; above a few dozen
 * instances a `BoundsHierarchy` answers each pass's query, refitted when only
 * transforms changed and rebuilt when the instances did.
 */
import { mat4 } from 'gl-matrix';
import type { Bounds } from '../../scene/mesh.js';
import { Group } from '../../scene/group.js';
import type { SceneNode } from '../../scene/node.js';
import { Shape } from '../../scene/shape.js';
import { Switch } from '../../scene/switch.js';
import { BoundsHierarchy } from './bounds-hierarchy.js';
import type { Engine } from '../core/engine.js';
import type { Inspection } from '../core/inspection.js';
import type { PassDeclaration } from '../core/pass-declaration.js';
import type { PassView } from '../core/pass-view.js';
import { ViewFrustum } from './view-frustum.js';

/** Below this many instances every box is tested on its own: a hierarchy would not pay. */
const HIERARCHY_THRESHOLD = 64;

/** How a renderer culls (`RendererOptions.culling`). */
export type CullingMode = 'hierarchy' | 'brute-force' | 'off';

/** What the processor asks while a pass traverses. */
export interface PassCuller {
  /** On entering a group: false when none of its instances is visible (the group is then skipped). */
  enterGroup(group: Group): boolean;
  /** For each shape instance met: false when it is culled. */
  shape(shape: Shape, engine: Engine): boolean;
  /**
   * Whether no instance is exempt from culling, so that instances replayed from a
   * recorded traversal, which have no engine state to ask exemptions with, can be culled
   * by `instance`.
   */
  readonly replayable: boolean;
  /** For the instance at traversal position `index` of a replayed traversal: false when it is culled. */
  instance(index: number, shape: Shape): boolean;
  /** Instances culled so far in the pass. */
  readonly culled: number;
  /** The volume culled by, in words, for explain(). */
  readonly volume: string;
}

/** The frame's shape instances and their hierarchy, kept from frame to frame while the scene stands still. */
export class CullingIndex {
  private inspection: Inspection | null = null;
  private hierarchy: BoundsHierarchy | null = null;
  private bounds: readonly Bounds[] = [];
  private shapeCounts = new WeakMap<SceneNode, number>();
  /** Times the hierarchy was built and refitted (for tests and measurements). */
  readonly counters = { builds: 0, refits: 0 };

  /** Brings the index to `inspection`'s instances: nothing when it is the same, a refit when only bounds moved, else a build. */
  update(inspection: Inspection, mode: CullingMode): void {
    if (inspection === this.inspection) return;
    const previous = this.inspection;
    this.inspection = inspection;
    this.bounds = inspection.shapes.map((s) => s.bounds);
    this.shapeCounts = new WeakMap();
    if (mode !== 'hierarchy' || this.bounds.length < HIERARCHY_THRESHOLD) {
      this.hierarchy = null;
      return;
    }
    if (this.hierarchy && previous && sameInstances(previous, inspection)) {
      this.hierarchy.refit(this.bounds);
      this.counters.refits++;
    } else {
      this.hierarchy = BoundsHierarchy.build(this.bounds);
      this.counters.builds++;
    }
  }

  /** Lets go of the last inspection and hierarchy (the renderer is disposed). */
  clear(): void {
    this.inspection = null;
    this.hierarchy = null;
    this.bounds = [];
  }

  /** The inspection the index is at. */
  get current(): Inspection {
    if (!this.inspection) throw new Error('CullingIndex.current before update()');
    return this.inspection;
  }

  /** Marks the instances that may intersect `frustum`; returns how many. */
  query(frustum: ViewFrustum, visible: Uint8Array, tests: { count: number }): number {
    if (this.hierarchy) return this.hierarchy.query(frustum, visible, tests);
    let found = 0;
    this.bounds.forEach((b, i) => {
      const v = frustum.test(b.min[0]!, b.min[1]!, b.min[2]!, b.max[0]!, b.max[1]!, b.max[2]!, 0) >= 0 ? 1 : 0;
      visible[i] = v;
      found += v;
    });
    tests.count += this.bounds.length;
    return found;
  }

  /** Whether a hierarchy answers the queries. */
  get hierarchical(): boolean {
    return this.hierarchy !== null;
  }

  /** Shape instances one instance of `node` contains, as the engine traverses it. */
  shapeCount(node: SceneNode): number {
    const counts = this.shapeCounts;
    // Post-order by a loop over an explicit stack, so any depth of nesting is counted.
    const pending: SceneNode[] = [node];
    while (pending.length > 0) {
      const top = pending[pending.length - 1]!;
      if (counts.has(top)) {
        pending.pop();
        continue;
      }
      const parts =
        top instanceof Switch ? (top.activeChild ? [top.activeChild] : []) : top instanceof Group ? top.children : [];
      // Indexed, not spread: a group of 200,000 children would overflow the argument list.
      const before = pending.length;
      for (const child of parts) if (!counts.has(child)) pending.push(child);
      if (pending.length > before) continue;
      pending.pop();
      counts.set(
        top,
        top instanceof Group ? parts.reduce((sum, c) => sum + counts.get(c)!, 0) : top instanceof Shape ? 1 : 0,
      );
    }
    return counts.get(node)!;
  }
}

function sameInstances(a: Inspection, b: Inspection): boolean {
  if (a.shapes.length !== b.shapes.length) return false;
  for (let i = 0; i < a.shapes.length; i++) if (a.shapes[i]!.shape !== b.shapes[i]!.shape) return false;
  return true;
}

/** Culling for one evaluation of the scene (one camera): per-pass cullers and visibility questions. */
export class FrameCulling {
  private readonly frustums = new WeakMap<PassView, ViewFrustum>();
  private readonly visibility = new Map<ViewFrustum, { visible: Uint8Array; prefix: Int32Array; count: number }>();
  /** Box-plane tests this evaluation made (for measurements). */
  readonly tests = { count: 0 };

  /**
   * `exempt` keeps instances from being culled whatever their bounds (CSG primitives);
   * with it, groups are always entered, so the exempt instances are met.
   */
  constructor(
    private readonly index: CullingIndex,
    private readonly view: PassView,
    private readonly mode: CullingMode,
    private readonly exempt?: (shape: Shape, engine: Engine) => boolean,
  ) {}

  /** Whether culling is on. */
  get enabled(): boolean {
    return this.mode !== 'off';
  }

  /**
   * Whether world `bounds` may be seen in `view` (default the frame's camera): always
   * true with culling off. Techniques ask it to skip passes whose effect nobody would
   * see.
   */
  sees(bounds: Bounds, view: PassView = this.view): boolean {
    return !this.enabled || this.frustumOf(view).intersects(bounds);
  }

  /** The culler of a pass, or null when it culls nothing (culling off, or the pass declares `culling: { kind: 'none' }`). */
  forPass(
    declaration: PassDeclaration,
    keep: readonly ((shape: Shape, engine: Engine) => boolean)[] = [],
  ): PassCuller | null {
    if (!this.enabled) return null;
    const culling = declaration.culling ?? { kind: 'view' };
    if (culling.kind === 'none') return null;
    const frustum =
      culling.kind === 'clip' ? ViewFrustum.fromClip(culling.clip) : this.frustumOf(declaration.view ?? this.view);
    const volume = culling.kind === 'clip' ? culling.what : declaration.view ? 'its own view' : "the camera's view";
    const { visible, prefix } = this.visibleIn(frustum);
    const inspection = this.index.current;
    const exempt = this.exempt;
    const exempts = exempt ? [exempt, ...keep] : keep;
    // Exempt instances must be met where they are: groups are then always entered.
    const skipGroups = exempts.length === 0;
    const index = this.index;
    let next = 0;
    let culled = 0;
    // A traversal that meets other instances than the inspection did (it cannot, but) stops culling rather than guess.
    let lost = false;
    return {
      volume,
      get culled() {
        return culled;
      },
      enterGroup(group) {
        if (!skipGroups || lost) return true;
        const count = index.shapeCount(group);
        if (count === 0 || next + count > visible.length) return true;
        if (prefix[next + count]! - prefix[next]! > 0) return true;
        next += count;
        culled += count;
        return false;
      },
      shape(shape, engine) {
        const i = next++;
        if (lost || inspection.shapes[i]?.shape !== shape) {
          lost = true;
          return true;
        }
        if (visible[i] === 1) return true;
        for (const e of exempts) if (e(shape, engine)) return true;
        culled++;
        return false;
      },
      replayable: exempts.length === 0,
      instance(i, shape) {
        if (lost || inspection.shapes[i]?.shape !== shape) {
          lost = true;
          return true;
        }
        if (visible[i] === 1) return true;
        culled++;
        return false;
      },
    };
  }

  private frustumOf(view: PassView): ViewFrustum {
    let frustum = this.frustums.get(view);
    if (!frustum) this.frustums.set(view, (frustum = ViewFrustum.ofView(view)));
    return frustum;
  }

  private visibleIn(frustum: ViewFrustum): { visible: Uint8Array; prefix: Int32Array; count: number } {
    let entry = this.visibility.get(frustum);
    if (entry) return entry;
    const n = this.index.current.shapes.length;
    const visible = new Uint8Array(n);
    const count = this.index.query(frustum, visible, this.tests);
    const prefix = new Int32Array(n + 1);
    for (let i = 0; i < n; i++) prefix[i + 1] = prefix[i]! + visible[i]!;
    entry = { visible, prefix, count };
    this.visibility.set(frustum, entry);
    return entry;
  }
}

/** A shadow map's or other pass's clip volume (projection × view, float64) for `culling: { kind: 'clip' }`. */
export function clipVolume(projection: mat4, view: mat4): mat4 {
  return mat4.multiply(new Float64Array(16) as unknown as mat4, projection, view);
}
