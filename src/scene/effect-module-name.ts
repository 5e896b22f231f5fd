/**
 * Which effect module evaluates a declaration. The scene names the module, so a
 * renderer made without it refuses the scene by name instead of drawing it wrong, and
 * its core needs no list of effects.
 */

/** The names of the built-in effect modules, as error messages and `explain()` give them. */
export type BuiltInEffectModuleName =
  | 'shadowEffects'
  | 'csgEffects'
  | 'mirrorEffects'
  | 'transparencyEffects'
  | 'highlightEffects'
  | 'shadingEffects'
  | 'pbrEffects';

/** An effect module's name: a built-in one, or the name of a module of an application's own. */
export type EffectModuleName = BuiltInEffectModuleName | (string & {});

/** A node's claim on an effect module: the module, and the effect in words (`shadows`, `a mirror`). */
export interface RequiredModule {
  /** The module that evaluates the node. */
  readonly module: EffectModuleName;
  /** What the node declares, for the message that names the missing module. */
  readonly what: string;
}
