/**
 * The A/B profile of the PBR program (`node bench/run.mjs --pbr --profile`): the PBR
 * benchmark's scene drawn by effectgraph with its composed PBR fragment shader edited
 * one suspect at a time, next to the shipped program, Blinn-Phong and three.js's
 * `MeshStandardMaterial`, timed interleaved in one Chromium session. An edit is a text
 * replacement applied to the fragment source as it reaches `gl.shaderSource`, so the
 * library is timed as built, with one change; a variant whose edit finds nothing to
 * replace is an error, never a silent copy of the shipped program.
 */

/** One text replacement in the PBR fragment shader. */
export type ShaderEdit = readonly [from: string, to: string];

/** A storage format put in place of the float RGBA ones (RGBA32F, RGBA16F) for cubes or for every texture. */
export interface TextureStorageEdit {
  readonly format: 'R11F_G11F_B10F' | 'RGBA8' | 'RGBA16F';
  readonly targets: 'cubes' | 'all';
}

/** One variant of the PBR profile. */
export interface PbrProfileVariant {
  readonly name: string;
  /** What it changes against the shipped PBR program. */
  readonly changes: string;
  /** Who draws: effectgraph with Blinn-Phong or PBRShading, or three.js (whose edits apply to MeshStandardMaterial's fragment stage). */
  readonly renderer: 'blinn-phong' | 'pbr' | 'three';
  /** Whether the scene has the environment light (the variant is left out of runs without it otherwise). */
  readonly environment: 'with' | 'without' | 'both';
  readonly edits: readonly ShaderEdit[];
  /** A storage format in place of the float RGBA ones for the prefiltered cubes, or for every such texture. */
  readonly storage?: TextureStorageEdit;
  /** The canvas's drawing buffer made SRGB8_ALPHA8 once and kept so (the GPU encodes what the fragment writes). */
  readonly srgbCanvas?: true;
}

const LIGHT_TERM_START = '#ifdef PBR_UNLIT\n  return vec3(0.0);\n#endif\n  float nl';
const HALF_VECTOR = `  if (nl <= 0.0) return vec3(0.0);
  // No branch for l = -v (no half vector): h is then 0, and so are n.h and v.h.
  vec3 halfway = l + v;
  vec3 h = halfway * inversesqrt(max(dot(halfway, halfway), 1e-12));`;
const SCHLICK = `  float fv = 1.0 - vh;
  float fv2 = fv * fv;
  float schlick = fv2 * fv2 * fv;`;
const ONE_LOBE = `  vec3 fresnel = pbrF0 + (1.0 - pbrF0) * schlick;
  return (pbrDiffuse * (1.0 - schlick) + fresnel * specular) * (nl * radiance);`;
const SPECULAR_QUOTIENT = `  float lightVisibility = sqrt(nl * nl * (1.0 - a2) + a2);
  float specular = (0.5 * a2) / (d * d * (nl * pbrViewVisibility + pbrNv * lightVisibility));`;
/** The light term before the profile: both lobes per light, pow, a branch on the half vector. */
const LIGHT_TERM_BEFORE = `vec3 surfaceLightTerm(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 baseColor) {
  float nl = dot(n, l);
  vec3 halfway = l + v;
  if (nl <= 0.0 || dot(halfway, halfway) < 1e-12) return vec3(0.0);
  vec3 h = normalize(halfway);
  float nv = max(dot(n, v), 1e-4);
  float nh = max(dot(n, h), 0.0);
  float vh = max(dot(v, h), 0.0);
  float a2 = pbrAlpha * pbrAlpha;
  float d = nh * nh * (a2 - 1.0) + 1.0;
  float distribution = a2 / (PBR_PI * d * d);
  float visibility = 0.5 / (nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2));
  float specular = distribution * visibility;
  float schlick = pow(1.0 - vh, 5.0);
  vec3 metal = (baseColor + (1.0 - baseColor) * schlick) * specular;
  vec3 dielectric = mix(baseColor / PBR_PI, vec3(specular), 0.04 + 0.96 * schlick);
  return mix(dielectric, metal, pbrMetallic) * (PBR_PI * nl) * radiance;
}
vec3 unusedLightTerm(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 baseColor) {`;
const IRRADIANCE = 'vec3 irradiance = texture(uEnvironmentIrradiance, uEnvironmentFromView * n).rgb;';
const BRDF_TABLE =
  'vec2 ab = texture(uEnvironmentBrdf, (vec2(nv, roughness) * (uEnvironmentBrdfSize - 1.0) + 0.5) / uEnvironmentBrdfSize).rg;';
