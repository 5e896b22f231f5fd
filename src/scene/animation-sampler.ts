/**
 * Keyframe samplers: the value of an animated property at a time, interpolated as the
 * glTF 2.0 specification's appendix C defines STEP, LINEAR and CUBICSPLINE. Rotations
 * are unit quaternions `[x, y, z, w]`: LINEAR slerps them along the shorter arc,
 * CUBICSPLINE normalises the Hermite result. Before the first key the first value holds,
 * after the last key the last.
 */

/** How a sampler interpolates between keys, named as in glTF. */
export type Interpolation = 'STEP' | 'LINEAR' | 'CUBICSPLINE';

/** Keyframes of one animated property, as an application or a glTF file gives them. */
export interface AnimationSamplerData {
  /** Key times in seconds, non-negative and strictly increasing. */
  readonly times: ArrayLike<number>;
  /**
   * The values, `components` numbers per key (3 for translation and scale, 4 for
   * rotation, one per morph target for weights); for CUBICSPLINE three elements per key,
   * in-tangent, value, out-tangent, as glTF stores them.
   */
  readonly values: ArrayLike<number>;
  /** Default `LINEAR`. */
  readonly interpolation?: Interpolation;
}

/**
 * A validated sampler: float64 copies of the keys, so the application's arrays may be
 * changed or reused afterwards without changing the clip.
 */
export class KeyframeSampler {
  /** Key times, strictly increasing. */
  readonly times: Float64Array;
  /** Values as in `AnimationSamplerData.values`. */
  readonly values: Float64Array;
  /** Numbers per element. */
  readonly components: number;
  /** How keys are interpolated. */
  readonly interpolation: Interpolation;
  /** Whether the values are quaternions (slerped, normalised). */
  readonly rotation: boolean;

  constructor(
    times: Float64Array,
    values: Float64Array,
    components: number,
    interpolation: Interpolation,
    rotation: boolean,
  ) {
    this.times = times;
    this.values = values;
    this.components = components;
    this.interpolation = interpolation;
    this.rotation = rotation;
  }

  /** Time of the last key. */
  get end(): number {
    return this.times[this.times.length - 1]!;
  }

  /** Writes the value at time `t` into `out` (length `components`) and returns it. */
  sample(t: number, out: Float64Array): Float64Array {
    const { times, components: n } = this;
    const cubic = this.interpolation === 'CUBICSPLINE';
    const last = times.length - 1;
    if (last === 0 || t <= times[0]!) return this.#key(0, cubic, out);
    if (t >= times[last]!) return this.#key(last, cubic, out);
    // The key k with times[k] <= t < times[k + 1], by bisection.
    let lo = 0;
    let hi = last;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid]! <= t) lo = mid;
      else hi = mid;
    }
    const k = lo;
    if (this.interpolation === 'STEP') return this.#key(k, false, out);
    const td = times[k + 1]! - times[k]!;
    const s = (t - times[k]!) / td;
    const v = this.values;
    if (!cubic) {
      const a = k * n;
      const b = (k + 1) * n;
      if (this.rotation) return slerp(v, a, b, s, out);
      for (let i = 0; i < n; i++) out[i] = v[a + i]! + s * (v[b + i]! - v[a + i]!);
      return out;
    }
    // Cubic Hermite spline: p0 = v_k, m0 = td·b_k (out-tangent), p1 = v_k+1, m1 = td·a_k+1 (in-tangent).
    const s2 = s * s;
    const s3 = s2 * s;
    const h00 = 2 * s3 - 3 * s2 + 1;
    const h10 = s3 - 2 * s2 + s;
    const h01 = -2 * s3 + 3 * s2;
    const h11 = s3 - s2;
    const p0 = (3 * k + 1) * n;
    const b0 = (3 * k + 2) * n;
    const a1 = 3 * (k + 1) * n;
    const p1 = (3 * (k + 1) + 1) * n;
    for (let i = 0; i < n; i++) {
      out[i] = h00 * v[p0 + i]! + h10 * td * v[b0 + i]! + h01 * v[p1 + i]! + h11 * td * v[a1 + i]!;
    }
    if (this.rotation) normalize(out);
    return out;
  }

  #key(k: number, cubic: boolean, out: Float64Array): Float64Array {
    const n = this.components;
    const start = (cubic ? 3 * k + 1 : k) * n;
    for (let i = 0; i < n; i++) out[i] = this.values[start + i]!;
    if (this.rotation && cubic) normalize(out);
    return out;
  }
}

/**
 * The spec's slerp: along the shorter arc (the second quaternion's sign flipped when the
 * dot product is negative); nearly equal quaternions are lerped and normalised, where
 * sin(angle) would divide by almost zero.
 */
function slerp(v: Float64Array, a: number, b: number, s: number, out: Float64Array): Float64Array {
  let d = v[a]! * v[b]! + v[a + 1]! * v[b + 1]! + v[a + 2]! * v[b + 2]! + v[a + 3]! * v[b + 3]!;
  const sign = d < 0 ? -1 : 1;
  d = Math.min(1, Math.abs(d));
  let wa: number;
  let wb: number;
  if (d > 1 - 1e-9) {
    wa = 1 - s;
    wb = s;
  } else {
    const angle = Math.acos(d);
    const sin = Math.sin(angle);
    wa = Math.sin((1 - s) * angle) / sin;
    wb = Math.sin(s * angle) / sin;
  }
  for (let i = 0; i < 4; i++) out[i] = wa * v[a + i]! + sign * wb * v[b + i]!;
  return normalize(out);
}

/** Scales `q` to unit length (left as it is when it is zero). */
export function normalize(q: Float64Array): Float64Array {
  const length = Math.hypot(q[0]!, q[1]!, q[2]!, q[3]!);
  if (length > 0) for (let i = 0; i < 4; i++) q[i] = q[i]! / length;
  return q;
}
