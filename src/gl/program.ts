import { GLError, ShaderCompileError } from './errors.js';
import { GpuResource, type ResourceOwner } from './resources.js';
import { nativeObject } from './transform-feedback.js';

/** Vertex attribute locations shared by every program, so one VAO serves all passes. */
export const AttributeLocation = {
  /** `aPosition`, the one stream depth passes send. */
  position: 0,
  /** `aNormal`. */
  normal: 1,
  /** `aUv`. */
  uv: 2,
  /** `aTangent` (bump mapping). */
  tangent: 3,
  /** Linear RGBA vertex colours (glTF COLOR_0): above the instancing locations 4–10 and the skin's 11–14. */
  vertexColor: 15,
} as const;

/** A uniform value: a number, a boolean, or a flat array of numbers (vectors, matrices, arrays). */
export type UniformValue = number | boolean | ArrayLike<number>;

/** One active uniform of one program, found once by name: {@link GpuProgram.uniform}. */
export interface UniformSlot {
  /** The uniform's name (without `[0]`). */
  readonly name: string;
}

interface UniformInfo extends UniformSlot {
  location: WebGLUniformLocation;
  type: GLenum;
  size: number;
  /** The value last sent; a program keeps its uniforms, so an equal value is not sent again. */
  last?: Float64Array;
  /** The value converted for the GL call, kept so that a steady frame allocates nothing. */
  scratch?: Float32Array | Int32Array | Uint32Array;
  /** The record of {@link GpuProgram.setGroup} that set this uniform last, if that is how it was set. */
  group?: object;
  /** The array of {@link GpuProgram.setUnchangingAt} that set this uniform last, if that is how it was set. */
  unchanging?: ArrayLike<number>;
  /** Set by {@link GpuProgram.sendAt}, which sends without keeping `last`: the next value is sent whatever it is. */
  stale?: boolean;
}

/** How many records of `setGroup` a program remembers as standing. */
const STANDING_GROUPS = 4;

/** A linked GLSL ES 3.00 program with its active uniforms looked up once. */
export class GpuProgram extends GpuResource {
  /** The linked GL program. */
  readonly handle: WebGLProgram;
  private readonly uniforms = new Map<string, UniformInfo>();
  private readonly textureUnits = new Map<string, number>();
  /** The last records of {@link setGroup} whose uniforms all still hold their values (a few: a light set or two). */
  private readonly standing: object[] = [];
  /** The record {@link setGroup} is setting, while it does. */
  private applying: object | undefined;

