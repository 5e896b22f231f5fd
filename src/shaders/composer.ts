/**
 * Assembles GLSL ES 3.00 programs from feature chunks (DESIGN §2, shader composition).
 * A program is identified by its feature key, so a scene compiles only the feature
 * combinations it uses, each once.
 */

/** One stage's ingredients: `#define`s, then chunks in order. */
export interface StageSource {
  defines?: Record<string, string | number | boolean>;
  chunks: readonly string[];
}

/** A composed program: both stages and the key it is cached under. */
export interface ComposedProgram {
  readonly key: string;
  readonly vertex: string;
  readonly fragment: string;
}

function stage(source: StageSource, precision: string): string {
  const lines = ['#version 300 es', precision];
  for (const [name, value] of Object.entries(source.defines ?? {})) {
    if (value === false) continue;
    lines.push(value === true ? `#define ${name}` : `#define ${name} ${value}`);
  }
  return `${lines.join('\n')}\n${source.chunks.join('\n')}`;
}

/** Joins defines and chunks into a program; `key` must determine the sources exactly. */
export function composeProgram(key: string, vertex: StageSource, fragment: StageSource): ComposedProgram {
  return {
    key,
    vertex: stage(vertex, 'precision highp float;'),
    fragment: stage(fragment, 'precision highp float;\nprecision highp int;\nprecision highp sampler2DShadow;'),
  };
}
