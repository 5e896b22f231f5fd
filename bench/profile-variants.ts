/**
 * The A/B profile of effectgraph's frame (`--profile`), shared by the Node and the
 * browser side: the raw loop (bench/raw-scene.ts) with each suspect of effectgraph's
 * frame switched on alone, and effectgraph itself, timed interleaved on one scene.
 * A suspect's cost is its variant's median minus the bare loop's. Each frame is split
 * into the CPU time of issuing it (until the last GL call returns) and the whole
 * frame (until a 1-pixel readback returns).
 */
import { Renderer } from '../src/index.js';
import type { GLDevice } from '../src/extend.js';
import { composeStandardProgram, type StandardFeatures } from '../src/shaders/standard-program.js';
import { rawFrame, type RawSuspects } from './raw-scene.js';
import { benchScene, effectgraphScene } from './scenes.js';

/** One variant of the profile. */
export interface ProfileVariant {
  readonly name: string;
  /** What it adds to the bare loop. */
  readonly adds: string;
  /** The raw loop's suspects, or null for effectgraph itself. */
  readonly suspects: RawSuspects | null;
}

/** The standard program's features for the bench scenes' draws into the canvas. */
function benchFeatures(inverseSquareFalloff: boolean): StandardFeatures {
  return {
    directionalLights: 1,
    pointLights: 2,
    spotLights: 0,
    diffuseMap: false,
    doubleSided: false,
    output: 'srgb',
    fragmentDepth: 'none',
    opaque: true,
    normals: true,
    lighting: 'blinn-phong',
    shadowMap: 'none',
    shadowTapsPerSide: 1,
    reflection: 'none',
    normalMap: false,
    clipFromObject: false,
    shadowedLights: [],
    inverseSquareFalloff,
  };
}

/**
 * The standard program of the bench scenes with textual edits, each of which must match:
 * one difference from the raw loop's program removed at a time, to price it alone.
 */
function editedStandardProgram(
  edits: readonly { readonly stage: 'vertex' | 'fragment'; readonly from: string; readonly to: string }[],
): { vertex: string; fragment: string } {
  const program = composeStandardProgram(benchFeatures(true));
  const sources = { vertex: program.vertex, fragment: program.fragment };
  for (const e of edits) {
    if (!sources[e.stage].includes(e.from)) throw new Error(`profile: the standard program has no "${e.from}"`);
    sources[e.stage] = sources[e.stage].replace(e.from, e.to);
  }
  return sources;
}

const withoutInvariant = { stage: 'vertex', from: 'invariant gl_Position;', to: '' } as const;
// The select on a uniform the program had before the projection was compiled in.
const orthographicSelect = {
  stage: 'fragment',
  from: 'vec3 v = toViewer(p);',
  to: 'vec3 v = uOrthographic ? vec3(0.0, 0.0, 1.0) : normalize(-p);',
} as const;
const orthographicUniform = {
  stage: 'fragment',
  from: 'vec3 shadeBlinnPhong(',
  to: 'uniform bool uOrthographic;\nvec3 shadeBlinnPhong(',
} as const;
const withoutEmissive = {
  stage: 'fragment',
  from: 'uEmissive + uAmbient * diffuse',
  to: 'uAmbient * diffuse',
} as const;
// The light loops the standard program had before its calls were unrolled per light.
const lightLoops = [
  {
    stage: 'fragment',
    from: 'color += directionalTerm(LIGHT_NORMAL(uDirectionalNormal[0], n), v, uDirectionalDirection[0], uDirectionalColor[0], diffuse);',
    to: `for (int i = 0; i < NUM_DIRECTIONAL_LIGHTS; i++) {
    color += directionalTerm(LIGHT_NORMAL(uDirectionalNormal[i], n), v, uDirectionalDirection[i], uDirectionalColor[i], diffuse);
  }`,
  },
  {
    stage: 'fragment',
    from: `color += pointTerm(p, LIGHT_NORMAL(uPointNormal[0], n), v, uPointPosition[0], uPointColor[0], uPointFalloff[0], diffuse);
  color += pointTerm(p, LIGHT_NORMAL(uPointNormal[1], n), v, uPointPosition[1], uPointColor[1], uPointFalloff[1], diffuse);`,
    to: `for (int i = 0; i < NUM_POINT_LIGHTS; i++) {
    color += pointTerm(p, LIGHT_NORMAL(uPointNormal[i], n), v, uPointPosition[i], uPointColor[i], uPointFalloff[i], diffuse);
  }`,
  },
] as const;