  constructor(
    owner: ResourceOwner,
    /** The vertex shader's GLSL. */
    readonly vertexSource: string,
    /** The fragment shader's GLSL. */
    readonly fragmentSource: string,
    label = 'program',
    /**
     * Whether `use()` skips the GL call when this program is the one bound last (see
     * `ResourceOwner.boundProgram`). Programs used by code that restores the bound
     * program behind their back (the CSG library's state snapshot) leave it false.
     */
    private readonly cachedBinding = false,
    /** Vertex outputs captured by transform feedback, interleaved in this order into one buffer. */
    feedbackVaryings: readonly string[] = [],
  ) {
    super(owner, 'program', label);
    const { gl } = owner;
    const shaders: WebGLShader[] = [];
    let program: WebGLProgram | null = null;
    try {
      shaders.push(compile(gl, gl.VERTEX_SHADER, vertexSource, label));
      shaders.push(compile(gl, gl.FRAGMENT_SHADER, fragmentSource, label));
      program = gl.createProgram();
      if (!program) throw new GLError(`could not create program "${label}"`);
      for (const shader of shaders) gl.attachShader(program, shader);
      for (const [name, location] of Object.entries(AttributeLocation)) gl.bindAttribLocation(program, location, name);
      if (feedbackVaryings.length > 0)
        gl.transformFeedbackVaryings(nativeObject(program), [...feedbackVaryings], gl.INTERLEAVED_ATTRIBS);
      gl.linkProgram(program);
      if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
        const log = gl.getProgramInfoLog(program) ?? '';
        throw new ShaderCompileError(`program "${label}" failed to link: ${log.trim()}`, log, '');
      }
    } catch (error) {
      if (program) gl.deleteProgram(program);
      this.abandon();
      throw error;
    } finally {
      // Linked programs keep their code; the shader objects are not needed either way.
      for (const shader of shaders) gl.deleteShader(shader);
    }
    this.handle = program;
    const count = Number(gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS));
    let unit = 0;
    for (let i = 0; i < count; i++) {
      const info = gl.getActiveUniform(program, i);
      if (!info) continue;
      const name = info.name.endsWith('[0]') ? info.name.slice(0, -3) : info.name;
      const location = gl.getUniformLocation(program, info.name);
      if (!location) continue;
      this.uniforms.set(name, { name, location, type: info.type, size: info.size });
      if (isSampler(gl, info.type)) this.textureUnits.set(name, unit++);
    }
    gl.useProgram(program);
    for (const [name, u] of this.textureUnits) gl.uniform1i(this.uniforms.get(name)!.location, u);
    gl.useProgram(null);
    owner.boundProgram = null;
  }

  /** Whether the program uses a uniform (the compiler drops unused ones). */
  has(name: string): boolean {
    return this.uniforms.has(name);
  }

  /**
   * The uniform `name` as a slot to set without looking it up again (per-draw uniforms
   * of a shader that keeps the slots per program), or undefined where the program does
   * not use it.
   */
  uniform(name: string): UniformSlot | undefined {
    return this.uniforms.get(name);
  }

  /** Binds the program; nothing is sent when it is the one this class bound last. */
  use(): void {
    this.assertAlive();
    const { owner } = this;
    if (this.cachedBinding && owner.boundProgram === this.handle) return;
    owner.gl.useProgram(this.handle);
    owner.boundProgram = this.cachedBinding ? this.handle : undefined;
  }

  /**
   * Sets uniforms by name; the GL call is chosen from the uniform's declared type.
   * Names the program does not use are ignored (the compiler may have dropped them).
   */
  set(values: Record<string, UniformValue>): void {
    for (const name in values) this.setOne(name, values[name]!);
  }

  /**
   * Sets `values` as `set` does, but when this same record was the last to set its
   * uniforms here (none was set otherwise since), nothing is compared or sent: one
   * check instead of one per uniform, for a block that many draws share (a light set).
   * The record must not change after the call; it stands for its values.
   */
  setGroup(values: Record<string, UniformValue>): void {
    const standing = this.standing;
    for (let i = 0; i < standing.length; i++) if (standing[i] === values) return;
    this.applying = values;
    try {
      for (const name in values) this.setOne(name, values[name]!);
    } finally {
      this.applying = undefined;
    }
    // Forgetting a record only costs setting it once more.
    if (standing.length >= STANDING_GROUPS) standing.shift();
    standing.push(values);
  }

  /**
   * Sets the uniform of `slot` (one of this program's) as `setOne` does, from an array
   * that is never written after it is made (a placement's rounded matrix, a view's
   * projection, a material's linear colour): when the same array set it last, nothing
   * is compared or sent.
   */
  setUnchangingAt(slot: UniformSlot | undefined, value: ArrayLike<number>): void {
    const u = slot as UniformInfo | undefined;
    if (!u || (u.unchanging === value && u.group === this.applying)) return;
    this.update(u, u.name, value);
    u.unchanging = value;
  }

  /**
   * Sends `value` to the uniform of `slot` (one of this program's) without comparing it
   * first, for a caller that knows the value differs from what the uniform holds (a
   * recorded draw list, which compared its draws when it was recorded). `value` must
   * never be written afterwards, as for `setUnchangingAt`.
   */
  sendAt(slot: UniformSlot, value: Float32Array): void {
    const u = slot as UniformInfo;
    if (u.group) {
      this.forget(u.group);
      u.group = undefined;
    }
    u.unchanging = value;
    u.stale = true;
    send(this.owner.gl, u, value, u.name, this.label);
  }

  /** `setOne` by slot: `slot` must be one of this program's. */
  setAt(slot: UniformSlot | undefined, value: UniformValue): void {
    if (slot) this.update(slot as UniformInfo, slot.name, value);
  }

  /** Sets one uniform by name, as `set` does, without a record to allocate per draw. */
  setOne(name: string, value: UniformValue): void {
    const u = this.uniforms.get(name);
    if (u) this.update(u, name, value);
  }

  private update(u: UniformInfo, name: string, value: UniformValue): void {
    u.unchanging = undefined;
    if (u.group !== this.applying) {
      // Another value source takes this uniform: the record that set it no longer stands.
      if (u.group) this.forget(u.group);
      u.group = this.applying;
    }
    if (typeof value === 'number' || typeof value === 'boolean') {
      const x = typeof value === 'number' ? value : value ? 1 : 0;
      if (!u.stale && u.last?.length === 1 && u.last[0] === x) return;
      if (u.last?.length !== 1) u.last = new Float64Array(1);
      u.last[0] = x;
      u.stale = false;
      setUniform(this.owner.gl, u, u.last, name, this.label);
      return;
    }
    if (!u.stale && u.last && sameValues(u.last, value)) return;
    if (u.last?.length !== value.length) u.last = new Float64Array(value.length);
    for (let i = 0; i < value.length; i++) u.last[i] = value[i]!;
    u.stale = false;
    setUniform(this.owner.gl, u, value, name, this.label);
  }

  private forget(group: object): void {
    const i = this.standing.indexOf(group);
    if (i >= 0) this.standing.splice(i, 1);
  }

  /** Binds a texture to the sampler uniform `name`. */
  setTexture(name: string, texture: WebGLTexture, target: GLenum = this.owner.gl.TEXTURE_2D): void {
    const unit = this.textureUnits.get(name);
    if (unit === undefined) return;
    const { gl } = this.owner;
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(target, texture);
  }

  protected release(gl: WebGL2RenderingContext): void {
    if (this.owner.boundProgram === this.handle) this.owner.boundProgram = undefined;
    gl.deleteProgram(this.handle);
  }
}

