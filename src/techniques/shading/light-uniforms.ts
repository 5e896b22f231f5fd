import { mat4, vec3 } from 'gl-matrix';
import { srgbToLinear } from '../../scene/color.js';
import { EnvironmentLight } from '../../scene/environment-light.js';
import { AmbientLight, DirectionalLight, PointLight, SpotLight, type Light } from '../../scene/light.js';
import { float32Vector } from '../core/float32-range.js';

/**
 * A light resolved to view space with linear radiance (colour × intensity). View
 * space keeps light positions small however far from the origin the scene is.
 */
export type ViewLight =
  | (ViewLightBase & {
      /** Light from everywhere. */
      kind: 'ambient';
    })
  | (ViewLightBase & {
      /** Parallel light from one direction. */
      kind: 'directional';
      /** Unit direction the light travels, in view space. */
      direction: vec3;
    })
  | (ViewLightBase & {
      /** Light from a point in all directions. */
      kind: 'point';
      /** Position in view space. */
      position: vec3;
      /** Distance where the light's window reaches zero; 0 for none. */
      range: number;
      /** Exponent of the distance falloff 1/d^decay. */
      decay: number;
    })
  | (ViewLightBase & {
      /** Light from a point within a cone. */
      kind: 'spot';
      /** Position in view space. */
      position: vec3;
      /** Unit direction of the cone's axis in view space. */
      direction: vec3;
      /** Distance where the light's window reaches zero; 0 for none. */
      range: number;
      /** Exponent of the distance falloff 1/d^decay. */
      decay: number;
      /** Cosine of the cone's outer half angle (no light beyond). */
      cosOuter: number;
      /** Cosine of the inner half angle (full light within). */
      cosInner: number;
    });

/** What every light in view space has. */
export interface ViewLightBase {
  /** Which kind of light. */
  kind: 'ambient' | 'directional' | 'point' | 'spot';
  /** The scene's light. */
  light: Light;
  /** Colour times intensity, linear light. */
  radiance: vec3;
}

/**
 * Resolves a light to view space. `frame` is the world matrix of the light's beacon
 * when it has one, else the transform current where the light was traversed;
 * `view` is the camera's world → view matrix. Both are float64 and are multiplied
 * before anything is rounded, so a light 1e6 units from the origin next to the camera
 * lands at its exact small offset. Throws `InvalidValueError` naming the light when a
 * value does not fit in float32.
 */
export function viewLight(light: Light, frame: mat4, view: mat4): ViewLight {
  const c = light.color;
  const radiance = float32Vector(
    light,
    'intensity',
    [srgbToLinear(c[0]), srgbToLinear(c[1]), srgbToLinear(c[2])].map((x) => x * light.intensity),
  );
  const frameView = mat4.multiply(new Float64Array(16), view, frame);
  if (light instanceof AmbientLight) return { kind: 'ambient', light, radiance };
  // Shadings without image-based lighting take an environment as its mean radiance.
  if (light instanceof EnvironmentLight)
    return { kind: 'ambient', light, radiance: radiance.map((x, c) => x * light.meanRadiance[c]!) as vec3 };
  if (light instanceof DirectionalLight) {
    return { kind: 'directional', light, radiance, direction: transformDirection(frameView, light.direction, light) };
  }
  if (light instanceof SpotLight) {
    const cosOuter = Math.cos(light.angle);
    // smoothstep needs distinct edges; a hard-edged spot still gets a sub-pixel ramp.
    const cosInner = Math.max(Math.cos(light.angle * (1 - light.penumbra)), cosOuter + 1e-4);
    return {
      kind: 'spot',
      light,
      radiance,
      position: transformPoint(frameView, light.position, light),
      direction: transformDirection(frameView, light.direction, light),
      range: light.range,
      decay: light.decay,
      cosOuter,
      cosInner,
    };
  }
  if (light instanceof PointLight) {
    return {
      kind: 'point',
      light,
      radiance,
      position: transformPoint(frameView, light.position, light),
      range: light.range,
      decay: light.decay,
    };
  }
  throw new TypeError(`unknown light type ${(light as Light).constructor.name}`);
}

function transformPoint(m: mat4, p: ArrayLike<number>, light: Light): vec3 {
  return float32Vector(light, 'position', vec3.transformMat4(new Float64Array(3), p as vec3, m));
}

function transformDirection(m: mat4, d: ArrayLike<number>, light: Light): vec3 {
  const out = new Float64Array([
    m[0]! * d[0]! + m[4]! * d[1]! + m[8]! * d[2]!,
    m[1]! * d[0]! + m[5]! * d[1]! + m[9]! * d[2]!,
    m[2]! * d[0]! + m[6]! * d[1]! + m[10]! * d[2]!,
  ]);
  return float32Vector(light, 'direction', vec3.normalize(out, out));
}

/** Uniform values for a set of view lights, grouped as the standard program expects. */
export interface LightUniforms {
  counts: { directional: number; point: number; spot: number };
  /** Whether every point and spot light has no range window and decay 2 (the plain 1/d² falloff). */
  inverseSquare: boolean;
  values: Record<string, Float32Array>;
}

/** Packs view lights into the standard program's uniform arrays. */
export function packLights(lights: readonly ViewLight[]): LightUniforms {
  const ambient = new Float32Array(3);
  const dir: Extract<ViewLight, { kind: 'directional' }>[] = [];
  const point: Extract<ViewLight, { kind: 'point' }>[] = [];
  const spot: Extract<ViewLight, { kind: 'spot' }>[] = [];
  for (const l of lights) {
    if (l.kind === 'ambient') for (let c = 0; c < 3; c++) ambient[c]! += l.radiance[c]!;
    else if (l.kind === 'directional') dir.push(l);
    else if (l.kind === 'point') point.push(l);
    else spot.push(l);
  }
  return {
    counts: { directional: dir.length, point: point.length, spot: spot.length },
    inverseSquare: point.every(inverseSquare) && spot.every(inverseSquare),
    values: {
      uAmbient: ambient,
      uDirectionalDirection: flatten(dir.map((l) => l.direction)),
      uDirectionalColor: flatten(dir.map((l) => l.radiance)),
      uPointPosition: flatten(point.map((l) => l.position)),
      uPointColor: flatten(point.map((l) => l.radiance)),
      uPointFalloff: flatten(point.map((l) => [l.range, l.decay])),
      uSpotPosition: flatten(spot.map((l) => l.position)),
      uSpotDirection: flatten(spot.map((l) => l.direction)),
      uSpotColor: flatten(spot.map((l) => l.radiance)),
      uSpotFalloff: flatten(spot.map((l) => [l.range, l.decay])),
      uSpotCone: flatten(spot.map((l) => [l.cosOuter, l.cosInner])),
    },
  };
}

/** Whether `light` falls off as plain 1/d²: no range window (range ≤ 0, as the shader reads it) and decay 2. */
export function inverseSquare(light: { readonly range: number; readonly decay: number }): boolean {
  return light.range <= 0 && light.decay === 2;
}

function flatten(parts: readonly ArrayLike<number>[]): Float32Array {
  const out = new Float32Array(parts.reduce((n, p) => n + p.length, 0));
  let i = 0;
  for (const p of parts) {
    out.set(p, i);
    i += p.length;
  }
  return out;
}
