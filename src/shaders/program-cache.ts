import type { GLDevice } from '../gl/device.js';
import { GpuProgram } from '../gl/program.js';
import type { ComposedProgram } from './composer.js';

/** Compiled programs of one device by feature key; recompiled after a context restore. */
export class ProgramCache {
  private readonly programs = new Map<string, GpuProgram>();

  constructor(private readonly device: GLDevice) {}

  /** Number of compiled programs. */
  get size(): number {
    return this.programs.size;
  }

  /** The program for `composed.key`, compiling it the first time. */
  get(composed: ComposedProgram): GpuProgram {
    const cached = this.programs.get(composed.key);
    if (cached?.alive) return cached;
    const program = new GpuProgram(this.device, composed.vertex, composed.fragment, composed.key);
    this.programs.set(composed.key, program);
    return program;
  }

  /** Frees every program. */
  dispose(): void {
    for (const p of this.programs.values()) p.dispose();
    this.programs.clear();
  }
}
