/**
 * Lights (poly, concrete). Lights accumulate: every light met before a
 * shape in its scope lights it. `position` and `direction` are in the frame where the
 * light is traversed, or, when `beacon` is set, in the beacon node's world frame
 * (OpenSG's beacon: the light's place comes from another node, its scope from where
 * it stands).
 *
 * Units: the diffuse term is `kd × radiance × cos θ` without three.js's 1/π Lambert
 * normalisation, so a three.js light of intensity I matches one of intensity I/π here.
 */
import { dependents } from './change-tracking.js';
import { Attribute } from './attribute.js';
import { color3, type Color3 } from './color.js';
import { SceneNode, type NodeOptions } from './node.js';
import { shadowSettings, type ShadowSettings } from './shadow-settings.js';
import {
  direction3,
  invalid,
  knownOptions,
  nonNegativeNumber,
  numberInRange,
  vector3,
  type Vector3,
} from './validation.js';

/** Options every light takes. */
export interface LightOptions extends NodeOptions {
  /** sRGB colour; default white. */
  color?: Color3;
  /**
   * Scale of the colour (linear radiance = linear(color) × intensity); default 1.
   * three.js divides diffuse light by π, so its intensity I is I/π here
   * (three.js `intensity: Math.PI` is `intensity: 1`).
   */
  intensity?: number;
}

/** Options of lights that have a place. */
export interface PlacedLightOptions extends LightOptions {
  /** Node whose world frame `position`/`direction` are given in. */
  beacon?: SceneNode;
  /** How its shadow is computed, where `ShadowCasting`/`Shadowed` name it; default `{ technique: 'auto', … }`. */
  shadow?: Partial<ShadowSettings>;
}

const LIGHT_KEYS = ['name', 'color', 'intensity'];
const PLACED_KEYS = [...LIGHT_KEYS, 'beacon', 'shadow'];

/** The common part of all lights. */
export abstract class Light extends Attribute {
  /** @inheritdoc */
  readonly multiplicity = 'poly';
  /** @inheritdoc */
  readonly category = 'concrete';
  /** @inheritdoc */
  readonly attributeType = 'light';
  #color: Color3;
  #intensity: number;

  constructor(options: LightOptions) {
    super(options);
    this.#color = color3(this, 'color', options.color ?? [1, 1, 1]);
    this.#intensity = nonNegativeNumber(this, 'intensity', options.intensity ?? 1);
  }

  /** sRGB colour. */
  get color(): Color3 {
    return this.#color;
  }

  set color(value: Color3) {
    this.#color = color3(this, 'color', value);
    this.touch();
  }

  /** Scale of the colour. */
  get intensity(): number {
    return this.#intensity;
  }

  set intensity(value: number) {
    this.#intensity = nonNegativeNumber(this, 'intensity', value);
    this.touch();
  }
}

/**
 * Constant light from all directions.
 *
 * @example
 * ```ts
 * // three.js `new AmbientLight(0xffffff, 0.3)` looks like:
 * new AmbientLight({ intensity: 0.3 / Math.PI });
 * ```
 */
export class AmbientLight extends Light {
  constructor(options: LightOptions = {}) {
    super(options);
    knownOptions(this, options, LIGHT_KEYS);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'AmbientLight';
  }
}

/** A light that stands somewhere and may take its frame from a beacon. */
export abstract class PlacedLight extends Light {
  #beacon: SceneNode | undefined;
  #shadow: ShadowSettings;

  constructor(options: PlacedLightOptions) {
    super(options);
    this.#beacon = this.#validateBeacon(options.beacon);
    this.#beacon?.[dependents].add(this);
    this.#shadow = shadowSettings(this, options.shadow);
  }

  /** How this light's shadow is computed (used only where ShadowCasting/Shadowed name the light). */
  get shadow(): ShadowSettings {
    return this.#shadow;
  }

  /** Changes some settings; the others keep their values. */
  set shadow(value: Partial<ShadowSettings>) {
    this.#shadow = shadowSettings(this, value, this.#shadow);
    this.touch();
  }

  /** Node whose world frame gives this light's position and direction, if any. */
  get beacon(): SceneNode | undefined {
    return this.#beacon;
  }

  set beacon(node: SceneNode | undefined) {
    const beacon = this.#validateBeacon(node);
    this.#beacon?.[dependents].delete(this);
    this.#beacon = beacon;
    // Moving the beacon moves the light, so the light follows its beacon's changes.
    this.#beacon?.[dependents].add(this);
    this.touch();
  }

  #validateBeacon(node: unknown): SceneNode | undefined {
    if (node !== undefined && !(node instanceof SceneNode)) invalid(this, 'beacon', 'a SceneNode', node);
    return node;
  }
}

/** Options of a directional light. */
export interface DirectionalLightOptions extends PlacedLightOptions {
  /** Direction the light travels (non-zero; stored normalised); default [0, -1, 0], from above. */
  direction?: Vector3;
}

/**
 * Parallel light from infinitely far away, like the sun. Its intensity is π times
 * smaller than a three.js DirectionalLight giving the same diffuse brightness.
 */
export class DirectionalLight extends PlacedLight {
  #direction: Vector3;

  constructor(options: DirectionalLightOptions = {}) {
    super(options);
    knownOptions(this, options, [...PLACED_KEYS, 'direction'], {
      position: 'a directional light has no position; it shines along "direction"',
      target: 'give "direction"',
    });
    this.#direction = direction3(this, 'direction', options.direction ?? [0, -1, 0]);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'DirectionalLight';
  }

  /** Unit direction the light travels. */
  get direction(): Vector3 {
    return this.#direction;
  }

