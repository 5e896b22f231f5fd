/**
 * CSG solids among a shadow map's casters: the shadow module collects them in
 * its map passes and has them drawn as solids from the light. The CSG module installs
 * the implementation (see csg/effects.ts), so a bundle with shadows but without CSG
 * carries no CSG code.
 */
import type { ReadonlyMat4 } from 'gl-matrix';
import type { Shape } from '../../scene/shape.js';
import type { Engine } from '../core/engine.js';

/** Collects the CSG casters of one shadow map pass and draws them as solids. */
export interface CasterSolids {
  /** Collects `shape` at the engine's place when it is part of a CSG solid, and says whether it was. */
  add(shape: Shape, engine: Engine): boolean;
  /** Whether nothing was collected since the last `draw`. */
  readonly empty: boolean;
  /**
   * Draws the collected solids into the bound depth target, each primitive with
   * `clipFromObject(its world matrix)`, and forgets them. With `shadeEqual`, after each
   * product's depth, calls it per primitive with depth test EQUAL (a soft map writes
   * its caster distances so): it draws the primitive's shapes with the same matrix.
   */
  draw(
    clipFromObject: (worldMatrix: ReadonlyMat4) => Float32Array,
    shadeEqual?: (worldMatrix: ReadonlyMat4, shapes: readonly Shape[]) => void,
  ): void;
}
