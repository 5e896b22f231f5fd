/**
 * Which shapes cast and receive which light's shadow, as the pre-inspection
 * finds them: per light, the caster and receiver instances with their world
 * matrices and bounds. Techniques fit light frusta to these and build shadow volumes
 * from the casters; the renderer creates a shadow technique only for a light that has
 * both (a light without casters shadows nothing, one without receivers shows nothing).
 */
import { csgMembership, csgSolidLabel } from '../csg/membership.js';
import type { mat4, ReadonlyMat4 } from 'gl-matrix';
import { InvalidValueError } from '../../scene/errors.js';
import type { PlacedLight } from '../../scene/light.js';
import type { Material } from '../../scene/material.js';
import { PBRShading } from '../../scene/pbr-shading.js';
import type { Bounds } from '../../scene/mesh.js';
import type { ShadowRole } from '../../scene/shadow.js';
import type { Shape } from '../../scene/shape.js';
import type { Engine } from '../core/engine.js';
import { transformBounds, type Inspection, type LightInstance } from '../core/inspection.js';

/** A shape instance taking part in a light's shadow. */
export interface ShadowParticipant {
  readonly shape: Shape;
  readonly worldMatrix: ReadonlyMat4;
  /** World-space bounds of the instance. */
  readonly bounds: Bounds;
  /** The CSG solid the shape is part of, if it is (its label): it casts as part of the solid. */
  readonly csg?: string;
  /** What the solid's declaration is now (its tree, or its product and complement attributes, with versions). */
  readonly csgKey?: readonly unknown[];
  /**
   * Why it is glass (material alpha < 1, or under an Alternative), if it is: glass is
   * shaded after the light passes, so only a lookup shadows it.
   */
  readonly glass?: string;
  /** Why it is masked (its shading drops fragments below an alpha cutoff), if it is: only a map drops them. */
  readonly cutout?: string;
}

/** The shading in effect when it drops fragments below an alpha cutoff (a masked material); else undefined. */
export function maskingShading(engine: Engine): (PBRShading & { readonly alphaCutoff: number }) | undefined {
  const shadings = engine.monoStack('surface-shader');
  const shading = shadings[shadings.length - 1]?.attribute;
  return shading instanceof PBRShading && shading.alphaCutoff !== undefined
    ? (shading as PBRShading & { readonly alphaCutoff: number })
    : undefined;
}

/** One light's shadow as the scene declares it. */
export interface DeclaredShadow {
  readonly light: PlacedLight;
  readonly casters: readonly ShadowParticipant[];
  readonly receivers: readonly ShadowParticipant[];
}

/** A light whose shadow can be drawn: declared, with casters and receivers, and reached once. */
export interface ShadowedLight extends DeclaredShadow {
  readonly instance: LightInstance;
}

/** Why a light named by ShadowCasting/Shadowed gets no shadow technique. */
export interface SkippedShadow {
  readonly light: PlacedLight;
  readonly why: string;
}

/** Collects shadow roles during the pre-inspection. */
export class ShadowDeclarations {
  private readonly byLight = new Map<PlacedLight, { casters: ShadowParticipant[]; receivers: ShadowParticipant[] }>();

  /** True when no shape casts or receives a shadow. */
  get empty(): boolean {
    return this.byLight.size === 0;
  }

  /** Records the roles in effect for `shape` at the engine's current place. */
  collect(shape: Shape, engine: Engine): void {
    const casting = engine.poly('shadow-casting');
    const shadowed = engine.poly('shadowed');
    // Lines and points are drawn unlit and are no surface to cast from or receive on.
    if ((casting.length === 0 && shadowed.length === 0) || !shape.geometry.isSurface) return;
    const worldMatrix = Float64Array.from(engine.worldMatrix) as unknown as mat4;
    const membership = csgMembership(shape, engine);
    const csg = membership && csgSolidLabel(membership);
    // A solid's shape can stay as it is while the solid changes around it (another operation, a complement more).
    const complement = engine.mono('csg-complement')?.attribute;
    const csgKey =
      membership &&
      (membership.form === 'tree'
        ? [membership.root, membership.root.deepVersion()]
        : [
            membership.product.attribute,
            membership.product.attribute.version,
            complement ?? null,
            complement?.version ?? -1,
          ]);
    const material = engine.mono('material')?.attribute as Material | undefined;
    const alternative = engine.mono('alternative')?.attribute;
    const glass = alternative
      ? `under ${alternative.label()}`
      : material && material.alpha < 1
        ? 'material alpha < 1'
        : undefined;
    const masked = maskingShading(engine);
    const participant: ShadowParticipant = {
      shape,
      worldMatrix,
      bounds: transformBounds(shape.bounds, worldMatrix),
      ...(csg && csgKey ? { csg, csgKey } : {}),
      ...(glass ? { glass } : {}),
      ...(masked ? { cutout: `${masked.label()} drops fragments below alpha ${masked.alphaCutoff}` } : {}),
    };
    for (const [entries, role] of [
      [casting, 'casters'],
      [shadowed, 'receivers'],
    ] as const) {
      for (const entry of entries) {
        const light = (entry.attribute as ShadowRole).light;
        let lists = this.byLight.get(light);
        if (!lists) this.byLight.set(light, (lists = { casters: [], receivers: [] }));
        lists[role].push(participant);
      }
    }
  }

  /**
   * The lights that get a shadow technique, and the others with the reason. Throws
   * `InvalidValueError` for a shadowed light reached more than once (under a shared
   * subgraph): its shadow would be ambiguous.
   */
  resolve(inspection: Inspection): { lights: ShadowedLight[]; skipped: SkippedShadow[] } {
    const lights: ShadowedLight[] = [];
    const skipped: SkippedShadow[] = [];
    for (const [light, { casters, receivers }] of this.byLight) {
      const instances = inspection.lights.filter((l) => l.light === light);
      if (instances.length > 1) {
        throw new InvalidValueError(
          light.label(),
          'shadow',
          `is reached ${instances.length} times (it is in a shared subgraph), so which of its places casts the shadow named by ShadowCasting/Shadowed is ambiguous; give each place its own light`,
        );
      }
      if (instances.length === 0)
        skipped.push({
          light,
          why: 'it is named by ShadowCasting/Shadowed but not in the scene (or under an inactive Switch child)',
        });
      else if (casters.length === 0)
        skipped.push({ light, why: 'no shape casts its shadow (no ShadowCasting names it)' });
      else if (receivers.length === 0)
        skipped.push({ light, why: 'no shape receives its shadow (no Shadowed names it)' });
      else lights.push({ light, casters, receivers, instance: instances[0]! });
    }
    return { lights, skipped };
  }
}
