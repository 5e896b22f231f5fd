import type { GLDevice } from '../gl/device.js';
import { ShaderCompileError } from '../gl/errors.js';
import { GpuProgram } from '../gl/program.js';
import { chunkOfLine, type ComposedProgram } from './composer.js';

/**
 * Compiled programs of one device by feature key. A program is composed only on a
 * cache miss (composing builds the whole GLSL text), and compiled again after a
 * context restore.
 */
export class ProgramCache {
  private readonly programs = new Map<string, GpuProgram>();

  constructor(private readonly device: GLDevice) {}

  /** Number of programs compiled and alive on the current context. */
  get size(): number {
    let n = 0;
    for (const p of this.programs.values()) if (p.alive) n++;
    return n;
  }

  /** The program for `key`, composing and compiling it the first time. */
  get(key: string, compose: () => ComposedProgram): GpuProgram {
    const cached = this.programs.get(key);
    if (cached?.alive) return cached;
    const composed = compose();
    const program = compileComposed(this.device, composed);
    this.programs.set(key, program);
    return program;
  }

  /** Frees every program. */
  dispose(): void {
    for (const p of this.programs.values()) p.dispose();
    this.programs.clear();
  }
}

/** Compiles a composed program; a compile error names the chunk of each offending line. */
export function compileComposed(device: GLDevice, composed: ComposedProgram): GpuProgram {
  try {
    return new GpuProgram(device, composed.vertex, composed.fragment, composed.key, true);
  } catch (error) {
    if (!(error instanceof ShaderCompileError) || !error.source) throw error;
    const chunks = error.source === composed.vertex ? composed.vertexChunks : composed.fragmentChunks;
    const lines = [...new Set([...error.infoLog.matchAll(/(?:ERROR|WARNING):\s*\d+:(\d+)/g)].map((m) => Number(m[1])))];
    const where = lines.map((n) => `line ${n} is ${chunkOfLine(chunks, n)}`).join('; ');
    throw new ShaderCompileError(`${error.message}${where ? `\n(${where})` : ''}`, error.infoLog, error.source);
  }
}
