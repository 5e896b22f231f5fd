/**
 * Animation clips: named sets of channels, each driving one property of one target by a
 * keyframe sampler. Translation, rotation and scale channels drive `Transform` nodes
 * (the player composes their matrix T·R·S); weights channels drive anything with a
 * settable `morphWeights` array; value channels drive any other vector of numbers
 * through an `AnimatedValue` (a material's colour, a light's intensity). Everything is
 * checked when the clip is made, so a bad key is refused by name before the first frame.
 */
import { type AnimationSamplerData, type Interpolation, KeyframeSampler, normalize } from './animation-sampler.js';
import { SceneError } from './errors.js';
import { Transform } from './transform.js';
import { describe, invalid } from './validation.js';

/** Raised for a malformed clip or channel; the message names the clip and the channel. */
export class AnimationError extends SceneError {
  /** Name of the clip at fault. */
  readonly clip: string;
  /** Index of the channel at fault in the clip's `channels`, or -1 for the clip itself. */
  readonly channel: number;
  /** What is wrong, without the clip and channel, e.g. `sampler.times[2]: expected times strictly increasing, got 1 after 1`. */
  readonly detail: string;

  constructor(clip: string, channel: number, detail: string) {
    super(`AnimationClip "${clip}"${channel >= 0 ? ` channels[${channel}]` : ''}: ${detail}`);
    this.name = 'AnimationError';
    this.clip = clip;
    this.channel = channel;
    this.detail = detail;
  }
}

/**
 * What a weights channel drives: an object whose `morphWeights` can be read and assigned,
 * such as a shape drawn with morph targets. The player assigns a fresh array each time
 * the weights change, so a setter sees and tracks every change.
 */
export interface MorphWeightsTarget {
  /** One weight per morph target. */
  morphWeights: ArrayLike<number>;
}

/**
 * What a value channel drives: a vector of numbers read and written through the object
 * that owns it, so its setters track every change; e.g. for a light's intensity
 * `{ label: 'lamp intensity', components: 1, read: () => [lamp.intensity], write: (v) => { lamp.intensity = v[0]; } }`.
 */
export interface AnimatedValue {
  /** Names the value in messages, e.g. `Material "paint".emissive`. */
  readonly label: string;
  /** Numbers per value. */
  readonly components: number;
  /** The current value; the player keeps it as the rest pose when it binds the channel. */
  read(): ArrayLike<number>;
  /** Sets the value; the player calls it only when the value changed. */
  write(value: Float64Array): void;
}

/**
 * An `AnimatedValue` for a numeric or numeric-array property of `owner`, written through
 * its setter (the glTF importer's KHR_animation_pointer channels use it). The same owner,
 * property and label give the same value, so clips driving it blend and cross-fade on
 * one binding. Throws `InvalidValueError` when the property holds no number or array of
 * numbers.
 */
export function propertyValue<T extends object>(owner: T, property: keyof T & string, label?: string): AnimatedValue {
  const name = label ?? `${ownerLabel(owner)}.${property}`;
  // One value per property (and label), so clips driving it blend on one binding and a clip cannot drive it twice.
  const made = madeValues.get(owner)?.get(`${property}\n${name}`);
  if (made) return made;
  const current: unknown = owner[property];
  const scalar = typeof current === 'number';
  if (!scalar && !(Array.isArray(current) && current.every((x) => typeof x === 'number')))
    invalid(name, 'value', 'a property holding a number or an array of numbers', current);
  const components = scalar ? 1 : (current as number[]).length;
  const record = owner as Record<string, unknown>;
  const value: AnimatedValue = {
    label: name,
    components,
    read: () => (scalar ? [record[property] as number] : (record[property] as number[])),
    write: (v) => {
      record[property] = scalar ? v[0] : Array.from(v);
    },
  };
  propertyTargets.set(value, { owner, property });
  const byProperty = madeValues.get(owner) ?? new Map<string, AnimatedValue>();
  byProperty.set(`${property}\n${name}`, value);
  madeValues.set(owner, byProperty);
  return value;
}

/** The values `propertyValue` made, by owner, then property and label. */
const madeValues = new WeakMap<object, Map<string, AnimatedValue>>();

/** The owner and property behind each value `propertyValue` made, so a scene file can name them. */
const propertyTargets = new WeakMap<AnimatedValue, { readonly owner: object; readonly property: string }>();

