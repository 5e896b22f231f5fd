/**
 * Assembles GLSL ES 3.00 programs from named feature chunks (shader
 * composition). A program is identified by its feature key, so a
 * scene compiles only the feature combinations it uses, each once, and a compile
 * error can say which chunk, and which line of it, is at fault.
 */

/** A piece of GLSL with a name for error messages. */
export interface ShaderChunk {
  /** Names the chunk in compile errors. */
  readonly name: string;
  /** Its GLSL. */
  readonly source: string;
}

/** One stage's ingredients: `#define`s, then chunks in order. */
export interface StageSource {
  /** `#define`s put before the chunks; `false` leaves one out, `true` defines it empty. */
  defines?: Record<string, string | number | boolean>;
  /** The chunks in order; a plain string is an unnamed chunk. */
  chunks: readonly (ShaderChunk | string)[];
}

/** Where a chunk's lines are in a composed stage (1-based, as drivers count). */
export interface ChunkLines {
  /** The chunk's name. */
  readonly name: string;
  /** Its first line in the stage's source (1-based). */
  readonly firstLine: number;
  /** Its number of lines. */
  readonly lineCount: number;
}

/** A composed program: both stages, the key it is cached under, and the chunk layout. */
export interface ComposedProgram {
  /** The cache key it was composed for. */
  readonly key: string;
  /** The vertex stage's complete source. */
  readonly vertex: string;
  /** The fragment stage's complete source. */
  readonly fragment: string;
  /** Where each chunk sits in the vertex source. */
  readonly vertexChunks: readonly ChunkLines[];
  /** Where each chunk sits in the fragment source. */
  readonly fragmentChunks: readonly ChunkLines[];
}

function stage(source: StageSource, precision: string): { text: string; chunks: ChunkLines[] } {
  const lines = ['#version 300 es', ...precision.split('\n')];
  for (const [name, value] of Object.entries(source.defines ?? {})) {
    if (value === false) continue;
    lines.push(value === true ? `#define ${name}` : `#define ${name} ${value}`);
  }
  const chunks: ChunkLines[] = [];
  for (const [i, entry] of source.chunks.entries()) {
    const chunk = typeof entry === 'string' ? { name: `#${i + 1}`, source: entry } : entry;
    const chunkLines = chunk.source.split('\n');
    chunks.push({ name: chunk.name, firstLine: lines.length + 1, lineCount: chunkLines.length });
    lines.push(...chunkLines);
  }
  return { text: lines.join('\n'), chunks };
}

/** Joins defines and chunks into a program; `key` must determine the sources exactly. */
export function composeProgram(key: string, vertex: StageSource, fragment: StageSource): ComposedProgram {
  const v = stage(vertex, 'precision highp float;');
  const f = stage(fragment, 'precision highp float;\nprecision highp int;\nprecision highp sampler2DShadow;');
  return { key, vertex: v.text, fragment: f.text, vertexChunks: v.chunks, fragmentChunks: f.chunks };
}

/** Names the chunk a composed line belongs to, e.g. `chunk "blinn-phong" line 12`. */
export function chunkOfLine(chunks: readonly ChunkLines[], line: number): string {
  const chunk = chunks.find((c) => line >= c.firstLine && line < c.firstLine + c.lineCount);
  return chunk
    ? `chunk "${chunk.name}" line ${line - chunk.firstLine + 1}`
    : 'the generated header (version, precision, defines)';
}
