/**
 * Recorded traversals: a pass in which no technique looks at single shapes meets the
 * same shape instances with the same attributes in every frame while the scene stands
 * still, so the TechniqueProcessor draws such passes from a list recorded once instead
 * of walking the graph again. The list is the scene's, not a view's: a moving camera
 * replays it too, and culling still runs per pass. It is recorded only once the root's
 * deep version has stood for a frame, so a scene that changes every frame pays nothing.
 */
import type { SceneNode } from '../../scene/node.js';
import type { RecordedShape } from './draw-item.js';

/** One renderer's recorded traversal of its last root. */
export class TraversalRecorder {
  /** The root and deep version of the last frame. */
  private seen: { root: SceneNode; version: number } | undefined;
  private standing = false;
  private recorded: { root: SceneNode; version: number; instances: readonly RecordedShape[] } | undefined;

  /** Called once per frame: notes whether `root` stood still since the last frame. */
  beginFrame(root: SceneNode): void {
    const version = root.deepVersion();
    this.standing = this.seen?.root === root && this.seen.version === version;
    this.seen = { root, version };
    // A list of another version can never be replayed again: let it go.
    if (this.recorded && (this.recorded.root !== root || this.recorded.version !== version)) this.recorded = undefined;
  }

  /** The instances recorded for `root` as it is now, in traversal order; undefined when there are none. */
  instances(root: SceneNode): readonly RecordedShape[] | undefined {
    const r = this.recorded;
    return r?.root === root && r.version === root.deepVersion() ? r.instances : undefined;
  }

  /** Whether a traversal of `root` should be recorded now: it stood still since the last frame. */
  shouldRecord(root: SceneNode): boolean {
    return this.standing && this.seen?.root === root && this.seen.version === root.deepVersion();
  }

  /** Keeps the instances a complete traversal of `root` at `version` met. */
  store(root: SceneNode, version: number, instances: readonly RecordedShape[]): void {
    if (root.deepVersion() === version) this.recorded = { root, version, instances };
  }

  /** Forgets everything (the renderer is disposed). */
  clear(): void {
    this.seen = undefined;
    this.recorded = undefined;
    this.standing = false;
  }
}
