/**
 * Quality knobs (DESIGN §5, "report error against run time"): a technique names the
 * settings that trade image quality for time, and the harness renders each value,
 * timing it and measuring its error against a reference image. Later techniques
 * (shadow map size, PCF taps, peel layers, …) add their own entries here.
 */

/**
 * How a frame is set up around the renderer. The standard renderer's knobs are
 * properties of the drawing buffer, so the bench applies them without any change
 * to the library.
 */
export interface FrameSetup {
  /** Multisampled drawing buffer (the context attribute `antialias`). */
  readonly antialias: boolean;
  /** Render at this many times the output size in each direction, then box-filter down. */
  readonly supersample: number;
}

/** One setting of a knob. */
export interface KnobValue {
  /** As the report prints it, e.g. `4×`. */
  readonly label: string;
  /** What the setting changes relative to the technique's baseline setup. */
  readonly setup: Partial<FrameSetup>;
}

/** A named setting and the values the harness runs, from cheapest to best. */
export interface QualityKnob {
  readonly name: string;
  readonly values: readonly KnobValue[];
}

/** The knobs of one technique and the setup that renders its reference image. */
export interface TechniqueQuality {
  readonly technique: string;
  /** The setup every knob value starts from. */
  readonly baseline: FrameSetup;
  /** The highest-quality setup; its image is the reference until the ray tracer's is used. */
  readonly reference: FrameSetup;
  readonly knobs: readonly QualityKnob[];
}

/** The standard renderer's knobs: edge anti-aliasing by MSAA or by supersampling. */
export const standardRendererQuality: TechniqueQuality = {
  technique: 'standard',
  baseline: { antialias: false, supersample: 1 },
  reference: { antialias: false, supersample: 4 },
  knobs: [
    {
      name: 'msaa',
      values: [
        { label: 'off', setup: { antialias: false } },
        { label: 'on', setup: { antialias: true } },
      ],
    },
    {
      name: 'supersample',
      values: [1, 2, 3, 4].map((f) => ({ label: `${f}×`, setup: { supersample: f } })),
    },
  ],
};

/** The full setup of one knob value. */
export function setupOf(quality: TechniqueQuality, value: KnobValue): FrameSetup {
  return { ...quality.baseline, ...value.setup };
}
