/**
 * Likely mistakes of scope, for `explain()`: an attribute affects the shapes after
 * it in its group, and nothing else, which is easy to get wrong in both directions —
 * a light or `Mirrored` placed after the shapes it was meant for affects nothing, and
 * a `PlanarMirror` at the top of a scene turns every shape after it into a mirror.
 * The scene is walked once more only when `explain()` asks, so frames pay nothing.
 */
import { Attribute } from '../../scene/attribute.js';
import { PlanarMirror } from '../../scene/mirror.js';
import type { Scene } from '../../scene/scene.js';
import type { Shape } from '../../scene/shape.js';
import { Engine } from './engine.js';

/** Names listed before "…" in a check's line. */
const LISTED = 3;

/** One line per likely mistake of attribute scope in `scene`, most telling first. */
export function scopeChecks(scene: Scene): string[] {
  const placed = new Set<Attribute>();
  const reached = new Map<Attribute, Set<Shape>>();
  new Engine().traverse(scene, {
    leave(node) {
      if (node instanceof Attribute) placed.add(node);
    },
    shape(shape, engine) {
      for (const { attribute } of engine.activeAttributes()) {
        const shapes = reached.get(attribute);
        if (shapes) shapes.add(shape);
        else reached.set(attribute, new Set([shape]));
      }
    },
  });
  const lines: string[] = [];
  for (const attribute of placed) {
    if (reached.has(attribute)) continue;
    lines.push(
      `check: ${attribute.label()} affects no shape; an attribute affects only the shapes after it in its group (move it before them)`,
    );
  }
  for (const [attribute, shapes] of reached) {
    if (!(attribute instanceof PlanarMirror) || shapes.size < 2) continue;
    const names = [...shapes].slice(0, LISTED).map((s) => s.label());
    const more = shapes.size > LISTED ? ', …' : '';
    lines.push(
      `check: ${attribute.label()} makes ${shapes.size} shapes mirrors (${names.join(', ')}${more}); if only its surface should reflect, put the mirror and that surface in a group of their own`,
    );
  }
  return lines;
}
