/**
 * How a scene draws shapes whose material alpha is below 1: sorted back to
 * front (the default) or order-independent by depth peeling. A
 * scene-level setting like Babylon's `scene.useOrderIndependentTransparency`: the
 * choice is a trade of image quality for time that holds for the whole frame, not
 * for single shapes (peeling peels every transparent shape together).
 */
import { integerInRange, invalid, knownOptions, oneOf, type Subject } from './validation.js';

/** The transparency techniques a scene can ask for. */
export type TransparencyTechniqueName = 'sorted' | 'depth-peeling';

/** Every transparency technique name. */
export const transparencyTechniqueNames: readonly TransparencyTechniqueName[] = ['sorted', 'depth-peeling'];

/** Most depth layers a scene may ask for: each costs a draw of every transparent shape and a full-screen pass. */
export const MAX_PEEL_LAYERS = 16;

/** A scene's transparency settings, validated and frozen. */
export interface TransparencySettings {
  /** Default `sorted`. */
  readonly technique: TransparencyTechniqueName;
  /**
   * Depth peeling: the number of layers peeled every frame (1–16), or `adaptive`:
   * peel until a layer comes out empty (an occlusion query per layer), at most
   * `maxLayers`. Default 4.
   */
  readonly layers: number | 'adaptive';
  /** Adaptive depth peeling: the most layers peeled (1–16); default 8. */
  readonly maxLayers: number;
}

/** The settings of a scene that was given none. */
export const defaultTransparencySettings: TransparencySettings = Object.freeze({
  technique: 'sorted',
  layers: 4,
  maxLayers: 8,
});

const KEYS = ['technique', 'layers', 'maxLayers'];

/** Validates `value` (a partial settings object) over `base`; the property is named `transparency.<key>` in errors. */
export function transparencySettings(
  subject: Subject,
  value: unknown,
  base: TransparencySettings = defaultTransparencySettings,
): TransparencySettings {
  if (value === undefined) return base;
  knownOptions(
    subject,
    value,
    KEYS,
    {
      passes: 'use "layers" (depth layers peeled per frame)',
      passCount: 'use "layers"',
      layerCount: 'use "layers"',
      type: 'use "technique"',
      orderIndependent: 'use technique: "depth-peeling"',
    },
    'transparency',
  );
  const v = value as Partial<Record<keyof TransparencySettings, unknown>>;
  const layers = v.layers ?? base.layers;
  if (
    layers !== 'adaptive' &&
    (typeof layers !== 'number' || !Number.isInteger(layers) || layers < 1 || layers > MAX_PEEL_LAYERS)
  ) {
    invalid(subject, 'transparency.layers', `an integer in [1,${MAX_PEEL_LAYERS}] or "adaptive"`, layers);
  }
  return Object.freeze({
    technique: oneOf(subject, 'transparency.technique', v.technique ?? base.technique, transparencyTechniqueNames),
    layers: layers as number | 'adaptive',
    maxLayers: integerInRange(subject, 'transparency.maxLayers', v.maxLayers ?? base.maxLayers, 1, MAX_PEEL_LAYERS),
  });
}
