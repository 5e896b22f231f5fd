/**
 * Shadow-map lookup for the one light of a single-light pass. The
 * map stores conventional window depth (near 0, far 1) of the casters as the light
 * sees them; the comparison is the hardware's (`sampler2DShadow` / `samplerCubeShadow`,
 * each tap a bilinear-filtered 2×2 comparison), filtered further over a square grid of
 * `SHADOW_TAPS_PER_SIDE²` taps (percentage-closer filtering); on 2D maps the grid's
 * taps are sampled in pairs, 4 samples for 9 taps, 9 for 16 and 25. Acne is kept away by the
 * slope-scaled polygon offset of the map pass and by moving the looked-up point along
 * the surface normal by `uShadowNormalOffset` (world units per map texel at the point).
 * Points outside the map are lit: the frustum is fitted to the casters, so nothing
 * outside it can be in their shadow.
 */

/** A GLSL float literal of `x`. */
function glslFloat(x: number): string {
  return Number.isInteger(x) ? x.toFixed(1) : String(x);
}

/**
 * The filter's taps written out for every taps-per-side count the lookup takes (1–5),
 * the preprocessor choosing one: a loop over the taps costs per fragment on software
 * rasterisers, as the light loops did (docs/benchmarks.md). `body(n)` gives the
 * statements for n taps per side.
 */
function unrolledTaps(body: (n: number) => string[]): string {
  const lines: string[] = [];
  for (let n = 1; n <= 5; n++) {
    lines.push(`#${n === 1 ? 'if' : 'elif'} SHADOW_TAPS_PER_SIDE == ${n}`, ...body(n).map((line) => `  ${line}`));
  }
  lines.push('#else', '#error SHADOW_TAPS_PER_SIDE must be 1 to 5', '#endif');
  return lines.join('\n');
}

/** A square grid of n × n taps, `tap` being one tap's statement at grid offset (x, y) from the centre, in taps. */
function gridTaps(n: number, tap: (x: string, y: string) => string): string[] {
  const half = 0.5 * (n - 1);
  const lines: string[] = [];
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) lines.push(tap(glslFloat(i - half), glslFloat(j - half)));
  return lines;
}

/**
 * One tap along an axis of the paired filter: where it samples, in texels from the
 * base texel's left edge (a constant plus a fraction of `a`, the point's position
 * between texels), and its weight.
 */
interface AxisTap {
  readonly offset: number;
  readonly fraction: string | null;
  readonly weight: string;
}

/**
 * The taps along one axis that give an n-tap grid's result with about half the
 * samples. The grid's bilinear comparisons add up to weights (1 − a, 1, …, 1, a) over
 * n + 1 consecutive texels (a: the point's fraction between texel centres; n even:
 * between texel edges); one bilinear comparison sampled between two of them at
 * q / (p + q) returns their weighted mean, so each neighbouring pair costs one tap of
 * weight p + q: 2 taps for 3, 3 for 5, 3 for 4. The result is the grid's, up to the
 * filtering precision of the hardware.
 */
function axisTaps(n: number): AxisTap[] {
  const m = Math.floor(n / 2);
  const weights = ['1.0 - a', ...Array<string>(n - 1).fill('1.0'), 'a'];
  const taps: AxisTap[] = [];
  for (let i = 0; i < weights.length; i += 2) {
    // The centre of texel i − m.
    const offset = i - m + 0.5;
    const p = weights[i]!;
    const q = weights[i + 1];
    if (q === undefined) taps.push({ offset, fraction: null, weight: p });
    else if (p === '1.0 - a') taps.push({ offset, fraction: '1.0 / (2.0 - a)', weight: '2.0 - a' });
    else if (q === 'a') taps.push({ offset, fraction: 'a / (1.0 + a)', weight: '1.0 + a' });
    else taps.push({ offset: offset + 0.5, fraction: null, weight: 'vec2(2.0)' });
  }
  return taps;
}

/**
 * The 2D map's percentage-closer filter of n × n taps: the grid itself up to 2 per
 * side (pairing saves no tap there), else per axis the paired taps of `axisTaps` (as
 * vec2, both axes at once) and their products. `c` holds the map coordinates and depth.
 */
function mapTaps(n: number): string[] {
  if (n <= 2)
    return gridTaps(n, (x, y) => `lit += texture(uShadowMap, vec3(c.xy + vec2(${x}, ${y}) / uShadowMapSize, c.z));`);
  const taps = axisTaps(n);
  return [
    // Odd grids are centred on texel centres, even ones on texel edges.
    `vec2 texelAt = c.xy * uShadowMapSize${n % 2 === 1 ? ' - 0.5' : ''};`,
    'vec2 base = floor(texelAt);',
    'vec2 a = texelAt - base;',
    ...taps.flatMap((tap, k) => {
      const offset = `${tap.offset < 0 ? '-' : '+'} ${glslFloat(Math.abs(tap.offset))}`;
      return [
        `vec2 at${k} = (base ${offset}${tap.fraction ? ` + ${tap.fraction}` : ''}) / uShadowMapSize;`,
        `vec2 w${k} = ${tap.weight};`,
      ];
    }),
    ...taps.flatMap((_, j) =>
      taps.map((_, i) => `lit += w${i}.x * w${j}.y * texture(uShadowMap, vec3(at${i}.x, at${j}.y, c.z));`),
    ),
  ];
}

