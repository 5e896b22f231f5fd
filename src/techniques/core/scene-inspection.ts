/**
 * The renderer's pre-inspection of a scene, in one traversal: world matrices,
 * lights and bounds; what each effect module finds; a refusal by name of effects whose
 * module the renderer lacks; and a check of every transform, so an overflow is blamed
 * on the node that causes it. And, when `explain()` asks, the likely mistakes of
 * attribute scope.
 */
import { Attribute } from '../../scene/attribute.js';
import type { EffectModuleName } from '../../scene/effect-module-name.js';
import { InvalidValueError } from '../../scene/errors.js';
import { Facet } from '../../scene/facet.js';
import { PlanarMirror } from '../../scene/mirror.js';
import type { Scene } from '../../scene/scene.js';
import type { Shape } from '../../scene/shape.js';
import { Transform } from '../../scene/transform.js';
import {
  type EffectDeclarations,
  type EffectModule,
  MissingEffectModuleError,
  type SceneDeclarations,
} from './effect-module.js';
import { Engine } from './engine.js';
import { fitsFloat32, largestMagnitude } from './float32-range.js';
import { type Inspection, inspect } from './inspection.js';

/** What one pre-inspection found: the facts modules share, and each module's findings in module order. */
export interface FrameDeclarations {
  /** What the modules share. */
  readonly facts: SceneDeclarations;
  /** Each module's findings, in the renderer's module order. */
  readonly modules: readonly EffectDeclarations[];
}

/** The first declaration at `engine`'s place whose module is not installed, or undefined. */
function missingModule(
  engine: Engine,
  installed: ReadonlySet<EffectModuleName>,
): { label: string; module: EffectModuleName; what: string } | undefined {
  for (const node of engine.path) {
    const required = node.requiredModule;
    if (required && !installed.has(required.module)) return { label: node.label(), ...required };
  }
  for (const { attribute } of engine.activeAttributes()) {
    const required = attribute.requiredModule;
    if (required && !installed.has(required.module)) return { label: attribute.label(), ...required };
  }
  return undefined;
}

/**
 * Inspects `scene` for a renderer with `modules`. Modules that claim shapes see each
 * shape first; the others learn whether it is claimed.
 */
export function inspectScene(
  scene: Scene,
  modules: readonly EffectModule[],
): { declared: FrameDeclarations; inspection: Inspection } {
  const facts: SceneDeclarations = {
    mirrors: [],
    reflectors: [],
    edgeEnhancements: [],
    transparentShapes: 0,
    transparency: scene.transparency.technique,
    peeledByModule: false,
  };
  const declarations = modules.map((m) => m.inspect(facts, scene));
  const claiming = declarations.filter((_, i) => modules[i]!.claimsShapes);
  const others = declarations.filter((_, i) => !modules[i]!.claimsShapes);
  const installed = new Set(modules.map((m) => m.name));
  const inspection = inspect(scene, {
    leave: (node, e) => {
      if (node instanceof Transform && !fitsFloat32(e.worldMatrix)) {
        throw new InvalidValueError(
          node.label(),
          'matrix',
          `makes the world transform reach ${largestMagnitude(e.worldMatrix)}, beyond float32 (±3.4e38); nothing after it can be drawn`,
        );
      }
    },
    shape: (shape, e) => {
      const missing = missingModule(e, installed);
      if (missing)
        throw new MissingEffectModuleError(`${missing.label} (for ${shape.label()})`, missing.module, missing.what);
      let claimed = false;
      for (const d of claiming) claimed = d.shape(shape, e, claimed) || claimed;
      for (const d of others) d.shape(shape, e, claimed);
    },
  });
  facts.peeledByModule = declarations.some((d) => d.peelsTransparency);
  for (const d of declarations) d.finish(inspection, facts);
  return { declared: { facts, modules: declarations }, inspection };
}

/*
 * Likely mistakes of scope, for `explain()`: an attribute affects the shapes after
 * it in its group, and nothing else, which is easy to get wrong in both directions —
 * a light or `Mirrored` placed after the shapes it was meant for affects nothing, and
 * a `PlanarMirror` at the top of a scene is in effect on the solids after it too.
 * The scene is walked once more only when `explain()` asks, so frames pay nothing.
 */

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
      const reach = (attribute: Attribute) => {
        const shapes = reached.get(attribute);
        if (shapes) shapes.add(shape);
        else reached.set(attribute, new Set([shape]));
      };
      for (const { attribute } of engine.activeAttributes()) {
        reach(attribute);
        // A mono attribute overridden further in (a default material, say) is still in scope: no mistake.
        if (attribute.multiplicity === 'mono')
          for (const outer of engine.monoStack(attribute.attributeType)) reach(outer.attribute);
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
    if (!(attribute instanceof PlanarMirror)) continue;
    // Flat facets under one mirror may be its tiles; a solid under it cannot mirror and tells of a mirror placed too early.
    const solids = [...shapes].filter((s) => !(s.geometry instanceof Facet));
    if (solids.length === 0) continue;
    const names = solids.slice(0, LISTED).map((s) => s.label());
    const more = solids.length > LISTED ? ', …' : '';
    lines.push(
      `check: ${attribute.label()} is in effect on ${solids.length} shape${solids.length === 1 ? '' : 's'} that ${solids.length === 1 ? 'is' : 'are'} not a flat facet (${names.join(', ')}${more}), of ${shapes.size} it reaches; if only its surface should reflect, put the mirror and that surface in a group of their own`,
    );
  }
  return lines;
}
