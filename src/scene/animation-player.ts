/**
 * The animation player (mixer): plays clips as actions on the application's clock and
 * writes the blended pose into the scene. Every action's time is a function of the
 * player's time, so setting `player.time` (backwards too) poses the scene exactly as
 * `update(dt)` reaching that time would, and `MotionBlur` can pose any instant between
 * two frames without disturbing the playback. Per target, the actions' values are
 * blended by their weights (lerp; nlerp for rotations) over the rest pose, and a target
 * is written only when its value changed, so version tracking re-renders, re-culls and
 * re-caches exactly what moved.
 */
import { mat4 } from 'gl-matrix';
import type { PoseAtTime } from './accumulation-effects.js';
import type { AnimatedValue, AnimationClip, ClipChannel, MorphWeightsTarget } from './animation-clip.js';
import { normalize } from './animation-sampler.js';
import { matrix64, type Transform } from './transform.js';
import { finiteNumber, invalid, knownOptions, nonNegativeNumber, oneOf } from './validation.js';

/**
 * What happens at the end of a clip: `repeat` starts it again, `once` holds its last
 * pose, `ping-pong` plays it backwards to the start and forwards again.
 */
export type LoopMode = 'repeat' | 'once' | 'ping-pong';

/** Options of `AnimationPlayer.action`. */
export interface AnimationActionOptions {
  /** Default `repeat`. */
  loop?: LoopMode;
  /** Clip seconds per player second; negative plays backwards. Default 1. */
  speed?: number;
  /** Share of the blended pose, ≥ 0; default 1. */
  weight?: number;
}

const LOOP_MODES: readonly LoopMode[] = ['repeat', 'once', 'ping-pong'];

/** A linear change of an action's weight factor over player time, for fades. */
interface Fade {
  readonly start: number;
  readonly duration: number;
  readonly from: number;
  readonly to: number;
}

/** One clip as played by a player: its own time, loop mode, speed and weight. */
export class AnimationAction {
  /** The clip played. */
  readonly clip: AnimationClip;
  /** The player that plays it. */
  readonly player: AnimationPlayer;
  #loop: LoopMode;
  #speed: number;
  #weight: number;
  #playing = false;
  #paused = false;
  // Local time = anchorLocal + (player time − anchorPlayer) × speed while running.
  #anchorLocal = 0;
  #anchorPlayer = 0;
  #fade: Fade | undefined;

  /** Made by `AnimationPlayer.action`. */
  constructor(player: AnimationPlayer, clip: AnimationClip, options: AnimationActionOptions) {
    this.player = player;
    this.clip = clip;
    knownOptions(this.#subject(), options as Record<string, unknown>, ['loop', 'speed', 'weight']);
    this.#loop = oneOf(this.#subject(), 'loop', options.loop ?? 'repeat', LOOP_MODES);
    this.#speed = finiteNumber(this.#subject(), 'speed', options.speed ?? 1);
    this.#weight = nonNegativeNumber(this.#subject(), 'weight', options.weight ?? 1);
  }

  #subject(): string {
    return `AnimationAction "${this.clip.name}"`;
  }

  /** What happens at the end of the clip. */
  get loop(): LoopMode {
    return this.#loop;
  }

  set loop(value: LoopMode) {
    this.#loop = oneOf(this.#subject(), 'loop', value, LOOP_MODES);
  }

  /** Clip seconds per player second; changing it keeps the current clip time. */
  get speed(): number {
    return this.#speed;
  }

