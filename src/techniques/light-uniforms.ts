import { mat4, vec3 } from 'gl-matrix';
import { srgbToLinear } from '../scene/color.js';
import { AmbientLight, DirectionalLight, PointLight, SpotLight, type Light } from '../scene/light.js';

/** A light resolved to world space with linear radiance (colour × intensity). */
export type WorldLight =
  | { kind: 'ambient'; light: Light; radiance: vec3 }
  | { kind: 'directional'; light: Light; radiance: vec3; direction: vec3 }
  | { kind: 'point'; light: Light; radiance: vec3; position: vec3; range: number }
  | { kind: 'spot'; light: Light; radiance: vec3; position: vec3; direction: vec3; range: number; cosOuter: number; cosInner: number };

/**
 * Resolves a light to world space. `frame` is the world matrix of the light's beacon
 * when it has one, else the transform current where the light was traversed (§5.5.1).
 */
export function worldLight(light: Light, frame: mat4): WorldLight {
  const c = light.color;
  const radiance = vec3.fromValues(srgbToLinear(c[0]), srgbToLinear(c[1]), srgbToLinear(c[2]));
  vec3.scale(radiance, radiance, light.intensity);
  if (light instanceof AmbientLight) return { kind: 'ambient', light, radiance };
  if (light instanceof DirectionalLight) {
    return { kind: 'directional', light, radiance, direction: transformDirection(frame, light.direction) };
  }
  if (light instanceof SpotLight) {
    const cosOuter = Math.cos(light.angle);
    // smoothstep needs distinct edges; a hard-edged spot still gets a sub-pixel ramp.
    const cosInner = Math.max(Math.cos(light.angle * (1 - light.penumbra)), cosOuter + 1e-4);
    return {
      kind: 'spot', light, radiance,
      position: vec3.transformMat4(vec3.create(), light.position as vec3, frame),
      direction: transformDirection(frame, light.direction), range: light.range, cosOuter, cosInner,
    };
  }
  if (light instanceof PointLight) {
    return { kind: 'point', light, radiance, position: vec3.transformMat4(vec3.create(), light.position as vec3, frame), range: light.range };
  }
  throw new TypeError(`unknown light type ${(light as Light).constructor.name}`);
}

function transformDirection(m: mat4, d: ArrayLike<number>): vec3 {
  const out = vec3.fromValues(
    m[0]! * d[0]! + m[4]! * d[1]! + m[8]! * d[2]!,
    m[1]! * d[0]! + m[5]! * d[1]! + m[9]! * d[2]!,
    m[2]! * d[0]! + m[6]! * d[1]! + m[10]! * d[2]!,
  );
  return vec3.normalize(out, out);
}

/** Uniform values for a set of world lights, grouped as the standard program expects. */
export interface LightUniforms {
  counts: { directional: number; point: number; spot: number };
  values: Record<string, Float32Array>;
}

/** Packs world lights into the standard program's uniform arrays. */
export function packLights(lights: readonly WorldLight[]): LightUniforms {
  const ambient = new Float32Array(3);
  const dir: WorldLight[] = [];
  const point: WorldLight[] = [];
  const spot: WorldLight[] = [];
  for (const l of lights) {
    if (l.kind === 'ambient') { ambient[0]! += l.radiance[0]!; ambient[1]! += l.radiance[1]!; ambient[2]! += l.radiance[2]!; }
    else if (l.kind === 'directional') dir.push(l);
    else if (l.kind === 'point') point.push(l);
    else spot.push(l);
  }
  const flat = (items: WorldLight[], pick: (l: any) => ArrayLike<number> | number) => {
    const parts = items.map(pick);
    const size = parts.reduce<number>((n, p) => n + (typeof p === 'number' ? 1 : p.length), 0);
    const out = new Float32Array(size);
    let i = 0;
    for (const p of parts) {
      if (typeof p === 'number') out[i++] = p;
      else { out.set(p, i); i += p.length; }
    }
    return out;
  };
  return {
    counts: { directional: dir.length, point: point.length, spot: spot.length },
    values: {
      uAmbient: ambient,
      uDirectionalDirection: flat(dir, (l) => l.direction),
      uDirectionalColor: flat(dir, (l) => l.radiance),
      uPointPosition: flat(point, (l) => l.position),
      uPointColor: flat(point, (l) => l.radiance),
      uPointRange: flat(point, (l) => l.range),
      uSpotPosition: flat(spot, (l) => l.position),
      uSpotDirection: flat(spot, (l) => l.direction),
      uSpotColor: flat(spot, (l) => l.radiance),
      uSpotRange: flat(spot, (l) => l.range),
      uSpotCone: flat(spot, (l) => [l.cosOuter, l.cosInner]),
    },
  };
}