/** The variants, bare loop first. */
export const profileVariants: readonly ProfileVariant[] = [
  { name: 'raw', adds: 'nothing: the bare loop', suspects: {} },
  {
    name: 'raw + frame target (depth24-stencil8)',
    adds: 'an sRGB colour texture with 24-bit depth and stencil, and its full-screen copy to the canvas',
    suspects: { frameTarget: 'depth24-stencil8' },
  },
  {
    name: 'raw + frame target (depth32f-stencil8)',
    adds: "the same with effectgraph's 32-bit float depth and stencil",
    suspects: { frameTarget: 'depth32f-stencil8' },
  },
  { name: 'raw + stencil clear', adds: 'the stencil cleared with colour and depth', suspects: { stencilClear: true } },
  {
    name: 'raw + tangent stream',
    adds: 'a fourth vertex stream (tangents) enabled that the program does not read',
    suspects: { tangents: true },
  },
  {
    name: 'raw + fragment depth',
    adds: 'gl_FragDepth written by the fragment shader (no early depth rejection)',
    suspects: { fragmentDepth: true },
  },
  {
    name: 'raw + per-draw state',
    adds: 'face culling enabled before and disabled after every draw, and the VAO unbound, as the state push/pop does',
    suspects: { perDrawState: true },
  },
  {
    name: 'raw + all of the above',
    adds: 'every suspect at once, with the 32-bit float depth target',
    suspects: {
      frameTarget: 'depth32f-stencil8',
      stencilClear: true,
      tangents: true,
      fragmentDepth: true,
      perDrawState: true,
    },
  },
  {
    name: 'raw + invariant position',
    adds: '`invariant gl_Position` in the vertex shader',
    suspects: { invariantPosition: true },
  },
  {
    name: 'raw + uniform branches',
    adds: "the standard program's uniform-driven fragment work (orthographic viewer, emissive, alpha, range window and decay per point light)",
    suspects: { uniformBranches: true },
  },
  {
    name: 'raw + standard program, falloff by uniforms',
    adds: "effectgraph's composed program with each point light's range window and decay read from uniforms, as before the fourth pass",
    suspects: { standardProgram: composeStandardProgram(benchFeatures(false)) },
  },
  {
    name: 'raw + standard program',
    adds: "effectgraph's own composed program for these draws (sRGB into the canvas, no fragment depth, 1/d² falloff compiled in, one call per light)",
    suspects: { standardProgram: composeStandardProgram(benchFeatures(true)) },
  },
  {
    name: 'standard program − invariant',
    adds: "effectgraph's program without `invariant gl_Position`",
    suspects: { standardProgram: editedStandardProgram([withoutInvariant]) },
  },
  {
    name: 'standard program, orthographic select',
    adds: "effectgraph's program choosing the view direction by a uniform, as before the fifth pass",
    suspects: { standardProgram: editedStandardProgram([orthographicUniform, orthographicSelect]) },
  },
  {
    name: 'standard program − emissive',
    adds: "effectgraph's program without the emitted light's term",
    suspects: { standardProgram: editedStandardProgram([withoutEmissive]) },
  },
  {
    name: 'standard program, light loops',
    adds: "effectgraph's program with its lights shaded in loops over the uniform arrays, as before the fifth pass",
    suspects: { standardProgram: editedStandardProgram([...lightLoops]) },
  },
  {
    name: 'standard program, as before the fifth pass',
    adds: "effectgraph's program with its light loops and the orthographic select",
    suspects: { standardProgram: editedStandardProgram([...lightLoops, orthographicUniform, orthographicSelect]) },
  },
  {
    name: 'standard program − invariant and emissive',
    adds: "effectgraph's program without `invariant gl_Position` and the emitted light's term",
    suspects: { standardProgram: editedStandardProgram([withoutInvariant, withoutEmissive]) },
  },
  {
    name: 'raw, canvas without stencil',
    adds: "nothing but the canvas: depth without stencil, as three.js's (the bare loop's canvas has stencil, as effectgraph's)",
    suspects: { canvasWithoutStencil: true },
  },
  { name: 'effectgraph', adds: 'the library', suspects: null },
];

