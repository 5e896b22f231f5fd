/**
 * Checks shared by constructors, setters, generators and the scene-file loader.
 * Each returns the accepted value or throws an `InvalidValueError` whose detail
 * reads `expected …, got …`, so the loader can re-target it at a JSON path.
 */
import { InvalidValueError } from './errors.js';

/** Who owns the property: a label, or anything that can produce one (a node). */
export type Subject = string | { label(): string };

/** An `[x, y, z]` triple. */
export type Vector3 = readonly [number, number, number];

const MAX_LISTED = 6;

/** Formats a value for an error message: strings quoted, NaN and Infinity spelled out. */
export function describe(value: unknown): string {
  if (typeof value === 'string') return JSON.stringify(value);
  if (typeof value === 'number' || typeof value === 'boolean' || typeof value === 'bigint') return String(value);
  if (value === null) return 'null';
  if (value === undefined) return 'undefined';
  if (Array.isArray(value)) {
    const shown = value.slice(0, MAX_LISTED).map(describe);
    if (value.length > MAX_LISTED) shown.push(`… (${value.length} items)`);
    return `[${shown.join(', ')}]`;
  }
  if (ArrayBuffer.isView(value))
    return `${value.constructor.name}(${(value as unknown as ArrayLike<number>).length ?? value.byteLength})`;
  if (typeof value === 'function') return 'a function';
  return 'an object';
}

function fail(subject: Subject, property: string, detail: string): never {
  throw new InvalidValueError(typeof subject === 'string' ? subject : subject.label(), property, detail);
}

/** Throws the standard `expected …, got …` error for `property` of `subject`. */
export function invalid(subject: Subject, property: string, expected: string, value: unknown): never {
  fail(subject, property, `expected ${expected}, got ${describe(value)}`);
}

/** A finite number. */
export function finiteNumber(subject: Subject, property: string, value: unknown): number {
  if (typeof value !== 'number' || !Number.isFinite(value)) invalid(subject, property, 'finite number', value);
  return value;
}

/** A number in the closed interval `[min, max]`. */
export function numberInRange(subject: Subject, property: string, value: unknown, min: number, max: number): number {
  if (typeof value !== 'number' || !(value >= min && value <= max)) {
    invalid(subject, property, `number in [${min},${max}]`, value);
  }
  return value;
}

/** A finite number greater than zero. */
export function positiveNumber(subject: Subject, property: string, value: unknown): number {
  if (typeof value !== 'number' || !Number.isFinite(value) || value <= 0) {
    invalid(subject, property, 'positive finite number', value);
  }
  return value;
}

/** A finite number greater than or equal to zero. */
export function nonNegativeNumber(subject: Subject, property: string, value: unknown): number {
  if (typeof value !== 'number' || !Number.isFinite(value) || value < 0) {
    invalid(subject, property, 'finite number ≥ 0', value);
  }
  return value;
}

/** An integer in `[min, max]`. */
export function integerInRange(subject: Subject, property: string, value: unknown, min: number, max: number): number {
  if (typeof value !== 'number' || !Number.isInteger(value) || value < min || value > max) {
    const range = max === Number.MAX_SAFE_INTEGER ? `≥ ${min}` : `in [${min},${max}]`;
    invalid(subject, property, `integer ${range}`, value);
  }
  return value;
}

/** A boolean. */
export function booleanValue(subject: Subject, property: string, value: unknown): boolean {
  if (typeof value !== 'boolean') invalid(subject, property, 'boolean', value);
  return value;
}

/** A string. */
export function stringValue(subject: Subject, property: string, value: unknown): string {
  if (typeof value !== 'string') invalid(subject, property, 'string', value);
  return value;
}

/** One of a fixed set of strings. */
export function oneOf<T extends string>(subject: Subject, property: string, value: unknown, choices: readonly T[]): T {
  if (typeof value !== 'string' || !(choices as readonly string[]).includes(value)) {
    invalid(subject, property, `one of ${choices.map((c) => JSON.stringify(c)).join(', ')}`, value);
  }
  return value as T;
}

function isNumberList(value: unknown, length: number): value is ArrayLike<number> {
  if (!Array.isArray(value) && !ArrayBuffer.isView(value)) return false;
  const list = value as ArrayLike<unknown>;
  if (list.length !== length) return false;
  for (let i = 0; i < length; i++) if (typeof list[i] !== 'number' || !Number.isFinite(list[i])) return false;
  return true;
}

/** `length` finite numbers (array or typed array), checked and returned as given (no copy). */
export function finiteNumberList(
  subject: Subject,
  property: string,
  value: unknown,
  length: number,
): ArrayLike<number> {
  if (!isNumberList(value, length)) invalid(subject, property, `${length} finite numbers`, value);
  return value;
}

/** `length` finite numbers (array or typed array); returns a plain copy. */
export function finiteNumbers(subject: Subject, property: string, value: unknown, length: number): number[] {
  if (!isNumberList(value, length)) invalid(subject, property, `${length} finite numbers`, value);
  return Array.from(value);
}

/** An `[x, y, z]` of finite numbers; returns a frozen copy. */
export function vector3(subject: Subject, property: string, value: unknown): Vector3 {
  if (!isNumberList(value, 3)) invalid(subject, property, '[x, y, z] of finite numbers', value);
  return Object.freeze([value[0], value[1], value[2]] as const);
}

/** A non-zero `[x, y, z]`, returned normalised. */
export function direction3(subject: Subject, property: string, value: unknown): Vector3 {
  const v = isNumberList(value, 3) ? value : undefined;
  const length = v ? Math.hypot(v[0], v[1], v[2]) : 0;
  if (!v || !(length > 0) || !Number.isFinite(length))
    invalid(subject, property, 'non-zero [x, y, z] of finite numbers', value);
  return Object.freeze([v[0] / length, v[1] / length, v[2] / length] as const);
}

/**
 * Rejects option keys a constructor does not know, so that a typo or a three.js
 * habit (`color` for a material's `diffuse`, `fov` in degrees) fails loudly instead
 * of silently giving defaults. `hints` maps a common wrong key to advice; `property`
 * names a nested options object (`shadow` makes errors say `shadow.size`).
 */
export function knownOptions(
  subject: Subject,
  options: unknown,
  keys: readonly string[],
  hints: Readonly<Record<string, string>> = {},
  property = '',
): void {
  if (options === undefined) return;
  if (typeof options !== 'object' || options === null || Array.isArray(options))
    invalid(subject, property || 'options', 'an options object', options);
  for (const [key, value] of Object.entries(options)) {
    // An option set to undefined is an option not given, as in the constructors' defaults.
    if (keys.includes(key) || value === undefined) continue;
    const hint = Object.hasOwn(hints, key) ? hints[key] : undefined;
    fail(
      subject,
      property ? `${property}.${key}` : key,
      `is not an option${hint ? `; ${hint}` : ''} (known: ${keys.join(', ')})`,
    );
  }
}