  set speed(value: number) {
    const speed = finiteNumber(this.#subject(), 'speed', value);
    this.#reanchor(this.#localAt(this.player.time));
    this.#speed = speed;
  }

  /** The action's own weight, before fades. */
  get weight(): number {
    return this.#weight;
  }

  set weight(value: number) {
    this.#weight = nonNegativeNumber(this.#subject(), 'weight', value);
  }

  /** Whether `play()` was called and `stop()` was not since (a paused action is playing). */
  get playing(): boolean {
    return this.#playing;
  }

  /** Whether the action's time stands still. */
  get paused(): boolean {
    return this.#paused;
  }

  /** The clip time at the player's current time, after the loop mode (in [0, duration]). */
  get time(): number {
    return this.clipTimeAt(this.player.time);
  }

  /**
   * Moves a playing action to clip time `value` at the player's current time (it goes on
   * from there); `play()` on a stopped action starts it from the start again.
   */
  set time(value: number) {
    this.#reanchor(finiteNumber(this.#subject(), 'time', value));
  }

  /** True when a `once` action has run past the end of its clip (past the start, played backwards). */
  get finished(): boolean {
    if (!this.#playing || this.#loop !== 'once') return false;
    const local = this.#localAt(this.player.time);
    return this.#speed >= 0 ? local >= this.clip.duration : local <= 0;
  }

  /**
   * Starts the action from the start of its clip (from the end when `speed` < 0), or
   * resumes it where it was paused.
   */
  play(): this {
    if (this.#paused) {
      this.#paused = false;
      this.#anchorPlayer = this.player.time;
    } else if (!this.#playing) {
      this.#playing = true;
      this.#reanchor(this.#speed < 0 ? this.clip.duration : 0);
    }
    return this;
  }

  /** Holds the action at its current time until `play()`. */
  pause(): this {
    if (this.#playing && !this.#paused) {
      this.#reanchor(this.#localAt(this.player.time));
      this.#paused = true;
    }
    return this;
  }

  /** Stops the action: it no longer contributes, and `play()` starts it from the beginning. */
  stop(): this {
    this.#playing = false;
    this.#paused = false;
    this.#fade = undefined;
    this.#reanchor(0);
    return this;
  }

  /** Raises the weight factor from 0 to 1 over `duration` player seconds, from now. */
  fadeIn(duration: number): this {
    return this.#startFade(duration, 0, 1);
  }

  /** Lowers the weight factor from its present value to 0 over `duration` player seconds. */
  fadeOut(duration: number): this {
    return this.#startFade(duration, this.#fadeFactor(this.player.time), 0);
  }

  /**
   * Cross-fade: this action fades out while `other` fades in, over `duration` player
   * seconds; `other` is started if it is not playing. Their poses blend per target
   * (lerp, nlerp for rotations) with fade factors that sum to one throughout.
   */
  crossFadeTo(other: AnimationAction, duration: number): this {
    if (!(other instanceof AnimationAction) || other.player !== this.player)
      invalid(this.#subject(), 'crossFadeTo', 'an action of the same player', other);
    this.fadeOut(duration);
    other.play().fadeIn(duration);
    return this;
  }

  /** The weight this action contributes at player time `time` (its weight times its fade); 0 when not playing. */
  effectiveWeightAt(time: number): number {
    return this.#playing ? this.#weight * this.#fadeFactor(time) : 0;
  }

  /** The clip time at player time `time`, after the loop mode. */
  clipTimeAt(time: number): number {
    const local = this.#localAt(time);
    const d = this.clip.duration;
    if (!(d > 0)) return 0;
    switch (this.#loop) {
      case 'once':
        return Math.min(d, Math.max(0, local));
      case 'repeat':
        return ((local % d) + d) % d;
      case 'ping-pong': {
        const u = ((local % (2 * d)) + 2 * d) % (2 * d);
        return u <= d ? u : 2 * d - u;
      }
    }
  }

  #localAt(time: number): number {
    if (!this.#playing) return this.#anchorLocal;
    if (this.#paused) return this.#anchorLocal;
    return this.#anchorLocal + (time - this.#anchorPlayer) * this.#speed;
  }

  #reanchor(local: number): void {
    this.#anchorLocal = local;
    this.#anchorPlayer = this.player.time;
  }

  #startFade(duration: number, from: number, to: number): this {
    const d = nonNegativeNumber(this.#subject(), 'fade duration', duration);
    this.#fade = { start: this.player.time, duration: d, from, to };
    return this;
  }

  #fadeFactor(time: number): number {
    const fade = this.#fade;
    if (!fade) return 1;
    if (time <= fade.start) return fade.from;
    if (fade.duration === 0 || time >= fade.start + fade.duration) return fade.to;
    return fade.from + ((time - fade.start) / fade.duration) * (fade.to - fade.from);
  }
}

const TRS_PATHS = ['translation', 'rotation', 'scale'] as const;

/** What the player keeps per animated Transform: its rest pose and the weighted sums of one pose. */
class TransformBinding {
  readonly rest: Record<'translation' | 'rotation' | 'scale', Float64Array>;
  readonly #sum = { translation: new Float64Array(3), rotation: new Float64Array(4), scale: new Float64Array(3) };
  readonly #weight = { translation: 0, rotation: 0, scale: 0 };
  readonly #matrix = matrix64();

  constructor(readonly target: Transform) {
    this.rest = decompose(target.matrix);
  }

  reset(): void {
    for (const path of TRS_PATHS) {
      this.#sum[path].fill(0);
      this.#weight[path] = 0;
    }
  }

  add(path: 'translation' | 'rotation' | 'scale', value: Float64Array, weight: number): void {
    const sum = this.#sum[path];
    let w = weight;
    if (path === 'rotation') {
      // q and −q are one rotation: add each on the side of the first (or of the rest) so nlerp takes the short way.
      const ref = this.#weight.rotation > 0 ? sum : this.rest.rotation;
      if (ref[0]! * value[0]! + ref[1]! * value[1]! + ref[2]! * value[2]! + ref[3]! * value[3]! < 0) w = -w;
    }
    for (let i = 0; i < sum.length; i++) sum[i] = sum[i]! + w * value[i]!;
    this.#weight[path] += weight;
  }

  write(): void {
    const t = blend(this.#sum.translation, this.#weight.translation, this.rest.translation, false);
    const r = blend(this.#sum.rotation, this.#weight.rotation, this.rest.rotation, true);
    const s = blend(this.#sum.scale, this.#weight.scale, this.rest.scale, false);
    mat4.fromRotationTranslationScale(this.#matrix, r, t, s);
    const current = this.target.matrix;
    for (let i = 0; i < 16; i++) {
      if (current[i] !== this.#matrix[i]) {
        this.target.matrix = this.#matrix;
        return;
      }
    }
  }
}

/** What the player keeps per morph-weights target: its rest weights and the weighted sum of one pose. */
class WeightsBinding {
  readonly rest: Float64Array;
  readonly #sum: Float64Array;
  #weight = 0;

  // The clip checked that the target has as many weights as its channel has components.
  constructor(readonly target: MorphWeightsTarget) {
    this.rest = Float64Array.from(target.morphWeights);
    this.#sum = new Float64Array(this.rest.length);
  }

  reset(): void {
    this.#sum.fill(0);
    this.#weight = 0;
  }

  add(value: Float64Array, weight: number): void {
    for (let i = 0; i < this.#sum.length; i++) this.#sum[i] = this.#sum[i]! + weight * value[i]!;
    this.#weight += weight;
  }

  write(): void {
    const next = blend(this.#sum, this.#weight, this.rest, false);
    const current = this.target.morphWeights;
    let same = current.length === next.length;
    for (let i = 0; same && i < next.length; i++) same = current[i] === next[i];
    if (!same) this.target.morphWeights = Array.from(next);
  }
}

/** What the player keeps per animated value: its rest value, the weighted sum of one pose and the value last written. */
class ValueBinding {
  readonly rest: Float64Array;
  readonly #sum: Float64Array;
  readonly #written: Float64Array;
  #weight = 0;

  constructor(readonly target: AnimatedValue) {
    this.rest = Float64Array.from(target.read());
    this.#sum = new Float64Array(this.rest.length);
    this.#written = Float64Array.from(this.rest);
  }

  reset(): void {
    this.#sum.fill(0);
    this.#weight = 0;
  }

  add(value: Float64Array, weight: number): void {
    for (let i = 0; i < this.#sum.length; i++) this.#sum[i] = this.#sum[i]! + weight * value[i]!;
    this.#weight += weight;
  }

  // Compared with what was written, not with read(): an owner may store the value converted (sRGB, clamped).
  write(): void {
    const next = blend(this.#sum, this.#weight, this.rest, false);
    let same = true;
    for (let i = 0; same && i < next.length; i++) same = this.#written[i] === next[i];
    if (same) return;
    this.#written.set(next);
    this.target.write(next);
  }
}

/**
 * The blend of the weighted sum over the rest value: the weighted mean when the weights
 * reach 1, else the rest pose fills the missing share. In place; rotations normalised (nlerp).
 */
function blend(sum: Float64Array, weight: number, rest: Float64Array, rotation: boolean): Float64Array {
  if (weight === 0) {
    sum.set(rest);
    return sum;
  }
  if (weight >= 1) {
    if (weight !== 1) for (let i = 0; i < sum.length; i++) sum[i] = sum[i]! / weight;
  } else {
    let w = 1 - weight;
    if (rotation && sum[0]! * rest[0]! + sum[1]! * rest[1]! + sum[2]! * rest[2]! + sum[3]! * rest[3]! < 0) w = -w;
    for (let i = 0; i < sum.length; i++) sum[i] = sum[i]! + w * rest[i]!;
  }
  return rotation ? normalize(sum) : sum;
}

/** Translation, rotation and scale of a T·R·S matrix; a mirroring matrix gets a negative x scale. */
function decompose(matrix: ArrayLike<number>): Record<'translation' | 'rotation' | 'scale', Float64Array> {
  const m = Float64Array.from(matrix);
  const translation = new Float64Array(3);
  const rotation = new Float64Array(4);
  const scale = new Float64Array(3);
  mat4.getTranslation(translation, m);
  const mirrored = mat4.determinant(m) < 0;
  if (mirrored) for (let i = 0; i < 3; i++) m[i] = -m[i]!;
  mat4.getScaling(scale, m);
  mat4.getRotation(rotation, m);
  if (mirrored) scale[0] = -scale[0]!;
  return { translation, rotation: normalize(rotation), scale };
}

/**
 * Plays clips on the scene. Make actions with `action(clip)`, start them with `play()`,
 * then move time with `update(dt)` each frame or set `time` directly; the scene is
 * posed at once. A target animated by a player belongs to it: when no action drives
 * one of its properties, the player puts that property back to the rest pose (the
 * target's value when its first action was made).
 */
export class AnimationPlayer {
  #time = 0;
  readonly #actions: AnimationAction[] = [];
  readonly #transforms = new Map<Transform, TransformBinding>();
  readonly #weights = new Map<MorphWeightsTarget, WeightsBinding>();
  readonly #values = new Map<AnimatedValue, ValueBinding>();
  // One scratch array per component count, reused by every sample of every pose.
  readonly #scratch = new Map<number, Float64Array>();

  /** The action that plays `clip` on this player (made on first request, with `options`). */
  action(clip: AnimationClip, options: AnimationActionOptions = {}): AnimationAction {
    const existing = this.#actions.find((a) => a.clip === clip);
    if (existing) return existing;
    const action = new AnimationAction(this, clip, options);
    for (const channel of clip.channels) this.#bind(channel);
    this.#actions.push(action);
    return action;
  }

  /** Every action made, in the order made. */
  get actions(): readonly AnimationAction[] {
    return this.#actions;
  }

  /** The player's clock in seconds. Setting it poses the scene at that time. */
  get time(): number {
    return this.#time;
  }

  set time(value: number) {
    this.#time = finiteNumber('AnimationPlayer', 'time', value);
    this.#pose(this.#time);
  }

  /** Advances the clock by `dt` seconds (negative goes back) and poses the scene. */
  update(dt: number): void {
    this.time = this.#time + finiteNumber('AnimationPlayer', 'dt', dt);
  }

  /**
   * Poses the scene as it stands at player time `time`, leaving the clock as it is
   * (for previews and sub-frames). The next `update` or `time` poses it at the clock again.
   */
  poseAt(time: number): void {
    this.#pose(finiteNumber('AnimationPlayer', 'poseAt time', time));
  }

  /**
   * The `at` callback for `MotionBlur`: sub-frame time t (a fraction of the frame)
   * poses the scene at `time + t × frameDuration`, so the blur shows the motion of the
   * `frameDuration` seconds after the present frame; `at(0)` puts it back.
   */
  motionBlurPose(frameDuration: number): PoseAtTime {
    const d = nonNegativeNumber('AnimationPlayer', 'frameDuration', frameDuration);
    return (t: number) => this.#pose(this.#time + t * d);
  }

  /** Stops every action; the next pose puts their targets back to rest. */
  stopAll(): void {
    for (const action of this.#actions) action.stop();
  }

  #bind(channel: ClipChannel): void {
    if (channel.path === 'weights') {
      const target = channel.target as MorphWeightsTarget;
      if (!this.#weights.has(target)) this.#weights.set(target, new WeightsBinding(target));
    } else if (channel.path === 'value') {
      const target = channel.target as AnimatedValue;
      if (!this.#values.has(target)) this.#values.set(target, new ValueBinding(target));
    } else {
      const target = channel.target as Transform;
      if (!this.#transforms.has(target)) this.#transforms.set(target, new TransformBinding(target));
    }
  }

  #pose(time: number): void {
    for (const b of this.#transforms.values()) b.reset();
    for (const b of this.#weights.values()) b.reset();
    for (const b of this.#values.values()) b.reset();
    for (const action of this.#actions) {
      const weight = action.effectiveWeightAt(time);
      if (!(weight > 0)) continue;
      const t = action.clipTimeAt(time);
      for (const channel of action.clip.channels) {
        const n = channel.sampler.components;
        let out = this.#scratch.get(n);
        if (!out) this.#scratch.set(n, (out = new Float64Array(n)));
        channel.sampler.sample(t, out);
        if (channel.path === 'weights') this.#weights.get(channel.target as MorphWeightsTarget)!.add(out, weight);
        else if (channel.path === 'value') this.#values.get(channel.target as AnimatedValue)!.add(out, weight);
        else this.#transforms.get(channel.target as Transform)!.add(channel.path, out, weight);
      }
    }
    for (const b of this.#transforms.values()) b.write();
    for (const b of this.#weights.values()) b.write();
    for (const b of this.#values.values()) b.write();
  }
}
