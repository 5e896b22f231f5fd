/**
 * Shadows as cause and effect: `ShadowCasting(light)` marks the shapes
 * that follow as casters of that light's shadow, `Shadowed(light)` as receivers. A
 * shadow of a light appears only on receivers, and only where a caster of the same
 * light lies between; a shape may be both (self-shadowing). Both are poly attributes:
 * a shape can cast and receive the shadows of several lights at once.
 *
 * How a light's shadow is computed — shadow map, shadow volume, soft shadow map, and
 * their quality knobs — is a property of the light (`light.shadow`), not of the
 * attributes: one light has one shadow, however many attributes name it.
 */
import type { RequiredModule } from './effect-module-name.js';
import { Attribute } from './attribute.js';
import { Light, PlacedLight } from './light.js';
import type { NodeOptions } from './node.js';
import { invalid, knownOptions, type Subject } from './validation.js';

/** Options of ShadowCasting and Shadowed. */
export interface ShadowRoleOptions extends NodeOptions {
  /** The light whose shadow is meant: a directional, point or spot light. */
  light: PlacedLight;
}

function shadowLight(subject: Subject, value: unknown): PlacedLight {
  if (value instanceof PlacedLight) return value;
  if (value instanceof Light)
    invalid(subject, 'light', 'a directional, point or spot light (ambient light casts no shadow)', value.label());
  return invalid(subject, 'light', 'a directional, point or spot light', value);
}

/** Base of the two shadow roles. */
export abstract class ShadowRole extends Attribute {
  /** Shadows are evaluated by the shadow module. */
  override get requiredModule(): RequiredModule {
    return { module: 'shadowEffects', what: 'shadows' };
  }

  /** @inheritdoc */
  readonly multiplicity = 'poly';
  /** @inheritdoc */
  readonly category = 'abstract';
  #light: PlacedLight;

  constructor(options: ShadowRoleOptions) {
    super(options);
    knownOptions(this, options, ['name', 'light'], { lights: 'one attribute names one light; add one per light' });
    this.#light = shadowLight(this, options?.light);
  }

  /** The light whose shadow is meant. */
  get light(): PlacedLight {
    return this.#light;
  }

  set light(value: PlacedLight) {
    this.#light = shadowLight(this, value);
    this.touch();
  }
}

/** The shapes that follow cast `light`'s shadow. */
export class ShadowCasting extends ShadowRole {
  /** @inheritdoc */
  readonly attributeType = 'shadow-casting';

  /** @inheritdoc */
  get kind(): string {
    return 'ShadowCasting';
  }
}

/** The shapes that follow receive `light`'s shadow (where a caster of it lies between). */
export class Shadowed extends ShadowRole {
  /** @inheritdoc */
  readonly attributeType = 'shadowed';

  /** @inheritdoc */
  get kind(): string {
    return 'Shadowed';
  }
}