const SPECULAR = 'vec3 prefiltered = textureLod(uEnvironmentSpecular, r, roughness * uEnvironmentMaxLevel).rgb;';

/** The variants that edit one suspect; the shipped program first. */
const singleVariants: readonly PbrProfileVariant[] = [
  { name: 'pbr', changes: 'nothing: the shipped program', renderer: 'pbr', environment: 'both', edits: [] },
  {
    name: 'pbr again',
    changes: 'nothing: a second copy of the shipped program (the noise floor)',
    renderer: 'pbr',
    environment: 'both',
    edits: [],
  },
  { name: 'blinn-phong', changes: 'the Blinn-Phong program', renderer: 'blinn-phong', environment: 'both', edits: [] },
  { name: 'three', changes: "three.js's MeshStandardMaterial", renderer: 'three', environment: 'both', edits: [] },
  {
    name: 'light term empty',
    changes: 'the per-light BRDF returns 0: what the rest of the program costs',
    renderer: 'pbr',
    environment: 'both',
    edits: [[LIGHT_TERM_START, 'return vec3(0.0);\n  float nl']],
  },
  {
    name: 'light term Blinn-Phong',
    changes: "the per-light BRDF is Blinn-Phong's (shininess 32, white specular)",
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        LIGHT_TERM_START,
        'float bnl = dot(n, l);\n  if (bnl <= 0.0) return vec3(0.0);\n  return radiance * (baseColor * bnl + vec3(pow(max(dot(n, normalize(l + v)), 0.0), 32.0)));\n  float nl',
      ],
    ],
  },
  {
    name: 'light term as before',
    changes: 'the light term as it was: both lobes mixed per light, pow for Schlick, a branch on the half vector',
    renderer: 'pbr',
    environment: 'both',
    edits: [['vec3 surfaceLightTerm(vec3 n, vec3 v, vec3 l, vec3 radiance, vec3 baseColor) {', LIGHT_TERM_BEFORE]],
  },
  {
    name: 'pow Schlick',
    changes: '(1 − v·h)⁵ by pow, as before, instead of three multiplications',
    renderer: 'pbr',
    environment: 'both',
    edits: [[SCHLICK, '  float schlick = pow(1.0 - vh, 5.0);']],
  },
  {
    name: 'two lobes',
    changes: 'the metal and dielectric lobes computed and mixed by metallic per light, as before',
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        ONE_LOBE,
        `  float specularPi = specular / PBR_PI;
  vec3 metal = (baseColor + (1.0 - baseColor) * schlick) * specularPi;
  vec3 dielectric = mix(baseColor / PBR_PI, vec3(specularPi), 0.04 + 0.96 * schlick);
  return mix(dielectric, metal, pbrMetallic) * (PBR_PI * nl) * radiance;`,
      ],
    ],
  },
  {
    name: 'half-vector branch',
    changes: 'the degenerate half vector (l = −v) returns early, as before, instead of a guarded inversesqrt',
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        HALF_VECTOR,
        `  vec3 halfway = l + v;
  if (nl <= 0.0 || dot(halfway, halfway) < 1e-12) return vec3(0.0);
  vec3 h = normalize(halfway);`,
      ],
    ],
  },
  {
    name: 'mediump',
    changes: 'precision mediump float in the fragment stage',
    renderer: 'pbr',
    environment: 'both',
    edits: [['precision highp float;\nprecision highp int;', 'precision mediump float;\nprecision highp int;']],
  },
  {
    name: 'branchless light term',
    changes: 'n·l clamped to 0 instead of an early return per light (the same image)',
    renderer: 'pbr',
    environment: 'both',
    edits: [['  float nl = dot(n, l);\n  if (nl <= 0.0) return vec3(0.0);', '  float nl = max(dot(n, l), 0.0);']],
  },
  {
    name: 'sRGB by sqrt',
    changes: "the output's sRGB encoding by sqrt instead of pow(c, 1/2.4) (the cost of the pow, not the image)",
    renderer: 'pbr',
    environment: 'both',
    edits: [['1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055', '1.055 * sqrt(c) - 0.055']],
  },
  {
    name: 'surface per draw',
    changes:
      'f0, the diffuse lobe and alpha² read as they are instead of computed per fragment (the ceiling of computing them per draw: the cost, not the image)',
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        `  pbrMetallic = clamp(metallic, 0.0, 1.0);
  pbrF0 = mix(vec3(0.04), baseColor, pbrMetallic);
  pbrDiffuse = baseColor * (0.96 * (1.0 - pbrMetallic));
  // Below 0.045 the GGX peak outgrows float precision (Filament's bound).
  float r = clamp(roughness, 0.045, 1.0);
  pbrAlpha = r * r;`,
        `  pbrMetallic = metallic;
  pbrF0 = baseColor;
  pbrDiffuse = baseColor;
  pbrAlpha = roughness;`,
      ],
      ['  pbrA2 = pbrAlpha * pbrAlpha;', '  pbrA2 = pbrAlpha;'],
    ],
  },
  {
    name: 'visibility without sqrt',
    changes:
      "Filament's approximation of the height-correlated visibility, without its two square roots (not glTF's form: the cost, not the image)",
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [SPECULAR_QUOTIENT, '  float specular = a2 / (d * d * 2.0 * mix(2.0 * nl * pbrNv, nl + pbrNv, pbrAlpha));'],
    ],
  },
  {
    name: 'irradiance by nine SH terms',
    changes:
      "the irradiance cube lookup replaced by the sum of nine spherical-harmonic terms at the normal (constant coefficients of a sky's magnitude: the cost, not the image)",
    renderer: 'pbr',
    environment: 'with',
    edits: [
      [
        IRRADIANCE,
        `vec3 sd = uEnvironmentFromView * n;
  vec3 irradiance = max(vec3(0.0), vec3(0.78, 0.72, 0.71) + vec3(0.22, 0.31, 0.45) * sd.y + vec3(0.31, 0.27, 0.21) * sd.z
    + vec3(0.16, 0.14, 0.11) * sd.x + vec3(0.09, 0.08, 0.06) * (sd.x * sd.y) + vec3(0.15, 0.13, 0.1) * (sd.y * sd.z)
    + vec3(0.04, 0.035, 0.03) * (3.0 * sd.z * sd.z - 1.0) + vec3(0.07, 0.06, 0.05) * (sd.x * sd.z)
    + vec3(-0.03, -0.025, -0.02) * (sd.x * sd.x - sd.y * sd.y));`,
      ],
    ],
  },
  {
    name: 'no irradiance',
    changes: 'the irradiance lookup replaced by a constant (the ceiling of any cheaper irradiance)',
    renderer: 'pbr',
    environment: 'with',
    edits: [[IRRADIANCE, 'vec3 irradiance = vec3(0.5);']],
  },
  {
    name: 'no BRDF table',
    changes: "Karis's analytic fit instead of the BRDF table lookup",
    renderer: 'pbr',
    environment: 'with',
    edits: [[BRDF_TABLE, 'vec2 ab = environmentBrdf(nv, roughness);']],
  },
  {
    name: 'irradiance lod 0',
    changes: 'the irradiance cube read by textureLod at level 0 (no derivatives for a level it does not have)',
    renderer: 'pbr',
    environment: 'with',
    edits: [[IRRADIANCE, 'vec3 irradiance = textureLod(uEnvironmentIrradiance, uEnvironmentFromView * n, 0.0).rgb;']],
  },
  {
    name: 'BRDF table lod 0',
    changes: 'the BRDF table read by textureLod at level 0 (no derivatives)',
    renderer: 'pbr',
    environment: 'with',
    edits: [
      [
        BRDF_TABLE,
        BRDF_TABLE.replace('texture(uEnvironmentBrdf', 'textureLod(uEnvironmentBrdf').replace(').rg;', ', 0.0).rg;'),
      ],
    ],
  },
  {
    name: 'irradiance from the specular cube',
    changes:
      "the irradiance read from the specular cube's roughest level, as three.js reads its PMREM (the cost, not the image)",
    renderer: 'pbr',
    environment: 'with',
    edits: [
      [
        IRRADIANCE,
        'vec3 irradiance = textureLod(uEnvironmentSpecular, uEnvironmentFromView * n, uEnvironmentMaxLevel).rgb;',
      ],
    ],
  },
  {
    name: 'no multiple scattering',
    changes: 'single scattering only in the split sum (the cost of the compensation, not the image)',
    renderer: 'pbr',
    environment: 'with',
    edits: [
      [
        'vec3 multipleScattering = lost * singleScattering * averageFresnel / (1.0 - lost * averageFresnel);',
        'vec3 multipleScattering = vec3(0.0);',
      ],
    ],
  },
  {
    name: 'cubes R11F_G11F_B10F',
    changes: 'the specular and irradiance cubes stored as R11F_G11F_B10F (4 bytes a texel) instead of RGBA32F (16)',
    renderer: 'pbr',
    environment: 'with',
    edits: [],
    storage: { format: 'R11F_G11F_B10F', targets: 'cubes' },
  },
  {
    name: 'cubes RGBA8',
    changes: 'the specular and irradiance cubes stored as RGBA8 (clamped to 1: the cost, not the image)',
    renderer: 'pbr',
    environment: 'with',
    edits: [],
    storage: { format: 'RGBA8', targets: 'cubes' },
  },
  {
    name: 'cubes RGBA16F',
    changes:
      'the specular and irradiance cubes stored as half floats, as before (RGBA16F: 8 bytes a texel, 16 as shipped)',
    renderer: 'pbr',
    environment: 'with',
    edits: [],
    storage: { format: 'RGBA16F', targets: 'cubes' },
  },
  {
    name: 'all RGBA16F',
    changes: 'the cubes and the BRDF table stored as half floats, as before',
    renderer: 'pbr',
    environment: 'with',
    edits: [],
    storage: { format: 'RGBA16F', targets: 'all' },
  },
  {
    name: 'flat colour',
    changes: 'the fragment writes a constant: what rasterising the spheres costs without any shading (the floor)',
    renderer: 'pbr',
    environment: 'both',
    edits: [['fragColor = vec4(linearToSrgb(color) * alpha, alpha);', 'fragColor = vec4(0.5, 0.5, 0.5, 1.0);']],
  },
  {
    name: 'three flat colour',
    changes: "three.js's fragment writes a constant: its floor",
    renderer: 'three',
    environment: 'both',
    edits: [['gl_FragColor = vec4( outgoingLight, diffuseColor.a );', 'gl_FragColor = vec4(0.5, 0.5, 0.5, 1.0);']],
  },
  {
    name: 'no sRGB encode',
    changes: "the output's sRGB encoding left out (the cost of its pow, not the image)",
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        'fragColor = vec4(linearToSrgb(color) * alpha, alpha);',
        'fragColor = vec4(clamp(color, 0.0, 1.0) * alpha, alpha);',
      ],
    ],
  },
  {
    name: 'view terms per light',
    changes: 'n·v and the view half of the visibility computed per light, GGX and visibility two quotients, as before',
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        SPECULAR_QUOTIENT,
        `  float nv = max(dot(n, v), 1e-4);
  float distribution = a2 / (d * d);
  float visibility = 0.5 / (nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2));
  float specular = distribution * visibility;`,
      ],
      ['  float a2 = pbrA2;\n', '  float a2 = pbrAlpha * pbrAlpha;\n'],
    ],
  },
  {
    name: 'point light by inversesqrt',
    changes: "the point light's direction and 1/d² from one inversesqrt instead of length, a division and a quotient",
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        `  vec3 d = position - p;
  float dist = length(d);
  float atten = distanceFalloff(dist, falloff);
  return blinnPhongTerm(n, v, d / dist, radiance * atten, diffuse);`,
        `  vec3 d = position - p;
  float invDist = inversesqrt(dot(d, d));
  return blinnPhongTerm(n, v, d * invDist, radiance * (invDist * invDist), diffuse);`,
      ],
    ],
  },
  {
    name: 'sRGB canvas',
    changes:
      "the canvas's drawing buffer SRGB8_ALPHA8, the fragment writing linear light: the GPU's sRGB encoding on write instead of the shader's pow (the clear colour is then too light: compare the spheres)",
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        'fragColor = vec4(linearToSrgb(color) * alpha, alpha);',
        'fragColor = vec4(clamp(color, 0.0, 1.0) * alpha, alpha);',
      ],
    ],
    srgbCanvas: true,
  },
  {
    name: 'blinn-phong sRGB canvas',
    changes: "the Blinn-Phong program into the canvas's drawing buffer made SRGB8_ALPHA8, writing linear light",
    renderer: 'blinn-phong',
    environment: 'both',
    edits: [
      [
        'fragColor = vec4(linearToSrgb(color) * alpha, alpha);',
        'fragColor = vec4(clamp(color, 0.0, 1.0) * alpha, alpha);',
      ],
    ],
    srgbCanvas: true,
  },
  {
    name: 'sRGB by three sqrt',
    changes:
      "the output's sRGB encoding by a polynomial in x^(1/2), x^(1/4), x^(1/8) instead of pow (three square roots; within about 1/255)",
    renderer: 'pbr',
    environment: 'both',
    edits: [
      [
        '1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055',
        '0.662002687 * sqrt(c) + 0.684122060 * sqrt(sqrt(c)) - 0.323583601 * sqrt(sqrt(sqrt(c))) - 0.0225411470 * c',
      ],
    ],
  },
  {
    name: 'no specular lookup',
    changes: 'the prefiltered specular lookup replaced by a constant',
    renderer: 'pbr',
    environment: 'with',
    edits: [[SPECULAR, 'vec3 prefiltered = vec3(0.5);']],
  },
];

