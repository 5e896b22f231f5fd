/**
 * How a light's shadow is computed: the technique and its quality
 * knobs. They belong to the light, as in three.js's `light.shadow`: the attributes
 * `ShadowCasting`/`Shadowed` say *which* shapes take part, these say *how*.
 */
import { invalid, knownOptions, nonNegativeNumber, numberInRange, oneOf, type Subject } from './validation.js';

/** The shadow techniques a light can ask for; `auto` lets the renderer choose (and say why in `explain()`). */
export type ShadowTechniqueName = 'auto' | 'shadow-map' | 'shadow-volume' | 'soft-shadow-map';

/** Every shadow technique name. */
export const shadowTechniqueNames: readonly ShadowTechniqueName[] = [
  'auto',
  'shadow-map',
  'shadow-volume',
  'soft-shadow-map',
];

/** Percentage-closer filter sizes: taps in a square grid, each a hardware-filtered (bilinear) comparison. */
export const shadowFilterTaps = [1, 4, 9, 16, 25] as const;

/** A light's shadow settings, validated and frozen. */
export interface ShadowSettings {
  /** Default `auto`. */
  readonly technique: ShadowTechniqueName;
  /** Shadow-map resolution in texels per side (a power of two, 256–8192); default 2048. */
  readonly mapSize: number;
  /** PCF taps: 1, 4, 9, 16 or 25; default 9. */
  readonly filterTaps: (typeof shadowFilterTaps)[number];
  /** Slope-scaled depth bias of shadow maps, in units of the depth slope (polygon offset factor); default 1.5. */
  readonly slopeBias: number;
  /** Normal-offset bias: the lookup moves this many shadow-map texels along the surface normal; default 1. */
  readonly normalBias: number;
  /**
   * Size of the light for `soft-shadow-map`: the penumbra grows with it and with the
   * distance from caster to receiver. World units (the lamp's diameter) for spot
   * lights; for directional lights the angular diameter in radians (the sun ≈ 0.01).
   * Default 0.1.
   */
  readonly lightSize: number;
}

/** The settings of a light that was given none. */
export const defaultShadowSettings: ShadowSettings = Object.freeze({
  technique: 'auto',
  mapSize: 2048,
  filterTaps: 9,
  slopeBias: 1.5,
  normalBias: 1,
  lightSize: 0.1,
});

const KEYS = ['technique', 'mapSize', 'filterTaps', 'slopeBias', 'normalBias', 'lightSize'];

/** Validates `value` (a partial settings object) over `base`; the property is named `shadow.<key>` in errors. */
export function shadowSettings(
  subject: Subject,
  value: unknown,
  base: ShadowSettings = defaultShadowSettings,
): ShadowSettings {
  if (value === undefined) return base;
  knownOptions(
    subject,
    value,
    KEYS,
    { size: 'use "mapSize" (texels per side)', bias: 'use "slopeBias" and "normalBias"', type: 'use "technique"' },
    'shadow',
  );
  const v = value as Partial<Record<keyof ShadowSettings, unknown>>;
  const mapSize = v.mapSize ?? base.mapSize;
  if (
    typeof mapSize !== 'number' ||
    !Number.isInteger(mapSize) ||
    mapSize < 256 ||
    mapSize > 8192 ||
    (mapSize & (mapSize - 1)) !== 0
  ) {
    invalid(subject, 'shadow.mapSize', 'a power of two in [256,8192]', mapSize);
  }
  const taps = v.filterTaps ?? base.filterTaps;
  if (!(shadowFilterTaps as readonly unknown[]).includes(taps))
    invalid(subject, 'shadow.filterTaps', 'one of 1, 4, 9, 16, 25', taps);
  return Object.freeze({
    technique: oneOf(subject, 'shadow.technique', v.technique ?? base.technique, shadowTechniqueNames),
    mapSize,
    filterTaps: taps as ShadowSettings['filterTaps'],
    slopeBias: numberInRange(subject, 'shadow.slopeBias', v.slopeBias ?? base.slopeBias, 0, 16),
    normalBias: numberInRange(subject, 'shadow.normalBias', v.normalBias ?? base.normalBias, 0, 16),
    lightSize: nonNegativeNumber(subject, 'shadow.lightSize', v.lightSize ?? base.lightSize),
  });
}