/** What the profile is asked to time. */
export interface ProfileRequest {
  readonly scene: string;
  readonly width: number;
  readonly height: number;
  readonly warmup: number;
  readonly rounds: number;
  readonly framesPerRound: number;
  /** Names of the variants to time (of `profileVariants`). */
  readonly variants: readonly string[];
}

/** Frame and CPU times of one variant, ms, and its last image (base64 RGBA8 on the wire). */
export interface ProfileTiming {
  readonly variant: string;
  readonly frame: readonly number[];
  readonly cpu: readonly number[];
  readonly image: string;
}

interface Runner {
  issue(): void;
  wait(): void;
  image(): Uint8Array;
  dispose(): void;
}

/**
 * Times the requested variants interleaved (each round starting one variant later):
 * raw variants on `raw` (a context with depth and stencil that nothing else uses),
 * effectgraph on `device`.
 */
export function timeProfile(
  raw: WebGL2RenderingContext,
  device: GLDevice,
  request: ProfileRequest,
  toBase64: (bytes: Uint8Array) => string,
  rawWithoutStencil?: WebGL2RenderingContext,
): ProfileTiming[] {
  const spec = benchScene(request.scene);
  const pixel = new Uint8Array(4);
  const runners = new Map<string, Runner>();
  try {
    for (const v of profileVariants.filter((p) => request.variants.includes(p.name))) {
      if (v.suspects) {
        // Without a second context (headless-gl's always has stencil) that variant is left out.
        const gl = v.suspects.canvasWithoutStencil ? rawWithoutStencil : raw;
        if (!gl) continue;
        const run = rawFrame(gl, spec, request.width, request.height, v.suspects);
        runners.set(v.name, {
          issue: run.draw,
          wait: () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel),
          image: run.image,
          dispose: run.dispose,
        });
      } else {
        const renderer = new Renderer(device);
        const { scene, camera } = effectgraphScene(spec);
        runners.set(v.name, {
          issue: () => renderer.render(scene, camera),
          wait: () => device.readPixels(0, 0, 1, 1),
          image: () => device.readPixels(),
          dispose: () => renderer.dispose(),
        });
      }
    }
    const names = [...runners.keys()];
    const frame = new Map(names.map((n) => [n, [] as number[]]));
    const cpu = new Map(names.map((n) => [n, [] as number[]]));
    const once = (name: string, record: boolean) => {
      const r = runners.get(name)!;
      const start = performance.now();
      r.issue();
      const issued = performance.now();
      r.wait();
      const done = performance.now();
      if (record) {
        cpu.get(name)!.push(issued - start);
        frame.get(name)!.push(done - start);
      }
    };
    for (const n of names) for (let i = 0; i < request.warmup; i++) once(n, false);
    for (let round = 0; round < request.rounds; round++) {
      const first = round % names.length;
      for (const n of [...names.slice(first), ...names.slice(0, first)])
        for (let i = 0; i < request.framesPerRound; i++) once(n, true);
    }
    return names.map((n) => {
      // The raw variants share one canvas: each draws again before its image is read.
      const r = runners.get(n)!;
      r.issue();
      return { variant: n, frame: frame.get(n)!, cpu: cpu.get(n)!, image: toBase64(r.image()) };
    });
  } finally {
    for (const r of runners.values()) r.dispose();
  }
}
