/**
 * Shadow lookups merged into the shading pass: instead of a single-light pass
 * per shadowed light, the full-shading program adds each shadowed light itself, times
 * its own shadow lookup. GLSL ES 3.00 indexes sampler arrays only with constant
 * expressions, so every shadowed light gets its own uniforms and lookup function:
 * the shadow-lookup chunk instantiated with suffixed names and its own defines.
 */
import { shadowLookupChunk } from './shadow-lookup.js';

/**
 * The GLSL of shadow lookups. The shadow module hands it over with its lookups
 * (`ShadowMapLookup.chunks`), so a bundle without shadows carries none of it.
 */
export interface ShadowChunks {
  /** `shadowVisibility()` of the single light of a light pass (shadow-lookup.ts). */
  readonly lookup: string;
  /** The merged lookups of `lights` and `shadowedLights()` (this file). */
  shadowedLights(lights: readonly ShadowedLightFeature[]): string;
}

/** One merged shadowed light as the program sees it. */
export interface ShadowedLightFeature {
  readonly light: 'directional' | 'point' | 'spot';
  readonly map: '2d' | 'cube' | 'soft';
  readonly tapsPerSide: number;
}

/** The key part of a list of merged lights, e.g. `d2d3,ssoft1`. */
export function shadowedLightsKey(lights: readonly ShadowedLightFeature[]): string {
  return lights.map((l) => `${l.light[0]}${l.map}${l.tapsPerSide}`).join(',');
}

const mapDefine = { '2d': 'SHADOW_MAP_2D', cube: 'SHADOW_MAP_CUBE', soft: 'SHADOW_MAP_SOFT' } as const;

/** The uniform of merged light `index` that the lookup chunk calls `name` (e.g. `uShadowMap` → `uShadowMap_0`). */
export function shadowedUniform(name: string, index: number): string {
  return `${name}_${index}`;
}

/** GLSL for the merged lights: per light its uniforms and lookup, then `shadowedLights()`. */
export function shadowedLightsChunk(lights: readonly ShadowedLightFeature[]): string {
  const parts: string[] = [];
  const terms: string[] = [];
  lights.forEach((l, j) => {
    const define = mapDefine[l.map];
    const lookup = shadowLookupChunk
      .replace(/\b(uShadow\w*)\b/g, (name) => shadowedUniform(name, j))
      .replace(/\bshadowVisibility\b/g, `shadowVisibility_${j}`);
    parts.push(
      `#define ${define}`,
      `#define SHADOW_TAPS_PER_SIDE ${l.tapsPerSide}`,
      lookup,
      `#undef ${define}`,
      '#undef SHADOW_TAPS_PER_SIDE',
    );
    const u = (name: string) => shadowedUniform(name, j);
    parts.push(`uniform vec3 ${u('uShadowedColor')};`);
    if (l.light !== 'point') parts.push(`uniform vec3 ${u('uShadowedDirection')};`);
    if (l.light !== 'directional')
      parts.push(`uniform vec3 ${u('uShadowedPosition')};`, `uniform vec2 ${u('uShadowedFalloff')};`);
    if (l.light === 'spot') parts.push(`uniform vec2 ${u('uShadowedCone')};`);
    // The normal this light sees where Bumpmaps name lights (blinn-phong.ts).
    parts.push('#ifdef PER_LIGHT_NORMALS', `uniform int ${u('uShadowedNormal')};`, '#endif');
    const nj = `LIGHT_NORMAL(${u('uShadowedNormal')}, n)`;
    const term =
      l.light === 'directional'
        ? `directionalTerm(${nj}, v, ${u('uShadowedDirection')}, ${u('uShadowedColor')}, diffuse)`
        : l.light === 'point'
          ? `pointTerm(p, ${nj}, v, ${u('uShadowedPosition')}, ${u('uShadowedColor')}, ${u('uShadowedFalloff')}, diffuse)`
          : `spotTerm(p, ${nj}, v, ${u('uShadowedPosition')}, ${u('uShadowedDirection')}, ${u('uShadowedColor')}, ${u('uShadowedFalloff')}, ${u('uShadowedCone')}, diffuse)`;
    // A light that adds nothing here (the side facing away, outside a spot's cone) needs no lookup: the sum is the same.
    terms.push(
      `  vec3 term_${j} = ${term};`,
      `  if (term_${j} != vec3(0.0)) color += term_${j} * shadowVisibility_${j}(p, ng);`,
    );
  });
  return [
    ...parts,
    'vec3 shadowedLights(vec3 p, vec3 n, vec3 ng, vec3 v, vec3 diffuse) {',
    '  vec3 color = vec3(0.0);',
    ...terms,
    '  return color;',
    '}',
    '',
  ].join('\n');
}

/** The shadow GLSL the shadow module gives the standard program with its lookups. */
export const shadowChunks: ShadowChunks = { lookup: shadowLookupChunk, shadowedLights: shadowedLightsChunk };