/** The trims that each measured within the noise, together: the ceiling of such trims. */
const EVERY_TRIM = ['surface per draw', 'branchless light term', 'point light by inversesqrt', 'sRGB by three sqrt'];

/** The variants; the shipped program first. */
export const pbrProfileVariants: readonly PbrProfileVariant[] = [
  ...singleVariants,
  {
    name: 'every trim',
    changes: `${EVERY_TRIM.join(', ')}, together (the ceiling of such trims: the cost, not the image)`,
    renderer: 'pbr',
    environment: 'both',
    edits: EVERY_TRIM.flatMap((name) => singleVariants.find((v) => v.name === name)!.edits),
  },
];

/** `source` with `edits` applied; throws naming the first edit that matches nothing. */
export function applyEdits(source: string, edits: readonly ShaderEdit[], variant: string): string {
  let out = source;
  for (const [from, to] of edits) {
    if (!out.includes(from)) throw new Error(`PBR profile variant "${variant}": its edit finds no "${from}"`);
    out = out.split(from).join(to);
  }
  return out;
}

/**
 * Routes `gl.shaderSource` through `edits` for the fragment shaders that contain
 * `marker` (effectgraph's PBR ones define surfaceLightTerm, three.js's standard one BRDF_GGX) and records every source the context compiles; with
 * `storage`, swaps the format of float textures as they are allocated and counts the swaps.
 */