/** The object and property a value made by `propertyValue` writes; undefined for any other value. */
export function propertyTarget(
  value: AnimatedValue,
): { readonly owner: object; readonly property: string } | undefined {
  return propertyTargets.get(value);
}

function ownerLabel(owner: object): string {
  const label = (owner as { label?: unknown }).label;
  if (typeof label === 'function') return String(label.call(owner));
  return owner.constructor?.name ?? 'object';
}

/** The property of a `Transform` a channel drives. */
export type TransformPath = 'translation' | 'rotation' | 'scale';

/** A channel that drives the translation, rotation or scale of a `Transform`. */
export interface TransformChannel {
  /** The node to move. */
  readonly target: Transform;
  /** Which part of its T·R·S. */
  readonly path: TransformPath;
  /** The keys. */
  readonly sampler: AnimationSamplerData;
}

/** A channel that drives morph-target weights. */
export interface WeightsChannel {
  /** The object whose `morphWeights` change. */
  readonly target: MorphWeightsTarget;
  /** Always `weights`. */
  readonly path: 'weights';
  /** The keys: one value per morph target per key. */
  readonly sampler: AnimationSamplerData;
}

/** A channel that drives any other vector of numbers. */
export interface ValueChannel {
  /** The value that changes. */
  readonly target: AnimatedValue;
  /** Always `value`. */
  readonly path: 'value';
  /** The keys: `target.components` numbers per key. */
  readonly sampler: AnimationSamplerData;
}

/** One animated property of one target. */
export type AnimationChannel = TransformChannel | WeightsChannel | ValueChannel;

/** A channel after validation: its sampler in float64. */
export interface ClipChannel {
  /** The animated object. */
  readonly target: Transform | MorphWeightsTarget | AnimatedValue;
  /** The animated property. */
  readonly path: TransformPath | 'weights' | 'value';
  /** The validated keys. */
  readonly sampler: KeyframeSampler;
}

/** Options of `AnimationClip`. */
export interface AnimationClipOptions {
  /** The clip's name, used in messages and to find it among a file's clips. */
  name?: string;
  /** Default: the time of the last key of any channel. */
  duration?: number;
}

const PATHS: readonly string[] = ['translation', 'rotation', 'scale', 'weights', 'value'];
const INTERPOLATIONS: readonly string[] = ['STEP', 'LINEAR', 'CUBICSPLINE'];

/** A named set of channels played together, e.g. `walk`. Immutable once made. */
export class AnimationClip {
  /** The clip's name. */
  readonly name: string;
  /** Length in seconds: loops wrap and `once` actions end here. */
  readonly duration: number;
  /** The validated channels, in the order given. */
  readonly channels: readonly ClipChannel[];

  /** Makes a clip, checking every channel: throws `AnimationError` naming the channel at fault. */
  constructor(channels: readonly AnimationChannel[], options: AnimationClipOptions = {}) {
    const name = options.name ?? 'clip';
    if (typeof name !== 'string')
      throw new AnimationError(String(name), -1, `name: expected a string, got ${describe(name)}`);
    this.name = name;
    if (!Array.isArray(channels))
      throw new AnimationError(name, -1, `expected an array of channels, got ${describe(channels)}`);
    const seen = new Map<object, Set<string>>();
    this.channels = channels.map((channel, i) => {
      const checked = validChannel(name, i, channel);
      const paths = seen.get(checked.target) ?? new Set<string>();
      if (paths.has(checked.path))
        throw new AnimationError(name, i, `drives the ${checked.path} of a target another channel of the clip drives`);
      paths.add(checked.path);
      seen.set(checked.target, paths);
      return checked;
    });
    const end = this.channels.reduce((m, c) => Math.max(m, c.sampler.end), 0);
    if (options.duration !== undefined) {
      const d = options.duration;
      if (typeof d !== 'number' || !Number.isFinite(d) || d < 0)
        throw new AnimationError(name, -1, `duration: expected a number ≥ 0, got ${describe(d)}`);
      this.duration = d;
    } else {
      this.duration = end;
    }
  }
}

