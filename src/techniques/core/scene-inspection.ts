/**
 * The renderer's pre-inspection of a scene, in one traversal: world matrices,
 * lights and bounds; what each effect module finds; a refusal by name of effects whose
 * module the renderer lacks; and a check of every transform, so an overflow is blamed
 * on the node that causes it.
 */
import type { EffectModuleName } from '../../scene/effect-module-name.js';
import { InvalidValueError } from '../../scene/errors.js';
import type { Scene } from '../../scene/scene.js';
import { Transform } from '../../scene/transform.js';
import {
  type EffectDeclarations,
  type EffectModule,
  MissingEffectModuleError,
  type SceneDeclarations,
} from './effect-module.js';
import type { Engine } from './engine.js';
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
  const declarations = modules.map((m) => m.inspect(facts));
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