export function instrumentShaderSource(
  gl: WebGL2RenderingContext,
  edits: readonly ShaderEdit[],
  variant: string,
  storage?: TextureStorageEdit,
  marker = 'vec3 surfaceLightTerm(',
  srgbCanvas = false,
): { readonly sources: string[]; readonly storageSwaps: () => number } {
  const sources: string[] = [];
  let swaps = 0;
  const buffer = gl as WebGL2RenderingContext & { drawingBufferStorage?(f: GLenum, w: number, h: number): void };
  if (srgbCanvas && buffer.drawingBufferStorage) {
    buffer.drawingBufferStorage(gl.SRGB8_ALPHA8, gl.drawingBufferWidth, gl.drawingBufferHeight);
    // The renderer asks for RGBA8 back on its direct route: kept sRGB for the measurement.
    buffer.drawingBufferStorage = () => {};
  }
  if (storage) {
    const allocate = gl.texStorage2D.bind(gl);
    gl.texStorage2D = (target: GLenum, levels: GLsizei, format: GLenum, width: GLsizei, height: GLsizei) => {
      const wanted = gl[storage.format];
      const swap =
        (format === gl.RGBA16F || format === gl.RGBA32F) &&
        format !== wanted &&
        (storage.targets === 'all' || target === gl.TEXTURE_CUBE_MAP);
      if (swap) swaps++;
      allocate(target, levels, swap ? wanted : format, width, height);
    };
  }
  const original = gl.shaderSource.bind(gl);
  gl.shaderSource = (shader: WebGLShader, source: string) => {
    const text =
      source.includes(marker) && !source.includes('gl_Position') ? applyEdits(source, edits, variant) : source;
    sources.push(text);
    original(shader, text);
  };
  return { sources, storageSwaps: () => swaps };
}

/** Throws naming `variant` when its storage edit changed no texture (it would time the shipped program). */
export function checkStorageSwapped(variant: PbrProfileVariant, swaps: number): void {
  if (variant.storage && swaps === 0)
    throw new Error(
      `PBR profile variant "${variant.name}": no texture was allocated in another format than ${variant.storage.format}`,
    );
}
