/**
 * CSG solids as environment mirrors (§7.4.3): a solid whose shapes are all under one
 * `EnvironmentMirror` reflects as one surface. Its shapes' reflectors are tied to the
 * solid, so the mirrors module renders one cube for it, from the centre of the solid's
 * bounds, and leaves all of its shapes out of that cube; the CSG passes shade the
 * solid's visible surface with that cube, along the primitives' normals there.
 */
import { vec3 } from 'gl-matrix';
import type { Bounds } from '../../scene/mesh.js';
import { isPlacedAt } from '../core/draw-item.js';
import { transformBounds } from '../core/inspection.js';
import { PassPlanningError } from '../core/pass-planner.js';
import type { EnvironmentReflector } from '../mirrors/environment-technique.js';
import type { CSGEntry, CSGPrimitiveGroup } from './solids.js';

/**
 * Ties the reflectors among `reflectors` that are shapes of a CSG solid (products as
 * {@link CSGSolids.take} gives them) to their solid, in place. Throws naming the solid
 * and two of its shapes when only some of them, or they under different mirrors, reflect.
 */
export function tieReflectorsToSolids<T>(
  products: readonly CSGPrimitiveGroup<T>[][],
  solidOf: readonly number[],
  labels: readonly string[],
  reflectors: EnvironmentReflector[],
): void {
  const solids = new Map<number, { entries: CSGEntry<T>[]; min: vec3; max: vec3 }>();
  products.forEach((product, i) => {
    const index = solidOf[i]!;
    let solid = solids.get(index);
    if (!solid) {
      solid = {
        entries: [],
        min: vec3.fromValues(Infinity, Infinity, Infinity),
        max: vec3.fromValues(-Infinity, -Infinity, -Infinity),
      };
      solids.set(index, solid);
    }
    // A product lies within each of its intersected primitives: their boxes' overlap bounds it.
    const min = vec3.fromValues(-Infinity, -Infinity, -Infinity);
    const max = vec3.fromValues(Infinity, Infinity, Infinity);
    for (const primitive of product) {
      solid.entries.push(...primitive.entries);
      if (primitive.operation !== 'intersection' || primitive.entries.length === 0) continue;
      const boxes = primitive.entries.map((e) => transformBounds(e.shape.geometry.bounds, e.worldMatrix));
      for (let k = 0; k < 3; k++) {
        min[k] = Math.max(min[k]!, Math.min(...boxes.map((b) => b.min[k]!)));
        max[k] = Math.min(max[k]!, Math.max(...boxes.map((b) => b.max[k]!)));
      }
    }
    vec3.min(solid.min, solid.min, min);
    vec3.max(solid.max, solid.max, max);
  });
  for (const [index, { entries, min, max }] of solids) {
    const found = entries.map((e) => reflectors.findIndex((r) => isPlacedAt(r, e.shape, e.worldMatrix)));
    const first = found.findIndex((k) => k >= 0);
    if (first < 0) continue;
    const mirror = reflectors[found[first]!]!.attribute;
    const odd = found.findIndex((k) => k < 0 || reflectors[k]!.attribute !== mirror);
    if (odd >= 0) {
      const other = found[odd]! < 0 ? 'is not' : `is under ${reflectors[found[odd]!]!.attribute.label()}`;
      throw new PassPlanningError(
        `${entries[first]!.shape.label()} is part of the CSG solid ${labels[index]} and under ${mirror.label()}, but ${entries[odd]!.shape.label()} of the same solid ${other}: a CSG solid reflects as one surface; put the EnvironmentMirror above the CSG tree or partial product`,
      );
    }
    const bounds: Bounds = { min, max };
    const key = {};
    for (const k of found) reflectors[k] = { ...reflectors[k]!, solid: { key, bounds } };
  }
}
