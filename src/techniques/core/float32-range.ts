/**
 * The boundary between float64 scene data and float32 GPU data: values
 * are computed in double precision on the CPU and rounded once, here. A value that
 * does not survive the rounding (NaN, ±Infinity, beyond ±3.4e38) would reach the GPU
 * as Inf/NaN and draw garbage or nothing, so it is refused with an error naming the
 * node and property it came from.
 */
import { InvalidValueError } from '../../scene/errors.js';
import { describe, type Subject } from '../../scene/validation.js';

/** The largest finite float32. */
export const FLOAT32_MAX = 3.4028234663852886e38;

/** Whether every value is finite after rounding to float32. */
export function fitsFloat32(values: ArrayLike<number>): boolean {
  for (let i = 0; i < values.length; i++) {
    const v = values[i]!;
    if (!(Math.abs(v) <= FLOAT32_MAX)) return false;
  }
  return true;
}

/** The largest magnitude among `values` (NaN if one is NaN), for messages. */
export function largestMagnitude(values: ArrayLike<number>): number {
  let worst = 0;
  for (let i = 0; i < values.length; i++) {
    const a = Math.abs(values[i]!);
    if (Number.isNaN(a)) return NaN;
    if (a > worst) worst = a;
  }
  return worst;
}

/** Rounds `values` to float32, or throws `InvalidValueError` for `subject.property`. */
export function float32Vector(subject: Subject, property: string, values: ArrayLike<number>): Float32Array {
  if (!fitsFloat32(values)) {
    const label = typeof subject === 'string' ? subject : subject.label();
    throw new InvalidValueError(
      label,
      property,
      `gives ${describe(Array.from(values))} on the GPU side, beyond float32 (±3.4e38); use smaller values`,
    );
  }
  return Float32Array.from(values);
}