  set direction(value: Vector3) {
    this.#direction = direction3(this, 'direction', value);
    this.touch();
  }
}

/** Options of a point light. */
export interface PointLightOptions extends PlacedLightOptions {
  /** Default [0, 0, 0]. */
  position?: Vector3;
  /** 0 = unlimited; else the light fades smoothly to 0 at this distance (three.js's `distance`). Default 0. */
  range?: number;
  /**
   * Exponent of the distance falloff 1/d^decay, a finite number ≥ 0 as in three.js:
   * 2 (the default) is the physical inverse square, 0 no falloff at all.
   */
  decay?: number;
}

/**
 * Distance attenuation shared by point and spot lights: `1/d^decay` (decay 2, the
 * inverse square, by default), windowed by `(1 − (d/range)⁴)²` so it reaches 0 at
 * `range` without a visible edge (the Karis/Frostbite window); `range` 0 means no window.
 */
export function distanceAttenuation(distance: number, range: number, decay = 2): number {
  const falloff = 1 / Math.max(decay === 0 ? 1 : distance ** decay, 1e-8);
  if (range <= 0) return falloff;
  const ratio = distance / range;
  const window = Math.max(0, Math.min(1, 1 - ratio ** 4));
  return falloff * window * window;
}

/**
 * Light from a point, in all directions. Its intensity is π times smaller than a
 * three.js PointLight giving the same diffuse brightness; `decay` and `range` work
 * like three.js's `decay` and `distance`.
 *
 * @example
 * ```ts
 * // three.js `new PointLight(0xffffff, 10, 0, 2)`:
 * new PointLight({ position: [0, 3, 0], intensity: 10 / Math.PI });
 * // A lamp that lights everything equally, whatever the distance:
 * new PointLight({ position: [0, 3, 0], intensity: 1, decay: 0 });
 * ```
 */
export class PointLight extends PlacedLight {
  #position: Vector3;
  #range: number;
  #decay: number;

  constructor(options: PointLightOptions = {}) {
    super(options);
    if (new.target === PointLight)
      knownOptions(this, options, [...PLACED_KEYS, 'position', 'range', 'decay'], {
        distance: 'use "range"',
      });
    this.#position = vector3(this, 'position', options.position ?? [0, 0, 0]);
    this.#range = nonNegativeNumber(this, 'range', options.range ?? 0);
    this.#decay = nonNegativeNumber(this, 'decay', options.decay ?? 2);
  }

  /** @inheritdoc */
  get kind(): string {
    return 'PointLight';
  }

  /** Position in the light's frame. */
  get position(): Vector3 {
    return this.#position;
  }

  set position(value: Vector3) {
    this.#position = vector3(this, 'position', value);
    this.touch();
  }

  /** Distance at which the light has faded to 0; 0 = unlimited. */
  get range(): number {
    return this.#range;
  }

  set range(value: number) {
    this.#range = nonNegativeNumber(this, 'range', value);
    this.touch();
  }

  /** Exponent of the distance falloff 1/d^decay: 2 = inverse square, 0 = none. */
  get decay(): number {
    return this.#decay;
  }

  set decay(value: number) {
    this.#decay = nonNegativeNumber(this, 'decay', value);
    this.touch();
  }
}

/** Options of a spot light. */
export interface SpotLightOptions extends PointLightOptions {
  /** Direction of the cone axis (stored normalised); default [0, -1, 0]. */
  direction?: Vector3;
  /** Half-angle of the cone in radians, in (0, π/2); default π/6. */
  angle?: number;
  /** Fraction of the cone, from its rim inwards, over which the light fades in [0, 1]; default 0.1. */
  penumbra?: number;
}

/**
 * Light from a point, in a cone. Its intensity is π times smaller than a three.js
 * SpotLight giving the same diffuse brightness; `decay` and `range` work like
 * three.js's `decay` and `distance`.
 */
export class SpotLight extends PointLight {
  #direction: Vector3;
  #angle: number;
  #penumbra: number;

  constructor(options: SpotLightOptions = {}) {
    super(options);
    knownOptions(this, options, [...PLACED_KEYS, 'position', 'range', 'decay', 'direction', 'angle', 'penumbra'], {
      distance: 'use "range"',
      target: 'give "direction"',
    });
    this.#direction = direction3(this, 'direction', options.direction ?? [0, -1, 0]);
    this.#angle = this.#validateAngle(options.angle ?? Math.PI / 6);
    this.#penumbra = numberInRange(this, 'penumbra', options.penumbra ?? 0.1, 0, 1);
  }

  /** @inheritdoc */
  override get kind(): string {
    return 'SpotLight';
  }

  /** Unit direction of the cone axis. */
  get direction(): Vector3 {
    return this.#direction;
  }

  set direction(value: Vector3) {
    this.#direction = direction3(this, 'direction', value);
    this.touch();
  }

  /** Half-angle of the cone in radians. */
  get angle(): number {
    return this.#angle;
  }

  set angle(value: number) {
    this.#angle = this.#validateAngle(value);
    this.touch();
  }

  /** Fraction of the cone over which the light fades. */
  get penumbra(): number {
    return this.#penumbra;
  }

  set penumbra(value: number) {
    this.#penumbra = numberInRange(this, 'penumbra', value, 0, 1);
    this.touch();
  }

  #validateAngle(value: unknown): number {
    if (typeof value !== 'number' || !(value > 0 && value < Math.PI / 2)) {
      invalid(this, 'angle', 'half-angle in radians in (0, π/2)', value);
    }
    return value;
  }
}