export const shadowLookupChunk = /* glsl */ `
#if defined(SHADOW_MAP_2D) || defined(SHADOW_MAP_SOFT)
uniform highp sampler2DShadow uShadowMap;
// View space -> shadow-map texture coordinates and window depth (homogeneous).
uniform mat4 uShadowMatrix;
#endif
#if defined(SHADOW_MAP_SOFT)
// Each caster texel's distance from the light, and the shadow-width map (section 3.4.3).
uniform highp sampler2D uShadowCasterDistance;
uniform highp sampler2D uShadowWidth;
uniform float uShadowMaxWidth;
uniform float uShadowLightSize;
// Near and far of an orthographic map, to turn its window depth into distance along the light.
uniform vec2 uShadowDepthRange;
#elif defined(SHADOW_MAP_CUBE)
uniform highp samplerCubeShadow uShadowMap;
// View space -> the cube's (world-aligned) frame around the light.
uniform mat3 uShadowViewToCube;
// The faces' projection: window depth = x - y / (distance along the major axis).
uniform vec2 uShadowDepthFromDistance;
#endif
// World units covered by one map texel: at unit distance from the light (perspective maps) or everywhere (orthographic).
uniform float uShadowTexel;
uniform bool uShadowPerspective;
uniform float uShadowNormalOffset;
// View-space position of a point or spot light.
uniform vec3 uShadowLightPosition;
uniform float uShadowMapSize;

float shadowVisibility(vec3 p, vec3 n) {
  // How large a texel is where p is: the normal offset and the filter scale with it.
  float distanceToLight = uShadowPerspective ? length(p - uShadowLightPosition) : 1.0;
  float texel = uShadowTexel * distanceToLight;
  vec3 q = p + n * (uShadowNormalOffset * texel);
  float lit = 0.0;
#if defined(SHADOW_MAP_2D)
  vec4 s = uShadowMatrix * vec4(q, 1.0);
  vec3 c = s.xyz / s.w;
  if (s.w <= 0.0 || c.x < 0.0 || c.x > 1.0 || c.y < 0.0 || c.y > 1.0 || c.z > 1.0) return 1.0;
${unrolledTaps(mapTaps)}
#elif defined(SHADOW_MAP_CUBE)
  vec3 d = uShadowViewToCube * (q - uShadowLightPosition);
  vec3 a = abs(d);
  float major = max(a.x, max(a.y, a.z));
  float reference = uShadowDepthFromDistance.x - uShadowDepthFromDistance.y / major;
  // Two directions across the lookup direction; one texel of a face at distance major is 2*major/size.
  vec3 u = normalize(cross(d, abs(d.y) < 0.9 * length(d) ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
  vec3 v = cross(normalize(d), u);
  float step_ = 2.0 * major / uShadowMapSize;
${unrolledTaps((n) => gridTaps(n, (x, y) => `lit += texture(uShadowMap, vec4(d + u * (${x} * step_) + v * (${y} * step_), reference));`))}
#elif defined(SHADOW_MAP_SOFT)
  vec4 s = uShadowMatrix * vec4(q, 1.0);
  vec3 c = s.xyz / s.w;
  if (s.w <= 0.0 || c.x < 0.0 || c.x > 1.0 || c.y < 0.0 || c.y > 1.0 || c.z > 1.0) return 1.0;
  float hard = texture(uShadowMap, c);
  // Lit in the map means lit: single-sample soft shadows only soften inwards.
  if (hard >= 1.0) return 1.0;
  float caster = texture(uShadowCasterDistance, c.xy).r;
  float receiver = uShadowPerspective ? distanceToLight : mix(uShadowDepthRange.x, uShadowDepthRange.y, c.z);
  // How far inside the shadow the point is, and how wide the penumbra of an area light would be there.
  float inside = texture(uShadowWidth, c.xy).r * uShadowMaxWidth * texel;
  float penumbra = uShadowLightSize * max(receiver - caster, 0.0) / (uShadowPerspective ? max(caster, 1e-6) : 1.0);
  float darkness = penumbra > 0.0 ? clamp(inside / penumbra, 0.0, 1.0) : 1.0;
  return 1.0 - (1.0 - hard) * darkness;
#endif
#if defined(SHADOW_MAP_2D) || defined(SHADOW_MAP_CUBE)
  return lit / float(SHADOW_TAPS_PER_SIDE * SHADOW_TAPS_PER_SIDE);
#endif
}
`;