function validChannel(clip: string, index: number, channel: AnimationChannel): ClipChannel {
  const fail = (detail: string): never => {
    throw new AnimationError(clip, index, detail);
  };
  if (typeof channel !== 'object' || channel === null)
    fail(`expected { target, path, sampler }, got ${describe(channel)}`);
  const { target, path, sampler } = channel;
  if (typeof path !== 'string' || !PATHS.includes(path))
    fail(`path: expected one of ${PATHS.join(', ')}, got ${describe(path)}`);
  let components: number | undefined;
  if (path === 'weights') {
    if (typeof target !== 'object' || target === null || !('morphWeights' in target))
      fail(
        `target: a weights channel needs an object with morphWeights (a shape with morph targets), got ${describe(target)}`,
      );
  } else if (path === 'value') {
    const value = target as Partial<AnimatedValue> | null;
    if (
      typeof value !== 'object' ||
      value === null ||
      typeof value.read !== 'function' ||
      typeof value.write !== 'function' ||
      !Number.isInteger(value.components) ||
      value.components! < 1
    )
      fail(
        `target: a value channel needs an AnimatedValue { label, components, read, write }, got ${describe(target)}`,
      );
    components = (target as AnimatedValue).components;
  } else {
    if (!(target instanceof Transform))
      fail(`target: a ${path} channel needs a Transform node, got ${describe(target)}`);
    components = path === 'rotation' ? 4 : 3;
  }
  if (typeof sampler !== 'object' || sampler === null)
    fail(`sampler: expected { times, values, interpolation }, got ${describe(sampler)}`);
  const interpolation = (sampler.interpolation ?? 'LINEAR') as Interpolation;
  if (!INTERPOLATIONS.includes(interpolation))
    fail(`sampler.interpolation: expected STEP, LINEAR or CUBICSPLINE, got ${describe(sampler.interpolation)}`);
  const times = numbers(sampler.times, 'sampler.times', fail);
  const values = numbers(sampler.values, 'sampler.values', fail);
  if (times.length === 0) fail('sampler.times: expected at least one key, got none');
  for (let k = 0; k < times.length; k++) {
    if (times[k]! < 0) fail(`sampler.times[${k}]: expected a time ≥ 0, got ${times[k]}`);
    if (k > 0 && !(times[k]! > times[k - 1]!))
      fail(`sampler.times[${k}]: expected times strictly increasing, got ${times[k]} after ${times[k - 1]}`);
  }
  const cubic = interpolation === 'CUBICSPLINE';
  const perKey = cubic ? 3 : 1;
  if (components === undefined) {
    // Weights: as many components as the values give per key.
    components = values.length / (times.length * perKey);
    if (!Number.isInteger(components) || components < 1)
      fail(
        `sampler.values: ${values.length} numbers for ${times.length} keys is not a whole number of weights per key${cubic ? ' (CUBICSPLINE stores in-tangent, value, out-tangent per key)' : ''}`,
      );
    const current = (target as MorphWeightsTarget).morphWeights;
    if (current && typeof current.length === 'number' && current.length !== components)
      fail(`sampler.values: ${components} weights per key, but the target has ${current.length} morph targets`);
  } else if (values.length !== times.length * perKey * components) {
    fail(
      `sampler.values: expected ${times.length * perKey * components} numbers (${times.length} keys × ${cubic ? '3 elements × ' : ''}${components}), got ${values.length}`,
    );
  }
  if (path === 'rotation' && !cubic) {
    // Unit quaternions are what glTF requires; normalising makes slerp exact for near-unit input.
    const q = new Float64Array(4);
    for (let k = 0; k < times.length; k++) {
      q.set(values.subarray(4 * k, 4 * k + 4));
      if (Math.hypot(...q) === 0) fail(`sampler.values: key ${k} is the zero quaternion; expected a unit [x, y, z, w]`);
      values.set(normalize(q), 4 * k);
    }
  }
  return {
    target: target as Transform | MorphWeightsTarget | AnimatedValue,
    path,
    sampler: new KeyframeSampler(times, values, components, interpolation, path === 'rotation'),
  };
}

function numbers(value: unknown, property: string, fail: (detail: string) => never): Float64Array {
  if (value === null || typeof value !== 'object' || typeof (value as ArrayLike<number>).length !== 'number')
    fail(`${property}: expected an array of numbers, got ${describe(value)}`);
  const bad = Array.prototype.findIndex.call(value, (x: unknown) => typeof x !== 'number' || !Number.isFinite(x));
  if (bad >= 0)
    fail(`${property}[${bad}]: expected a finite number, got ${describe((value as ArrayLike<unknown>)[bad])}`);
  return Float64Array.from(value as ArrayLike<number>);
}
