/**
 * Colours in the scene description are sRGB-encoded, as users pick them; shading
 * happens in linear light, so techniques convert with the exact sRGB transfer
 * function (IEC 61966-2-1), not a 2.2 power.
 */
import { invalid, type Subject } from './validation.js';

/** An sRGB colour `[r, g, b]`, components in [0, 1]. */
export type Color3 = readonly [number, number, number];

/** An sRGB colour with straight alpha `[r, g, b, a]`, components in [0, 1]. */
export type Color4 = readonly [number, number, number, number];

/** Decodes one sRGB component in [0, 1] to linear light. */
export function srgbToLinear(c: number): number {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}

/** Encodes one linear component in [0, 1] to sRGB. */
export function linearToSrgb(c: number): number {
  return c <= 0.0031308 ? c * 12.92 : 1.055 * c ** (1 / 2.4) - 0.055;
}

/** Decodes an sRGB triple to linear light. */
export function srgbColorToLinear(color: Color3): [number, number, number] {
  return [srgbToLinear(color[0]), srgbToLinear(color[1]), srgbToLinear(color[2])];
}

function isUnitComponents(value: unknown, length: number): value is ArrayLike<number> {
  if (!Array.isArray(value) && !ArrayBuffer.isView(value)) return false;
  const list = value as ArrayLike<unknown>;
  if (list.length !== length) return false;
  for (let i = 0; i < length; i++) {
    const c = list[i];
    if (typeof c !== 'number' || !(c >= 0 && c <= 1)) return false;
  }
  return true;
}

/** Validates an sRGB triple; returns a frozen copy. */
export function color3(subject: Subject, property: string, value: unknown): Color3 {
  if (!isUnitComponents(value, 3)) invalid(subject, property, 'sRGB colour [r, g, b] with components in [0,1]', value);
  return Object.freeze([value[0], value[1], value[2]] as const);
}

/** Validates an sRGB colour with alpha; returns a frozen copy. */
export function color4(subject: Subject, property: string, value: unknown): Color4 {
  if (!isUnitComponents(value, 4))
    invalid(subject, property, 'sRGB colour [r, g, b, a] with components in [0,1]', value);
  return Object.freeze([value[0], value[1], value[2], value[3]] as const);
}
