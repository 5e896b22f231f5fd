/**
 * The global effects' entries in the scene file (`scene.effects`): for each `type`, the
 * keys it takes, how to build the effect from them and how to write it back. The file
 * holds data only, so a `motion-blur` there has no `at(t)` callback: it renders the
 * scene once until the application gives the effect a callback in code.
 */
import { DepthOfField, MotionBlur, Stereo, Supersampling } from './accumulation-effects.js';
import { GreyscaleFilter, SepiaFilter, type GlobalEffect } from './global-effects.js';
import { BlurFilter, DepthEdgesFilter, SharpenFilter, ToneMapping } from './image-filters.js';

/** A JSON value of an effect entry. */
type Json = string | number | boolean | readonly number[];

/** One effect type of the scene file. */
export interface EffectFileType {
  /** The keys an entry may have besides `type`. */
  readonly keys: readonly string[];
  /** Builds the effect from the entry's fields (validation errors name the property). */
  make(fields: Readonly<Record<string, unknown>>): GlobalEffect;
  /** Whether `effect` is of this type. */
  is(effect: GlobalEffect): boolean;
  /** The entry's fields besides `type` and `name`. */
  save(effect: GlobalEffect): Record<string, Json>;
}

// Options come straight from JSON; the constructors validate every value.
const options = <T>(fields: Readonly<Record<string, unknown>>): T =>
  Object.fromEntries(Object.entries(fields).filter(([k]) => k !== 'type')) as T;
const accumulationKeys = ['samples', 'progressive', 'maxSamples'];
const accumulation = (e: DepthOfField | Supersampling | MotionBlur): Record<string, Json> => ({
  samples: e.samples,
  ...(e.progressive ? { progressive: true, maxSamples: e.maxSamples } : {}),
});

/** The effect types by their name in the file, in the order error messages list them. */
export const effectFileTypes: Readonly<Record<string, EffectFileType>> = {
  greyscale: {
    keys: ['amount'],
    make: (f) => new GreyscaleFilter(options(f)),
    is: (e) => e instanceof GreyscaleFilter,
    save: (e) => ({ amount: (e as GreyscaleFilter).amount }),
  },
  sepia: {
    keys: ['amount'],
    make: (f) => new SepiaFilter(options(f)),
    is: (e) => e instanceof SepiaFilter,
    save: (e) => ({ amount: (e as SepiaFilter).amount }),
  },
  'depth-of-field': {
    keys: ['aperture', 'focusDistance', 'mode', ...accumulationKeys],
    make: (f) => new DepthOfField(options(f)),
    is: (e) => e instanceof DepthOfField,
    save: (e) => {
      const d = e as DepthOfField;
      return { aperture: d.aperture, focusDistance: d.focusDistance, ...accumulation(d), mode: d.mode };
    },
  },
  supersampling: {
    keys: accumulationKeys,
    make: (f) => new Supersampling(options(f)),
    is: (e) => e instanceof Supersampling,
    save: (e) => accumulation(e as Supersampling),
  },
  stereo: {
    keys: ['mode', 'eyeSeparation', 'convergence'],
    make: (f) => new Stereo(options(f)),
    is: (e) => e instanceof Stereo,
    save: (e) => {
      const s = e as Stereo;
      return { mode: s.mode, eyeSeparation: s.eyeSeparation, convergence: s.convergence };
    },
  },
  'motion-blur': {
    keys: ['samples', 'shutter', 'mode'],
    make: (f) => new MotionBlur(options(f)),
    is: (e) => e instanceof MotionBlur,
    save: (e) => ({
      samples: (e as MotionBlur).samples,
      shutter: (e as MotionBlur).shutter,
      mode: (e as MotionBlur).mode,
    }),
  },
  blur: {
    keys: ['radius'],
    make: (f) => new BlurFilter(options(f)),
    is: (e) => e instanceof BlurFilter,
    save: (e) => ({ radius: (e as BlurFilter).radius }),
  },
  sharpen: {
    keys: ['amount'],
    make: (f) => new SharpenFilter(options(f)),
    is: (e) => e instanceof SharpenFilter,
    save: (e) => ({ amount: (e as SharpenFilter).amount }),
  },
  'depth-edges': {
    keys: ['color', 'threshold'],
    make: (f) => new DepthEdgesFilter(options(f)),
    is: (e) => e instanceof DepthEdgesFilter,
    save: (e) => ({ color: [...(e as DepthEdgesFilter).color], threshold: (e as DepthEdgesFilter).threshold }),
  },
  'tone-mapping': {
    keys: ['operator', 'exposure'],
    make: (f) => new ToneMapping(options(f)),
    is: (e) => e instanceof ToneMapping,
    save: (e) => ({ operator: (e as ToneMapping).operator, exposure: (e as ToneMapping).exposure }),
  },
};