function isSampler(gl: WebGL2RenderingContext, type: GLenum): boolean {
  return (
    type === gl.SAMPLER_2D ||
    type === gl.SAMPLER_CUBE ||
    type === gl.SAMPLER_2D_SHADOW ||
    type === gl.SAMPLER_3D ||
    type === gl.SAMPLER_2D_ARRAY ||
    type === gl.SAMPLER_CUBE_SHADOW ||
    type === gl.INT_SAMPLER_2D ||
    type === gl.UNSIGNED_INT_SAMPLER_2D
  );
}

function sameValues(a: Float64Array, b: ArrayLike<number>): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

function setUniform(
  gl: WebGL2RenderingContext,
  u: UniformInfo,
  v: ArrayLike<number>,
  name: string,
  label: string,
): void {
  const isInteger = u.type === gl.INT || u.type === gl.BOOL || u.type === gl.INT_VEC2;
  const make = u.type === gl.UNSIGNED_INT ? Uint32Array : isInteger ? Int32Array : Float32Array;
  if (!(u.scratch instanceof make) || u.scratch.length !== v.length) u.scratch = new make(v.length);
  const f = u.scratch;
  for (let i = 0; i < v.length; i++) f[i] = v[i]!;
  send(gl, u, f, name, label);
}

/** The GL call of `u`'s type with `f`, already of the type's array kind. */
function send(
  gl: WebGL2RenderingContext,
  u: UniformInfo,
  f: Float32Array | Int32Array | Uint32Array,
  name: string,
  label: string,
): void {
  switch (u.type) {
    case gl.FLOAT:
      gl.uniform1fv(u.location, f as Float32Array);
      break;
    case gl.FLOAT_VEC2:
      gl.uniform2fv(u.location, f as Float32Array);
      break;
    case gl.FLOAT_VEC3:
      gl.uniform3fv(u.location, f as Float32Array);
      break;
    case gl.FLOAT_VEC4:
      gl.uniform4fv(u.location, f as Float32Array);
      break;
    case gl.FLOAT_MAT3:
      gl.uniformMatrix3fv(u.location, false, f as Float32Array);
      break;
    case gl.FLOAT_MAT4:
      gl.uniformMatrix4fv(u.location, false, f as Float32Array);
      break;
    case gl.INT:
    case gl.BOOL:
      gl.uniform1iv(u.location, f as Int32Array);
      break;
    case gl.INT_VEC2:
      gl.uniform2iv(u.location, f as Int32Array);
      break;
    case gl.UNSIGNED_INT:
      gl.uniform1uiv(u.location, f as Uint32Array);
      break;
    default:
      throw new GLError(
        `program "${label}": uniform "${name}" has a type (0x${u.type.toString(16)}) that set() does not handle; bind samplers with setTexture()`,
      );
  }
}

function compile(gl: WebGL2RenderingContext, stage: GLenum, source: string, label: string): WebGLShader {
  const shader = gl.createShader(stage);
  if (!shader) throw new GLError(`could not create shader for program "${label}"`);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (gl.getShaderParameter(shader, gl.COMPILE_STATUS)) return shader;
  const log = gl.getShaderInfoLog(shader) ?? '';
  gl.deleteShader(shader);
  const stageName = stage === gl.VERTEX_SHADER ? 'vertex' : 'fragment';
  throw new ShaderCompileError(
    `${stageName} shader of program "${label}" failed to compile:\n${annotate(log, source)}`,
    log,
    source,
  );
}

/** Quotes each line the log names, with two lines of context, numbered as the driver counts. */
export function annotate(log: string, source: string): string {
  const lines = source.split('\n');
  const named = new Set<number>();
  for (const m of log.matchAll(/(?:ERROR|WARNING):\s*\d+:(\d+)/g)) named.add(Number(m[1]));
  const out: string[] = [log.trim()];
  for (const n of [...named].sort((a, b) => a - b)) {
    out.push(`--- line ${n} ---`);
    for (let i = Math.max(1, n - 2); i <= Math.min(lines.length, n + 2); i++) {
      out.push(`${i === n ? '>' : ' '}${String(i).padStart(5)} | ${lines[i - 1]}`);
    }
  }
  return out.join('\n');
}
